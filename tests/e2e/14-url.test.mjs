// The address bar follows the room and the scene (history.replaceState), so it can be shared:
// "Copy link" copies it with the viewer's pose, and a page opened from that link stands there.
// A second viewer whose link names another scene sees the room's scene, and its address says so.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { debugState, openViewer, waitForFrames, waitForState, waitForStillPicture, withServerAndBrowser } from './harness.mjs';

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

    // The room in scene 3 (loaded), and stats from there: the pose of the scene before is not this one's.
    await waitForState(page, () => window.__bolyai.room?.scene === '3-infinite-tunnel' && window.__bolyai.stats !== null, undefined, 30_000);
    await page.click('#copy-link-button');
    await waitForState(page, () => window.__bolyai.notices.some((text) => text.startsWith('Link copied')), undefined, 5000);
    const copied = await page.evaluate(() => navigator.clipboard.readText());
    assert.equal(copied, `${server.url}/?room=e2e-url&scene=3-infinite-tunnel&pose=0%2C0%2C0%2C0%2C0`, 'at the start');

    // Walk and turn, then share: a page opened from the link stands where this one does.
    await page.focus('#view'); // the keyboard, not the pointer: a locked pointer would hold every click
    await page.keyboard.down('w');
    await page.keyboard.down('ArrowLeft');
    await page.waitForTimeout(400);
    await page.keyboard.up('ArrowLeft');
    await page.keyboard.up('w');
    await waitForStillPicture(page);
    await page.waitForTimeout(1500); // the next stats, with the pose at rest
    const here = (await debugState(page)).stats;
    assert.ok(Math.abs(here.yaw_deg) > 1, `turned: ${JSON.stringify(here)}`);
    await page.focus('#copy-link-button');
    await page.keyboard.press('Enter');
    let shared = copied;
    for (let tries = 0; tries < 50 && shared === copied; tries++) {
      await page.waitForTimeout(100);
      shared = await page.evaluate(() => navigator.clipboard.readText());
    }
    assert.ok(shared.includes('&pose='), shared);
    assert.equal(await search(page), '?room=e2e-url&scene=3-infinite-tunnel', 'the address bar keeps no pose');
    const follower = await openViewer(browser, server.url, new URL(shared).search);
    await waitForFrames(follower, 1);
    const there = await waitForState(
      follower,
      (z) => window.__bolyai.stats !== null && Math.abs(window.__bolyai.stats.position[2] - z) < 0.1,
      here.position[2],
      10_000,
    );
    for (let i = 0; i < 3; i++) assert.ok(Math.abs(there.stats.position[i] - here.position[i]) < 0.1, `position ${i}`);
    assert.ok(Math.abs(there.stats.yaw_deg - here.yaw_deg) < 0.1, `yaw ${there.stats.yaw_deg} against ${here.yaw_deg}`);
    assert.equal(await search(follower), '?room=e2e-url&scene=3-infinite-tunnel', 'taken, the pose leaves the address');
    assert.deepEqual(follower.errors, []);

    // The link's scene starts a new room only: in this one the room's scene wins, and the URL says it.
    const other = await openViewer(browser, server.url, '?room=e2e-url&scene=5-expanded-tunnel');
    await waitForFrames(other, 1);
    assert.equal(await search(other), '?room=e2e-url&scene=3-infinite-tunnel');
    assert.deepEqual(page.errors, []);
    assert.deepEqual(other.errors, []);
    assert.deepEqual(plain.errors, []);
  });
});
