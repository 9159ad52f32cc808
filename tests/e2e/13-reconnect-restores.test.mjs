// A reconnect restores the scene, fly mode and shading. The server is restarted, so the room is
// made again: it starts with the default scene and switches to the page's, which resets every
// body (fly mode with it); the page restores the mode once the room shows its scene, and draws
// nothing of the default scene meanwhile.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  debugState,
  draws,
  openViewer,
  pictureDifference,
  recordDraws,
  renderedStart,
  waitForFrames,
  waitForState,
  waitForStillPicture,
  withRestartingServer,
} from './harness.mjs';

test('a reconnect restores scene, fly mode and shading', { timeout: 240_000 }, async () => {
  await withRestartingServer('13-reconnect-restores', async ({ url, browser, stopServer, restartServer }) => {
    const page = await openViewer(browser, url, '?room=e2e-restore&scene=4-compressed-tunnel', { initScripts: [recordDraws] });
    const tunnel = await renderedStart(page, '4-compressed-tunnel');
    const portal = await renderedStart(page, '1-3d-portal');
    await waitForFrames(page, 1);
    await waitForState(page, () => window.__bolyai.stats?.mode === 'walk', undefined, 10_000);
    await page.keyboard.press('f');
    await page.keyboard.press('q');
    const chosen = await waitForState(
      page,
      () => window.__bolyai.stats.mode === 'fly' && window.__bolyai.stats.shading === 'lambert',
      undefined,
      10_000,
    );
    assert.equal(chosen.room.scene, '4-compressed-tunnel');
    await waitForStillPicture(page);

    await stopServer();
    await waitForState(page, () => !window.__bolyai.connected, undefined, 10_000);
    const drawnBefore = (await draws(page)).length;
    await restartServer();
    const back = await waitForState(
      page,
      (connections) =>
        window.__bolyai.connections > connections &&
        window.__bolyai.room?.scene === '4-compressed-tunnel' &&
        window.__bolyai.stats?.mode === 'fly' &&
        window.__bolyai.stats.shading === 'lambert',
      chosen.connections,
      60_000,
    );
    assert.equal(back.room.scene, '4-compressed-tunnel');
    // Fly mode must hold, not be reported once and lost: a few stats reports later it still flies.
    await page.waitForTimeout(2500);
    const later = await debugState(page);
    assert.equal(later.stats.mode, 'fly');
    assert.equal(later.mode, 'fly');

    const after = (await draws(page)).slice(drawnBefore);
    assert.ok(after.length >= 1, 'frames were drawn after the reconnect');
    for (const draw of after) {
      assert.equal(draw.roomScene, '4-compressed-tunnel', 'nothing drawn while the new room showed the default scene');
      const toTunnel = pictureDifference(draw.picture, tunnel);
      const toPortal = pictureDifference(draw.picture, portal);
      assert.ok(toTunnel < 0.1 && toPortal > 0.2, `after the reconnect: ${(toTunnel * 100).toFixed(1)}% off scene 4's start, ${(toPortal * 100).toFixed(1)}% off scene 1's`);
    }
    assert.deepEqual(page.errors.filter((error) => !/WebSocket|ERR_CONNECTION_REFUSED/.test(error)), []);
  });
});
