// Settings persist per browser: changed in the settings dialog (by keyboard), they survive a
// reload, and they act: invert-Y flips the look motion sent, sensitivity scales it, the
// resolution scale changes the frame size the server renders, a narrower field of view changes
// the picture, and in auto quality the JPEG quality is the server's to pick.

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

test('settings survive a reload and act', { timeout: 240_000 }, async () => {
  await withServerAndBrowser('10-settings', async ({ server, browser }) => {
    const page = await openViewer(browser, server.url, '?room=e2e-settings&scene=1-3d-portal', {
      contextOptions: { viewport: { width: 1024, height: 640 } },
    });
    await waitForFrames(page, 1);
    const first = await waitForStillPicture(page);
    assert.equal(first.lastHeader.width, 1024);
    const defaults = { name: '', sensitivity: 1, invertY: false, maxFps: 0, resolutionScale: 1, fovDeg: null, jpegQuality: null, quality: 'fixed' };
    assert.deepEqual(first.settings, defaults);
    const sceneFov = await canvasSamples(page);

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
    // Field of view by keyboard: 90 down to 70 (the scene's is 90).
    await page.focus('#setting-fov');
    for (let i = 0; i < 20; i++) await page.keyboard.press('ArrowLeft');
    await page.selectOption('#setting-jpeg-quality', '90');
    assert.equal(await page.isDisabled('#setting-jpeg-quality'), false);
    await page.selectOption('#setting-quality', 'auto');
    assert.equal(await page.isDisabled('#setting-jpeg-quality'), true, 'in auto the server picks the JPEG quality');
    await page.fill('#setting-name', 'Ana');
    await page.press('#setting-name', 'Tab');
    await documentationScreenshot(page, 'page-settings');
    const changed = await waitForState(page, () => window.__bolyai.settings.resolutionScale === 0.5 && window.__bolyai.settings.name === 'Ana', undefined, 5000);
    assert.deepEqual(changed.settings, { name: 'Ana', sensitivity: 1.5, invertY: true, maxFps: 30, resolutionScale: 0.5, fovDeg: 70, jpegQuality: 90, quality: 'auto' });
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
    assert.equal(await page.inputValue('#setting-fov'), '70');
    assert.equal(await page.inputValue('#setting-quality'), 'auto');
    assert.equal(await page.inputValue('#setting-name'), 'Ana');
    await page.click('#settings-close');
    assert.equal(reloaded.room.viewers.find((viewer) => viewer.id === reloaded.viewer)?.name, 'Ana', 'the room knows the name');
    // A still picture at 70 degrees against the first at the scene's 90: another picture.
    const change = pictureDifference(sceneFov, await canvasSamples(page));
    assert.ok(change > 0.05, `the field of view changed what is seen (${(change * 100).toFixed(1)}% of samples)`);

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
