// Holding W walks forward: the picture changes and the position's z decreases (yaw 0 looks
// along -z).

import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  canvasSamples,
  openViewer,
  pictureDifference,
  screenshot,
  waitForFrames,
  waitForState,
  waitForStillPicture,
  withServerAndBrowser,
} from './harness.mjs';

test('holding W moves the viewer forward', { timeout: 180_000 }, async () => {
  await withServerAndBrowser('03-walk-forward', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url, '?room=e2e-walk&scene=2-simple-portal');
    await waitForFrames(page, 1);
    await waitForState(page, () => window.__bolyai.stats !== null, undefined, 10_000);
    const start = await waitForStillPicture(page);
    const before = await canvasSamples(page);
    await screenshot(page, 'walk-before');
    const z0 = start.stats.position[2];

    // No click: keys work while the canvas has focus, which it takes when the page loads.
    await page.keyboard.down('w');
    await page.waitForTimeout(700);
    await page.keyboard.up('w');

    const moved = await waitForState(
      page,
      (z) => window.__bolyai.stats !== null && window.__bolyai.stats.position[2] < z - 1e-6,
      z0,
      10_000,
    );
    await waitForStillPicture(page);
    const after = await canvasSamples(page);
    await screenshot(page, 'walk-after');

    assert.ok(moved.stats.position[2] < z0, `z went from ${z0} to ${moved.stats.position[2]}`);
    assert.ok(pictureDifference(before, after) > 0.01, 'walking changed the picture');
    // The frames after the walk show its input: the latency of those inputs was measured.
    const state = await waitForState(page, () => window.__bolyai.latencyMs !== null, undefined, 5000);
    assert.ok(state.lastHeader.last_input_seq >= 2, 'key down and key up were applied');
    assert.ok(state.latencyMs > 0 && state.latencyMs < 10_000, `latency ${state.latencyMs} ms`);
    assert.deepEqual(page.errors, []);
  });
});
