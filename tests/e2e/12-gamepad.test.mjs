// A scripted gamepad (navigator.getGamepads replaced before the page loads, standard mapping):
// the left stick walks, the right stick looks, A toggles flying, Y the stats, Start the help.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  canvasSamples,
  debugState,
  openViewer,
  pictureDifference,
  waitForFrames,
  waitForState,
  waitForStillPicture,
  withServerAndBrowser,
} from './harness.mjs';

function fakeGamepad() {
  const pad = {
    id: 'Scripted pad (STANDARD GAMEPAD)',
    index: 0,
    connected: true,
    mapping: 'standard',
    timestamp: 0,
    axes: [0, 0, 0, 0],
    buttons: Array.from({ length: 17 }, () => ({ pressed: false, touched: false, value: 0 })),
  };
  window.__pad = pad;
  Object.defineProperty(Navigator.prototype, 'getGamepads', { value: () => [pad, null, null, null], configurable: true });
}

const setPad = (page, change) =>
  page.evaluate(({ axes, buttons }) => {
    for (const [index, value] of Object.entries(axes ?? {})) window.__pad.axes[Number(index)] = value;
    for (const [index, pressed] of Object.entries(buttons ?? {})) {
      window.__pad.buttons[Number(index)] = { pressed, touched: pressed, value: pressed ? 1 : 0 };
    }
  }, change);

test('a gamepad walks, looks and runs commands', { timeout: 240_000 }, async () => {
  await withServerAndBrowser('12-gamepad', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url, '?room=e2e-pad&scene=2-simple-portal', { initScripts: [fakeGamepad] });
    await waitForFrames(page, 1);
    await waitForState(page, () => window.__bolyai.stats !== null && window.__bolyai.gamepad, undefined, 10_000);
    const start = await waitForStillPicture(page);
    const z0 = start.stats.position[2];

    // Left stick forward for 700 ms.
    await setPad(page, { axes: { 1: -1 } });
    await page.waitForTimeout(700);
    await setPad(page, { axes: { 1: 0 } });
    const walked = await waitForState(page, (z) => window.__bolyai.stats.position[2] < z - 50, z0, 10_000);
    assert.ok(Math.abs(walked.stats.position[0]) < 1e-6, 'straight ahead');
    assert.equal(walked.startCard, null, 'walking dismissed the start card');
    const still = await waitForStillPicture(page);
    const before = await canvasSamples(page);

    // Right stick to the right for half a second: about 90 degrees at full lean (180 deg/s).
    await setPad(page, { axes: { 2: 1 } });
    await page.waitForTimeout(500);
    await setPad(page, { axes: { 2: 0 } });
    const looked = await waitForState(page, () => window.__bolyai.lookSent.dx > 0, undefined, 5000);
    assert.ok(looked.lookSent.dx > 300 && looked.lookSent.dx < 1500, `turned by ${looked.lookSent.dx} counts`);
    assert.equal(looked.lookSent.dy, 0);
    await waitForFrames(page, still.framesDrawn + 1);
    await waitForStillPicture(page);
    assert.ok(pictureDifference(before, await canvasSamples(page)) > 0.01, 'the view turned');

    // A: fly. Y: stats. Start: help (pressed and released each).
    for (const [button, check] of [
      [0, () => window.__bolyai.stats.mode === 'fly'],
      [3, () => window.__bolyai.statsVisible],
      [9, () => window.__bolyai.helpOpen],
    ]) {
      await setPad(page, { buttons: { [button]: true } });
      await waitForState(page, check, undefined, 10_000);
      await setPad(page, { buttons: { [button]: false } });
    }
    assert.equal((await debugState(page)).mode, 'fly');
    assert.deepEqual(page.errors, []);
  });
});
