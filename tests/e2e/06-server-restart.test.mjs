// The page survives a server restart: it shows "Reconnecting…", reconnects with backoff when the
// server is back on the same port, draws new frames and restores its shading.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  debugState,
  openViewer,
  screenshot,
  waitForFrames,
  waitForState,
  waitForStillPicture,
  withRestartingServer,
} from './harness.mjs';

test('the page reconnects after a server restart', { timeout: 240_000 }, async () => {
  await withRestartingServer('06-server-restart', async ({ url, browser, stopServer, restartServer }) => {
    const page = await openViewer(browser, url, '?room=e2e-restart');
    await waitForFrames(page, 1);
    await waitForState(page, () => window.__bolyai.stats !== null, undefined, 10_000);
    // Q toggles shading (phong by default); the client must restore it on the new connection.
    const shadingBefore = (await debugState(page)).stats.shading;
    await page.keyboard.press('q');
    const wanted = shadingBefore === 'phong' ? 'lambert' : 'phong';
    await waitForState(page, (shading) => window.__bolyai.stats.shading === shading, wanted, 10_000);
    const before = await waitForStillPicture(page);

    await stopServer();
    const down = await waitForState(page, () => !window.__bolyai.connected, undefined, 10_000);
    assert.ok(down.notices.some((text) => text.startsWith('Reconnecting')), `notices: ${down.notices}`);
    assert.match(await page.textContent('#status'), /Reconnecting…/);
    await screenshot(page, 'restart-reconnecting');

    await restartServer();
    const back = await waitForState(
      page,
      ({ frames, connections }) =>
        window.__bolyai.connected &&
        window.__bolyai.framesDrawn > frames &&
        window.__bolyai.connections > connections,
      { frames: before.framesDrawn, connections: before.connections },
      60_000,
    );
    assert.equal(back.room.room, 'e2e-restart');
    const restored = await waitForState(page, (shading) => window.__bolyai.stats?.shading === shading, wanted, 10_000);
    assert.equal(restored.shading, wanted);
    assert.equal(await page.isHidden('#status'), true, 'the reconnecting notice is gone');
    await waitForStillPicture(page);
    await screenshot(page, 'restart-reconnected');
    assert.deepEqual(page.errors.filter((error) => !/WebSocket|ERR_CONNECTION_REFUSED/.test(error)), []);
  });
});
