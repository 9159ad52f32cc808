// Touch, through Chromium's touch emulation (CDP Input.dispatchTouchEvent): a finger dragged on
// the view turns it, the thumb-stick at the bottom left walks.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  canvasSamples,
  debugState,
  documentationScreenshot,
  openViewer,
  pictureDifference,
  waitForFrames,
  waitForState,
  waitForStillPicture,
  withServerAndBrowser,
} from './harness.mjs';

async function drag(cdp, points, stepMs = 30) {
  const [first, ...rest] = points;
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: first.x, y: first.y, id: 1 }] });
  for (const point of rest) {
    await new Promise((resolve) => setTimeout(resolve, stepMs));
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: point.x, y: point.y, id: 1 }] });
  }
}
const lift = (cdp) => cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });

test('touch: drag to look, the stick to walk', { timeout: 240_000 }, async () => {
  await withServerAndBrowser('11-touch', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url, '?room=e2e-touch&scene=2-simple-portal', { contextOptions: { hasTouch: true } });
    const cdp = await page.context().newCDPSession(page);
    await waitForFrames(page, 1);
    await waitForState(page, () => window.__bolyai.stats !== null, undefined, 10_000);
    const start = await waitForStillPicture(page);
    const before = await canvasSamples(page);

    // A finger dragged 80 px right turns the view right by 20 degrees: 200 counts.
    await drag(cdp, [0, 20, 40, 60, 80].map((dx) => ({ x: 400 + dx, y: 150 })));
    await lift(cdp);
    const turned = await waitForState(page, () => window.__bolyai.lookSent.dx > 0, undefined, 5000);
    assert.equal(turned.lookSent.dx, 200);
    assert.equal(turned.lookSent.dy, 0);
    assert.equal(turned.startCard, null, 'moving dismissed the start card');
    assert.equal(turned.touchStick, true, 'a touch shows the stick');
    assert.equal(turned.pointerLockRequests, 0, 'a tap does not ask for pointer lock');
    await waitForFrames(page, start.framesDrawn + 1);
    await waitForStillPicture(page);
    assert.ok(pictureDifference(before, await canvasSamples(page)) > 0.01, 'the view turned');

    // The stick: held up (forward) for 700 ms, then let go. Forward after a 20 degree turn to
    // the right still decreases z.
    const box = await page.$eval('#touch-stick', (stick) => {
      const { left, top, width, height } = stick.getBoundingClientRect();
      return { x: left + width / 2, y: top + height / 2, radius: width / 2 };
    });
    const z0 = (await debugState(page)).stats.position[2];
    await drag(cdp, [0, 0.3, 0.6, 0.9].map((f) => ({ x: box.x, y: box.y - f * box.radius })));
    await page.waitForTimeout(300);
    await documentationScreenshot(page, 'page-touch');
    await page.waitForTimeout(400);
    await lift(cdp);
    const walked = await waitForState(page, (z) => window.__bolyai.stats.position[2] < z - 50, z0, 10_000);
    assert.ok(walked.stats.position[0] > 0, 'walking forward after turning right moves right too');
    // Let go: the walk stops.
    await page.waitForTimeout(1200);
    const stopped = (await debugState(page)).stats.position;
    await page.waitForTimeout(1200);
    assert.deepEqual((await debugState(page)).stats.position, stopped, 'letting go of the stick stops the walk');
    assert.deepEqual(page.errors, []);
  });
});
