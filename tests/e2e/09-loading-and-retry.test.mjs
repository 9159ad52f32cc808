// The page is never left on a stale scene without a sign: from selecting a scene until its first
// frame an opaque cover says what is loading; while the link is down the cover says so, counts
// down to the next attempt and offers "Retry now", which tries at once; once the server is back
// the cover stays until a frame of the scene is drawn.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  debugState,
  documentationScreenshot,
  openViewer,
  waitForFrames,
  waitForState,
  waitForStillPicture,
  withRestartingServer,
} from './harness.mjs';

test('a loading cover while a scene loads, and "Retry now" while the link is down', { timeout: 240_000 }, async () => {
  await withRestartingServer('09-loading-and-retry', async ({ url, browser, stopServer, restartServer }) => {
    const page = await openViewer(browser, url, '?room=e2e-loading&scene=1-3d-portal');
    await waitForFrames(page, 1);
    await waitForStillPicture(page);
    assert.equal(await page.isHidden('#loading'), true);

    // Select a scene never loaded before (seconds): the cover is up at once, opaque, naming it,
    // and no frame is drawn until the new scene's.
    await page.keyboard.press('6');
    const loading = await waitForState(page, () => window.__bolyai.loading?.visible, undefined, 2000);
    assert.equal(loading.loading.text, 'Loading Shrinking tunnel…');
    assert.equal(loading.loading.opaque, true);
    assert.equal(await page.isVisible('#loading .spinner'), true);
    assert.equal(await page.$eval('#loading', (cover) => getComputedStyle(cover).backgroundColor), 'rgb(11, 13, 18)');
    await page.keyboard.press('Escape'); // the start card aside, for the picture of the cover
    await documentationScreenshot(page, 'page-loading-scene');
    const covered = await waitForState(
      page,
      (frames) => window.__bolyai.framesDrawn > frames || !window.__bolyai.loading.visible,
      loading.framesDrawn, // counted once the cover was up: refinement frames of scene 1 may come until then
      30_000,
    );
    assert.equal(covered.showingScene, '6-shrinking-tunnel', 'the cover went once a frame of the new scene was drawn');
    assert.equal(covered.loading.visible, false);
    assert.equal(await page.isHidden('#loading'), true);

    // The link goes down: a translucent cover over the (right) stale picture, with a countdown.
    await stopServer();
    const down = await waitForState(page, () => !window.__bolyai.connected && window.__bolyai.loading?.action === 'retry', undefined, 10_000);
    assert.match(down.loading.text, /^Reconnecting… \(next try in \d+ s\)$/);
    assert.equal(down.loading.opaque, false);
    assert.equal(await page.isVisible('#retry'), true);
    assert.equal(await page.textContent('#retry'), 'Retry now');
    // Let the delays grow past a second or two, then "Retry now" tries at once.
    await waitForState(page, () => window.__bolyai.loading?.text.includes('next try in 4 s'), undefined, 30_000);
    await documentationScreenshot(page, 'page-link-down');
    const attempts = (await debugState(page)).connectionAttempts;
    await page.focus('#retry');
    await page.keyboard.press('Enter');
    await waitForState(page, (before) => window.__bolyai.connectionAttempts > before, attempts, 1000);

    // Back up: the page reconnects by itself, and the cover goes with the first frame.
    await restartServer();
    const back = await waitForState(
      page,
      () => window.__bolyai.connected && window.__bolyai.showingScene === '6-shrinking-tunnel' && !window.__bolyai.loading.visible,
      undefined,
      60_000,
    );
    assert.equal(back.room.scene, '6-shrinking-tunnel');
    assert.equal(await page.isHidden('#loading'), true);
    assert.deepEqual(page.errors.filter((error) => !/WebSocket|ERR_CONNECTION_REFUSED/.test(error)), []);
  });
});
