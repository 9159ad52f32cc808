// A shared room: each page lists the viewers by name in their avatars' colours; the creator's
// page (?lock=1) may lock the room, the other's lock box is disabled and its scene keys are
// refused; a scene switch tells everyone who made it.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { documentationScreenshot, openViewer, waitForFrames, waitForState, withServerAndBrowser } from './harness.mjs';

const named = (name) => `localStorage.setItem('bolyai.settings.v1', ${JSON.stringify(JSON.stringify({ name }))});`;

const listed = (page) =>
  page.$$eval('#room-viewers li', (items) =>
    items.map((item) => ({ text: item.textContent, colour: getComputedStyle(item.querySelector('.swatch')).backgroundColor })),
  );

test('a shared room: names, colours, the lock and who switched the scene', { timeout: 240_000 }, async () => {
  await withServerAndBrowser('15-shared-room', async ({ server, browser }) => {
    const ana = await openViewer(browser, server.url, '?room=e2e-share&scene=2-simple-portal&lock=1', { initScripts: [named('Ana')] });
    await waitForFrames(ana, 1);
    const bela = await openViewer(browser, server.url, '?room=e2e-share&scene=2-simple-portal', { initScripts: [named('Béla')] });
    await waitForFrames(bela, 1);
    for (const page of [ana, bela]) await waitForState(page, () => window.__bolyai.room?.viewers.length === 2, undefined, 20_000);

    const anaList = await listed(ana);
    assert.deepEqual(anaList.map((item) => item.text).sort(), ['Ana (you)', 'Béla']);
    assert.deepEqual((await listed(bela)).map((item) => item.text).sort(), ['Ana', 'Béla (you)']);
    assert.notEqual(anaList[0].colour, anaList[1].colour, 'each viewer its own colour');
    assert.equal(await ana.isChecked('#room-lock'), true, '?lock=1 locked the room Ana made');
    assert.equal(await ana.isDisabled('#room-lock'), false);
    assert.equal(await bela.isDisabled('#room-lock'), true, 'only the creator locks');
    await ana.click('#start-card-close');
    await waitForState(ana, () => window.__bolyai.startCard === null, undefined, 5000);
    await documentationScreenshot(ana, 'page-room-list');

    // Béla's key 3 is refused while the room is locked.
    await bela.click('canvas');
    await bela.keyboard.press('Digit3');
    const refused = await waitForState(bela, () => window.__bolyai.notices.some((text) => text.includes('room_locked')), undefined, 10_000);
    assert.equal(refused.room.scene, '2-simple-portal');

    // Ana switches: Béla is told who did it.
    await ana.click('canvas');
    await ana.keyboard.press('Digit3');
    const told = await waitForState(
      bela,
      () => window.__bolyai.notices.includes('Ana switched the room to Infinite tunnel') && window.__bolyai.room.scene === '3-infinite-tunnel',
      undefined,
      20_000,
    );
    assert.equal(told.room.chosen_by_name, 'Ana');

    // Unlocked (by keyboard), Béla may switch too. The new scene's card goes first: in a narrow
    // window it has the bottom of the screen, the room list included, to itself.
    await ana.keyboard.press('Escape');
    await waitForState(ana, () => window.__bolyai.startCard === null, undefined, 5000);
    await ana.focus('#room-lock');
    await ana.keyboard.press('Space');
    await waitForState(bela, () => window.__bolyai.room.locked === false, undefined, 10_000);
    assert.equal(await bela.isChecked('#room-lock'), false);
    await bela.click('canvas');
    await bela.keyboard.press('Digit4');
    await waitForState(ana, () => window.__bolyai.notices.includes('Béla switched the room to Compressed tunnel'), undefined, 20_000);
    assert.deepEqual(ana.errors, []);
    assert.deepEqual(bela.errors, []);
  });
});
