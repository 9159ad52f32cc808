// A first visit: the scene's start card (name, description, what to try) is up until dismissed,
// every scene switch brings the new scene's card, the help overlay lists every control, the stats
// overlay is off until asked for, full screen is a key away, and all of it works from the
// keyboard alone.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  debugState,
  documentationScreenshot,
  openViewer,
  waitForFrames,
  waitForState,
  waitForStillPicture,
  withServerAndBrowser,
} from './harness.mjs';

const LARGE = { viewport: { width: 1024, height: 640 } };

test('the start card, the help overlay and the toolbar, by keyboard alone', { timeout: 240_000 }, async () => {
  await withServerAndBrowser('07-start-card-and-help', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url, '?room=e2e-card&scene=1-3d-portal', { contextOptions: LARGE });
    await waitForFrames(page, 1);
    const state = await waitForStillPicture(page);
    const scene = state.scenes.find((entry) => entry.id === '1-3d-portal');
    assert.ok(scene.description.length > 20 && scene.hint.length > 20, 'the catalog says what the scene is and what to try');

    // The card: the scene's name, its description and what to try, from the catalog.
    assert.equal(state.startCard, '1-3d-portal');
    assert.equal(await page.textContent('#start-card-title'), scene.name);
    assert.equal(await page.textContent('#start-card-description'), scene.description);
    assert.equal(await page.textContent('#start-card-hint'), `Try this: ${scene.hint}`);
    assert.match(await page.textContent('#start-card-controls'), /W A S D walk · \? all controls/);
    // The stats overlay is off until asked for; the old hint line is gone.
    assert.equal(await page.isHidden('#overlay'), true);
    assert.equal(state.statsVisible, false);
    assert.equal(await page.$('#help'), null);
    await documentationScreenshot(page, 'page-start-card');

    // Keyboard only. Focus starts on the view; Tab goes to the card's button, Enter dismisses it
    // and gives the view its focus back.
    assert.equal(await page.evaluate(() => document.activeElement?.id), 'view');
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement?.id), 'start-card-close');
    const focusRing = await page.$eval('#start-card-close', (button) => getComputedStyle(button).outlineStyle);
    assert.equal(focusRing, 'solid', 'the focused button shows it');
    await page.keyboard.press('Enter');
    await waitForState(page, () => window.__bolyai.startCard === null, undefined, 5000);
    assert.equal(await page.evaluate(() => document.activeElement?.id), 'view');

    // Tab order after the view: the scene menu, then the toolbar's buttons.
    const order = [];
    for (let i = 0; i < 6; i++) {
      await page.keyboard.press('Tab');
      order.push(await page.evaluate(() => document.activeElement?.id));
    }
    assert.deepEqual(order, ['scene-menu', 'help-button', 'settings-button', 'stats-button', 'fullscreen-button', 'copy-link-button']);

    // Space on Stats shows the overlay; Enter on Help opens the help.
    await page.focus('#stats-button');
    await page.keyboard.press('Space');
    await waitForState(page, () => window.__bolyai.statsVisible, undefined, 5000);
    assert.match(await page.textContent('#overlay'), /scene 3D portal \(1-3d-portal\)/);
    assert.equal(await page.getAttribute('#stats-button', 'aria-pressed'), 'true');
    await documentationScreenshot(page, 'page-stats');
    await page.focus('#help-button');
    await page.keyboard.press('Enter');
    await waitForState(page, () => window.__bolyai.helpOpen, undefined, 5000);
    const help = await page.textContent('#help-dialog');
    for (const expected of [
      'Keyboard and mouse',
      'W A S D',
      '← → ↑ ↓',
      'Switch shading: Lambert or Phong',
      "Back to the scene's start",
      'Switch walking and flying',
      'H or ?',
      'M',
      '[',
      '1 – 8',
      'Esc',
      'Touch',
      'Stick, bottom left',
      'Drag anywhere else',
      'Gamepad',
      'Left stick or d-pad',
      'Right stick',
      'Left bumper',
      'Start',
    ]) {
      assert.ok(help.includes(expected), `the help mentions "${expected}"`);
    }
    await documentationScreenshot(page, 'page-help');
    // Esc closes it and the view has the keys again.
    await page.keyboard.press('Escape');
    await waitForState(page, () => !window.__bolyai.helpOpen, undefined, 5000);
    assert.equal(await page.evaluate(() => document.activeElement?.id), 'view');

    // H and ? from the view open it; H inside closes it.
    await page.keyboard.press('h');
    await waitForState(page, () => window.__bolyai.helpOpen, undefined, 5000);
    await page.keyboard.press('h');
    await waitForState(page, () => !window.__bolyai.helpOpen, undefined, 5000);
    await page.keyboard.press('Shift+Slash');
    await waitForState(page, () => window.__bolyai.helpOpen, undefined, 5000);
    await page.keyboard.press('Escape');
    await waitForState(page, () => !window.__bolyai.helpOpen, undefined, 5000);

    // M toggles full screen (the toolbar button says which way it goes).
    // The button follows the fullscreenchange event, which comes after fullscreenElement is set.
    const buttonSays = (text) =>
      page.waitForFunction((t) => document.querySelector('#fullscreen-button')?.textContent === t, text, { timeout: 5000 });
    await page.keyboard.press('m');
    await page.waitForFunction(() => document.fullscreenElement !== null, undefined, { timeout: 5000 });
    await buttonSays('Leave full screen');
    await page.keyboard.press('m');
    await page.waitForFunction(() => document.fullscreenElement === null, undefined, { timeout: 5000 });
    await buttonSays('Full screen');

    // A scene switch brings up the new scene's card; walking dismisses it.
    await page.keyboard.press('2');
    const second = await waitForState(page, () => window.__bolyai.startCard === '2-simple-portal', undefined, 20_000);
    const simple = second.scenes.find((entry) => entry.id === '2-simple-portal');
    assert.equal(await page.textContent('#start-card-title'), simple.name);
    await waitForState(page, () => window.__bolyai.showingScene === '2-simple-portal', undefined, 30_000);
    await page.keyboard.down('w');
    await waitForState(page, () => window.__bolyai.startCard === null, undefined, 5000);
    await page.keyboard.up('w');
    assert.deepEqual((await debugState(page)).notices, []);
    assert.deepEqual(page.errors, []);
  });
});
