// Two pages in one room see each other: both list two viewers, and a viewer standing behind the
// other (who stays at the start, looking the same way) sees an avatar appear when the other joins.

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

const ROOM = '?room=e2e-two&scene=2-simple-portal';

test('two viewers in one room see each other', { timeout: 240_000 }, async () => {
  await withServerAndBrowser('05-two-viewers', async ({ server, browser }) => {
    // B comes first and walks backwards (S: +z), so that A, starting at the scene's start and
    // looking along -z, will stand in the middle of B's view.
    const viewerB = await openViewer(browser, server.url, ROOM);
    await waitForFrames(viewerB, 1);
    await waitForState(viewerB, () => window.__bolyai.stats !== null, undefined, 10_000);
    await viewerB.keyboard.down('s');
    await viewerB.waitForTimeout(700);
    await viewerB.keyboard.up('s');
    await waitForState(viewerB, () => window.__bolyai.stats.position[2] > 1e-6, undefined, 10_000);
    const alone = await waitForStillPicture(viewerB);
    const pictureAlone = await canvasSamples(viewerB);
    await screenshot(viewerB, 'two-viewers-b-alone');
    assert.equal(alone.room.viewers.length, 1);

    const viewerA = await openViewer(browser, server.url, ROOM);
    await waitForFrames(viewerA, 1);
    const [stateA] = await Promise.all(
      [viewerA, viewerB].map((page) =>
        waitForState(page, () => window.__bolyai.room?.viewers.length === 2, undefined, 20_000),
      ),
    );
    const stateB = await debugState(viewerB);
    const ids = (state) => state.room.viewers.map((viewer) => viewer.id).sort();
    assert.deepEqual(ids(stateA), ids(stateB), 'both list the same two viewers');
    assert.ok(ids(stateA).includes(stateA.viewer) && ids(stateA).includes(stateB.viewer));
    assert.notEqual(stateA.viewer, stateB.viewer);

    // A's avatar appears in B's view: the server renders B again, and the middle changes.
    await waitForFrames(viewerB, alone.framesDrawn + 1, 30_000);
    await waitForStillPicture(viewerB);
    await waitForStillPicture(viewerA);
    const pictureTogether = await canvasSamples(viewerB);
    await screenshot(viewerA, 'two-viewers-a');
    await screenshot(viewerB, 'two-viewers-b');
    const change = pictureDifference(pictureAlone, pictureTogether, { centre: 0.5 });
    assert.ok(change > 0.002, `B's view changed in its middle when A joined (${(change * 100).toFixed(2)}% of samples)`);
    assert.deepEqual(viewerA.errors, []);
    assert.deepEqual(viewerB.errors, []);
  });
});
