// Settings persist per browser: changed in the settings dialog (by keyboard), they survive a
// reload, and they act: invert-Y flips the look motion sent, sensitivity scales it, the
// resolution scale changes the frame size the server renders. Field of view and image quality
// are shown but disabled (the protocol cannot carry them yet).

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { debugState, documentationScreenshot, openViewer, waitForFrames, waitForState, waitForStillPicture, withServerAndBrowser } from './harness.mjs';

test('settings survive a reload and act', { timeout: 240_000 }, async () => {
  await withServerAndBrowser('10-settings', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url, '?room=e2e-settings&scene=1-3d-portal', {
      contextOptions: { viewport: { width: 1024, height: 640 } },
    });
    await waitForFrames(page, 1);
    const first = await waitForStillPicture(page);
    assert.equal(first.lastHeader.width, 1024);
    assert.deepEqual(first.settings, { sensitivity: 1, invertY: false, maxFps: 0, resolutionScale: 1, fovDeg: null, jpegQuality: null, quality: 'fixed' });

    await page.focus('#settings-button');
    await page.keyboard.press('Enter');
    await waitForState(page, () => window.__bolyai.settingsOpen, undefined, 5000);
    // Keyboard only: the slider moves with the arrow keys (0.1 a step), the box with Space.
    await page.focus('#setting-sensitivity');
    for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowRight');
    await page.focus('#setting-invert-y');
    await page.keyboard.press('Space');
    await page.selectOption('#setting-max-fps', '30');
    await page.selectOption('#setting-resolution', '0.5');
    for (const id of ['#setting-fov', '#setting-quality', '#setting-jpeg-quality']) {
      assert.equal(await page.isDisabled(id), true, `${id} waits for the server`);
    }
    await documentationScreenshot(page, 'page-settings');
    const changed = await waitForState(page, () => window.__bolyai.settings.resolutionScale === 0.5, undefined, 5000);
    assert.deepEqual(changed.settings, { sensitivity: 1.5, invertY: true, maxFps: 30, resolutionScale: 0.5, fovDeg: null, jpegQuality: null, quality: 'fixed' });
    await page.keyboard.press('Escape');
    await waitForState(page, () => !window.__bolyai.settingsOpen, undefined, 5000);

    await page.reload();
    await waitForFrames(page, 1);
    const reloaded = await waitForStillPicture(page);
    assert.deepEqual(reloaded.settings, changed.settings, 'the settings came back after a reload');
    assert.equal(reloaded.lastHeader.width, 512, 'half the resolution: 1024 CSS pixels at dpr 0.5');
    assert.equal(reloaded.lastHeader.height, 320);
    await page.click('#settings-button');
    assert.equal(await page.inputValue('#setting-sensitivity'), '1.5');
    assert.equal(await page.isChecked('#setting-invert-y'), true);
    assert.equal(await page.inputValue('#setting-max-fps'), '30');
    assert.equal(await page.inputValue('#setting-resolution'), '0.5');
    await page.click('#settings-close');

    // Look motion sent: 100 counts down arrive as 150 up (sensitivity 1.5, Y inverted).
    await page.click('canvas');
    await waitForState(page, () => window.__bolyai.pointerLocked, undefined, 5000);
    await page.mouse.move(512, 320);
    const before = (await debugState(page)).lookSent;
    await page.mouse.move(512, 420);
    const after = await waitForState(page, (dy) => window.__bolyai.lookSent.dy !== dy, before.dy, 5000);
    assert.equal(after.lookSent.dy - before.dy, -150);
    assert.deepEqual(page.errors, []);
  });
});
