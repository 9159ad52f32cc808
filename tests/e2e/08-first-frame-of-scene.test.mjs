// The first frame a viewer sees is of the scene asked for: opening a new room with ?scene= (the
// server starts it with the default scene and switches once the asked one has loaded), and
// switching scenes, draw nothing of the old scene. Each drawn frame is compared with
// `bolyai render` of the scene asked for and of the scene before.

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
  withServerAndBrowser,
} from './harness.mjs';

/** Asserts the picture is the start view of `wanted` and not of `other`. */
function assertShows(picture, references, wanted, other, what) {
  const toWanted = pictureDifference(picture, references[wanted]);
  const toOther = pictureDifference(picture, references[other]);
  assert.ok(
    toWanted < 0.05 && toOther > 0.2,
    `${what}: ${(toWanted * 100).toFixed(1)}% of samples differ from ${wanted}'s start, ${(toOther * 100).toFixed(1)}% from ${other}'s`,
  );
}

test('no frame of another scene before the one asked for', { timeout: 240_000 }, async () => {
  await withServerAndBrowser('08-first-frame-of-scene', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url, '?room=e2e-first&scene=7-rotating-tunnel', { initScripts: [recordDraws] });
    const references = {};
    for (const id of ['1-3d-portal', '7-rotating-tunnel', '3-infinite-tunnel']) references[id] = await renderedStart(page, id);
    // The references differ from one another, so the comparison can tell them apart.
    assert.ok(pictureDifference(references['1-3d-portal'], references['7-rotating-tunnel']) > 0.2);
    assert.ok(pictureDifference(references['7-rotating-tunnel'], references['3-infinite-tunnel']) > 0.2);

    await waitForFrames(page, 1);
    const opened = await draws(page);
    assert.ok(opened.length >= 1);
    opened.forEach((draw, index) => {
      assert.equal(draw.roomScene, '7-rotating-tunnel', 'drawn only once the room shows scene 7');
      assertShows(draw.picture, references, '7-rotating-tunnel', '1-3d-portal', `frame ${index + 1} drawn`);
    });
    const still = await waitForStillPicture(page);
    assert.equal(still.room.scene, '7-rotating-tunnel');

    // Switching while walking, so that scene 7 keeps streaming (the walk, then the refinement of
    // where it stopped) while scene 3 loads: none of it is drawn, and what is drawn is scene 3's
    // start (the switch puts everyone there).
    await page.keyboard.down('w');
    await page.waitForTimeout(300);
    await page.keyboard.press('3');
    const asked = await debugState(page);
    await page.waitForTimeout(200);
    await page.keyboard.up('w');
    const shown = await waitForState(page, () => window.__bolyai.showingScene === '3-infinite-tunnel', undefined, 30_000);
    // Each draw notes the scene the page wanted then: from the key press on, scene 3.
    const switched = (await draws(page)).filter((draw) => draw.wanted === '3-infinite-tunnel');
    assert.ok(
      shown.framesReceived - asked.framesReceived > shown.framesDrawn - asked.framesDrawn,
      'frames arrived while the scene loaded, and were not drawn',
    );
    assert.ok(switched.length >= 1);
    switched.forEach((draw, index) => {
      assert.equal(draw.roomScene, '3-infinite-tunnel');
      assertShows(draw.picture, references, '3-infinite-tunnel', '7-rotating-tunnel', `frame ${index + 1} after the switch`);
    });
    assert.deepEqual((await debugState(page)).room.scene, '3-infinite-tunnel');
    assert.deepEqual(page.errors, []);
  });
});
