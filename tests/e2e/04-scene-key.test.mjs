// Key 3 switches the room to the scene whose catalog key is 3: the infinite tunnel.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  canvasSamples,
  debugState,
  openViewer,
  pictureDifference,
  screenshot,
  waitForFrames,
  waitForState,
  waitForStillPicture,
  withServerAndBrowser,
} from './harness.mjs';

test('key 3 switches to the infinite tunnel', { timeout: 180_000 }, async () => {
  await withServerAndBrowser('04-scene-key', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url, '?room=e2e-scenes&scene=1-3d-portal');
    await waitForFrames(page, 1);
    const start = await waitForStillPicture(page);
    assert.equal(start.room.scene, '1-3d-portal');
    const before = await canvasSamples(page);
    const onKey3 = start.scenes.find((scene) => scene.key === 3);
    assert.equal(onKey3?.id, '3-infinite-tunnel');

    await page.keyboard.press('3');
    await waitForState(page, () => window.__bolyai.room?.scene === '3-infinite-tunnel', undefined, 20_000);
    await waitForFrames(page, start.framesDrawn + 1);
    const state = await waitForStillPicture(page);
    await screenshot(page, 'infinite-tunnel');

    assert.equal(state.room.scene_name, onKey3.name);
    assert.equal(await page.$eval('#scene-menu', (select) => select.value), '3-infinite-tunnel');
    await page.keyboard.press('i'); // the stats overlay is off until asked for
    await waitForState(page, () => window.__bolyai.statsVisible, undefined, 5000);
    assert.match(await page.textContent('#overlay'), new RegExp(`scene ${onKey3.name}`));
    assert.ok(pictureDifference(before, await canvasSamples(page)) > 0.01, 'the picture shows another scene');
    assert.equal((await debugState(page)).room.scene, '3-infinite-tunnel');
    assert.deepEqual(page.errors, []);
  });
});
