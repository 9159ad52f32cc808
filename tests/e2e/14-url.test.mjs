// The address bar follows the room and the scene (history.replaceState), so it can be shared:
// "Copy link" copies it. A second viewer whose link names another scene sees the room's scene,
// and its address says so.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { openViewer, waitForFrames, waitForState, withServerAndBrowser } from './harness.mjs';

const search = (page) => page.evaluate(() => location.search);

test('the URL follows the room and the scene; copy link', { timeout: 240_000 }, async () => {
  await withServerAndBrowser('14-url', async ({ server, browser }) => {
    const plain = await openViewer(browser, server.url, '');
    await waitForFrames(plain, 1);
    await waitForState(plain, () => location.search === '?room=lobby&scene=1-3d-portal', undefined, 5000);

    const page = await openViewer(browser, server.url, '?room=e2e-url&scene=2-simple-portal', {
      contextOptions: { permissions: ['clipboard-read', 'clipboard-write'] },
    });
    await waitForFrames(page, 1);
    assert.equal(await search(page), '?room=e2e-url&scene=2-simple-portal');
    const historyLength = await page.evaluate(() => history.length);

    await page.keyboard.press('3');
    await waitForState(page, () => location.search === '?room=e2e-url&scene=3-infinite-tunnel', undefined, 5000);
    assert.equal(await page.evaluate(() => history.length), historyLength, 'replaced, not pushed: Back leaves the page');

    await page.click('#copy-link-button');
    await waitForState(page, () => window.__bolyai.notices.some((text) => text.startsWith('Link copied')), undefined, 5000);
    const copied = await page.evaluate(() => navigator.clipboard.readText());
    assert.equal(copied, `${server.url}/?room=e2e-url&scene=3-infinite-tunnel`);

    // The link's scene starts a new room only: in this one the room's scene wins, and the URL says it.
    await waitForState(page, () => window.__bolyai.room?.scene === '3-infinite-tunnel', undefined, 30_000);
    const other = await openViewer(browser, server.url, '?room=e2e-url&scene=5-expanded-tunnel');
    await waitForFrames(other, 1);
    assert.equal(await search(other), '?room=e2e-url&scene=3-infinite-tunnel');
    assert.deepEqual(page.errors, []);
    assert.deepEqual(other.errors, []);
    assert.deepEqual(plain.errors, []);
  });
});
