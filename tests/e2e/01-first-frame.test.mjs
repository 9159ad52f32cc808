// The page loads from the server, connects, joins the default room and draws a frame.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { VIEWPORT, openViewer, screenshot, waitForFrames, waitForStillPicture, withServerAndBrowser } from './harness.mjs';

test('the page loads and draws a frame from the server', { timeout: 180_000 }, async () => {
  await withServerAndBrowser('01-first-frame', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url);
    await waitForFrames(page, 1);
    const state = await waitForStillPicture(page);
    await screenshot(page, 'first-frame');

    assert.equal(state.connected, true);
    assert.equal(state.room?.room, 'lobby');
    assert.ok(state.room.viewers.length >= 1, 'the room lists this viewer');
    assert.ok(state.scenes.length > 0, 'the server sent its scene catalog');
    const header = state.lastHeader;
    assert.ok(header.width > 0 && header.width <= VIEWPORT.width, `frame width ${header.width}`);
    assert.ok(header.height > 0 && header.height <= VIEWPORT.height, `frame height ${header.height}`);
    assert.equal(state.lastFrameId, header.frame_id);

    // The scene menu lists the catalog and shows the room's scene; the scene's start card is up.
    const menu = await page.$eval('#scene-menu', (select) => ({ value: select.value, options: select.options.length }));
    assert.equal(menu.options, state.scenes.length);
    assert.equal(menu.value, state.room.scene);
    assert.equal(state.startCard, state.room.scene);
    assert.equal(await page.textContent('#start-card-title'), state.room.scene_name);
    assert.deepEqual(page.errors, [], 'no errors in the page');
  });
});
