// A click on the canvas takes pointer lock; while locked, mouse motion turns the view.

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

test('a click takes pointer lock and the mouse looks around', { timeout: 180_000 }, async () => {
  await withServerAndBrowser('02-pointer-lock', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url, '?room=e2e-lock');
    await waitForFrames(page, 1);
    await waitForStillPicture(page);
    const before = await canvasSamples(page);

    // The start card first, as a newcomer does: at this size it covers most of the view.
    await page.click('#start-card-close');
    await page.click('canvas');
    // Headless Chromium (Debian's 156, checked) grants pointer lock to a clicked page. It
    // refuses the raw-motion variant ({unadjustedMovement: true}) there, so this also checks the
    // fallback to plain requestPointerLock().
    await waitForState(page, () => window.__bolyai.pointerLockRequests > 0, undefined, 5000);
    const locked = await waitForState(
      page,
      () => document.pointerLockElement === document.querySelector('canvas'),
      undefined,
      5000,
    );
    assert.equal(locked.pointerLocked, true);
    assert.equal(locked.pointerLockError, null);

    // Relative motion under pointer lock: turn right by moving the mouse right.
    const framesBefore = (await debugState(page)).framesDrawn;
    for (let i = 0; i < 10; i++) await page.mouse.move(320 + 30 * (i + 1), 180);
    await waitForFrames(page, framesBefore + 1);
    await waitForStillPicture(page);
    const after = await canvasSamples(page);
    await screenshot(page, 'pointer-lock-turned');
    assert.ok(pictureDifference(before, after) > 0.01, 'turning changed the picture');
    assert.deepEqual(page.errors, []);
  });
});
