// The page's logic around the stream, without a browser: which frames may be drawn around a
// scene switch (and what the session sends then), the frame-rate cap, settings, looking and
// walking from every source, gamepads, the help table, the loading cover, the address bar.

import { describe, expect, it } from 'vitest';
import { AckPacer, type AckTimers } from '../src/ack-pacer';
import { COMMAND_KEY_CODES, HELP_SECTIONS, MOVE_KEY_CODES, TURN_KEY_CODES } from '../src/controls';
import { GamepadPoller, PAD_BUTTON_COMMANDS, readPad, type PadState } from '../src/gamepad';
import { describeLoading, type LoadingFacts } from '../src/loading-screen';
import { applyLookSettings, DEGREES_PER_COUNT, KEY_TURN_DEGREES_PER_SECOND, TurnKeys } from '../src/look';
import { MoveKeys, stickKeys } from '../src/move-keys';
import { validateClientText, type ClientMessage, type FrameHeader, type RoomMessage, type ServerMessage } from '../src/protocol';
import { switchNotice, viewerLabel } from '../src/room-list';
import { ViewerSession } from '../src/session';
import { DEFAULT_SETTINGS, parseSettings, SETTINGS_STORAGE_KEY, SettingsStore, streamSettingsOf } from '../src/settings';
import { stickPosition } from '../src/touch-controls';
import { pageUrl, parsePose, readUrlOptions } from '../src/url-options';
import { scaleView } from '../src/view-size';

const ME = 7;
const WELCOME: ServerMessage = { type: 'welcome', protocol: 1, viewer: ME, instance: 'test', max_width: 1920, max_height: 1080, tick_hz: 120 };
const SCENES: ServerMessage = {
  type: 'scenes',
  scenes: [
    { id: '1-3d-portal', name: '3D portal', key: 1, description: 'A cube.', hint: 'Turn round.' },
    { id: '3-infinite-tunnel', name: 'Infinite tunnel', key: 3 },
    { id: '7-rotating-tunnel', name: 'Rotating tunnel', key: 7 },
    { id: 'bigger-inside', name: 'Bigger inside', key: 0 },
  ],
};
const room = (scene: string, viewers: number[] = [ME]): ServerMessage => ({
  type: 'room',
  room: 'lobby',
  scene,
  scene_name: scene,
  viewers: viewers.map((id) => ({ id, scale: 1, name: '', colour: '#d9a441' })),
  creator: viewers[0] ?? 0,
  locked: false,
  chosen_by: 0,
  chosen_by_name: '',
});
const frame = (frame_id: number, last_input_seq: number): FrameHeader => ({
  flags: 0,
  frame_id,
  last_input_seq,
  width: 640,
  height: 360,
  render_us: 1000,
  encode_us: 500,
  samples: 1,
});

/** Timers under the test's control: `run(ms)` moves the clock and fires what is due. */
function fakeTimers(): AckTimers & { run(ms: number): void } {
  let time = 0;
  let pending: { at: number; action: () => void }[] = [];
  return {
    now: () => time,
    later(action, delayMs) {
      const entry = { at: time + delayMs, action };
      pending.push(entry);
      return () => {
        pending = pending.filter((other) => other !== entry);
      };
    },
    run(ms) {
      const end = time + ms;
      for (;;) {
        const next = pending.filter((entry) => entry.at <= end).sort((a, b) => a.at - b.at)[0];
        if (next === undefined) break;
        time = next.at;
        pending = pending.filter((entry) => entry !== next);
        next.action();
      }
      time = end;
    },
  };
}

function harness(initialScene: string | null) {
  const sent: ClientMessage[] = [];
  const errors: string[] = [];
  const timers = fakeTimers();
  const session = new ViewerSession(
    (text) => {
      const result = validateClientText(text);
      if (!result.ok) throw new Error(`invalid message sent: ${text}`);
      sent.push(result.message);
      return true;
    },
    'lobby',
    initialScene,
    { changed: () => undefined, serverError: (error) => errors.push(error.code), fatal: () => undefined },
    timers.now,
    timers,
  );
  session.setViewSize({ width: 640, height: 360, dpr: 1 });
  const open = (): void => {
    session.socketOpened();
    session.received(WELCOME);
    session.received(SCENES);
  };
  const ofType = <T extends ClientMessage['type']>(type: T) =>
    sent.filter((message): message is Extract<ClientMessage, { type: T }> => message.type === type);
  return { session, sent, errors, timers, open, ofType };
}

describe('scene switches: the first frame drawn is of the scene asked for', () => {
  it('waits in a new room until it shows the scene asked for, and only then asks for frames', () => {
    const { session, open, ofType } = harness('7-rotating-tunnel');
    open();
    expect(ofType('join')).toEqual([{ type: 'join', room: 'lobby', scene: '7-rotating-tunnel' }]);
    session.received(room('1-3d-portal')); // a new room starts with the default scene
    expect(ofType('view')).toEqual([]); // so the server renders nothing of it for us
    expect(session.acceptsFrame(frame(1, 0))).toBe(false);
    expect(session.scene.waitingForPicture).toBe(true);
    expect(session.wantedScene?.name).toBe('Rotating tunnel');
    session.received(room('7-rotating-tunnel'));
    expect(ofType('view')).toEqual([{ type: 'view', width: 640, height: 360, dpr: 1 }]);
    expect(session.acceptsFrame(frame(1, 0))).toBe(true);
    session.frameDrawn(frame(1, 0));
    expect(session.scene.waitingForPicture).toBe(false);
    expect(session.scene.showing).toBe('7-rotating-tunnel');
  });

  it('after select_scene draws nothing until a frame past the fence sent once the switch is known', () => {
    const { session, sent, open } = harness('1-3d-portal');
    open();
    session.received(room('1-3d-portal'));
    session.frameDrawn(frame(1, 0));
    session.look(5, 0);
    session.flushInput(); // seq 1
    session.selectSceneByKey(3);
    expect(sent.at(-1)).toEqual({ type: 'select_scene', scene: '3-infinite-tunnel' });
    // The old scene keeps streaming while the new one loads: none of it is drawn.
    expect(session.acceptsFrame(frame(2, 1))).toBe(false);
    expect(session.scene.waitingForPicture).toBe(true);
    const before = sent.length;
    session.received(room('3-infinite-tunnel'));
    // The fence: an input (restoring the mode the switch reset) and a view, at once.
    expect(sent.slice(before)).toEqual([
      { type: 'input', seq: 2, events: [{ kind: 'mode', mode: 'walk' }] },
      { type: 'view', width: 640, height: 360, dpr: 1 },
    ]);
    expect(session.acceptsFrame(frame(3, 1))).toBe(false); // rendered before the fence: maybe the old scene
    expect(session.acceptsFrame(frame(4, 2))).toBe(true);
  });

  it('keeps fly mode and held keys across a switch someone else made', () => {
    const { session, sent, open } = harness(null);
    open();
    session.received(room('1-3d-portal', [ME, 8]));
    session.toggleMode();
    session.moveKey('w', true);
    session.flushInput();
    const before = sent.length;
    session.received(room('bigger-inside', [ME, 8]));
    expect(session.scene.wanted).toBe('bigger-inside');
    expect(sent[before]).toEqual({
      type: 'input',
      seq: 2,
      events: [
        { kind: 'mode', mode: 'fly' },
        { kind: 'key', key: 'w', down: true },
      ],
    });
    expect(session.acceptsFrame(frame(9, 1))).toBe(false);
    expect(session.acceptsFrame(frame(10, 2))).toBe(true);
  });

  it('restores fly mode after a reconnect once the recreated room shows the scene again', () => {
    const { session, sent, open, ofType, timers } = harness('3-infinite-tunnel');
    open();
    session.received(room('3-infinite-tunnel'));
    expect(session.toggleMode()).toBe('fly');
    session.flushInput();
    session.socketClosed();
    sent.length = 0;
    open();
    expect(ofType('join')).toEqual([{ type: 'join', room: 'lobby', scene: '3-infinite-tunnel' }]);
    session.received(room('1-3d-portal')); // the server restarted: a new room, the default scene first
    timers.run(5000);
    // The new server reports its default for the body it will reset: not what the user chose.
    session.received({ type: 'stats', position: [0, 0, 0], yaw_deg: 0, pitch_deg: 0, scale: 1, mode: 'walk', shading: 'phong', render_ms: 1, encode_ms: 1, frames: 1, viewers: 1, render_scale: 1, jpeg_quality: 80, link_bytes_per_second: 0 });
    session.flushInput();
    expect(ofType('input')).toEqual([]); // the mode would be lost in the switch
    session.received(room('3-infinite-tunnel'));
    session.flushInput();
    expect(ofType('view')).toHaveLength(1);
    expect(ofType('input')).toEqual([{ type: 'input', seq: 1, events: [{ kind: 'mode', mode: 'fly' }] }]);
  });

  it('takes the scene of a room others are in, whatever the URL asked for', () => {
    const { session, open, ofType } = harness('7-rotating-tunnel');
    open();
    session.received(room('3-infinite-tunnel', [5, ME]));
    expect(session.scene.wanted).toBe('3-infinite-tunnel');
    expect(ofType('view')).toHaveLength(1);
    expect(session.acceptsFrame(frame(1, 0))).toBe(true);
  });

  it('goes back to the room scene when the one selected fails to load', () => {
    const { session, errors, open } = harness('1-3d-portal');
    open();
    session.received(room('1-3d-portal'));
    session.frameDrawn(frame(1, 0));
    session.selectScene('bigger-inside');
    expect(session.scene.waitingForPicture).toBe(true);
    session.received({ type: 'error', code: 'scene_failed', message: 'bigger-inside.json: no such texture' });
    expect(errors).toEqual(['scene_failed']);
    expect(session.scene.wanted).toBe('1-3d-portal');
    expect(session.scene.waitingForPicture).toBe(false); // the picture on the canvas is the room's
    expect(session.acceptsFrame(frame(2, 0))).toBe(true);
  });

  it('does not select the scene the room already shows (that would reset everyone)', () => {
    const { session, open, ofType } = harness('1-3d-portal');
    open();
    session.received(room('1-3d-portal'));
    session.selectSceneByKey(1);
    expect(ofType('select_scene')).toEqual([]);
  });

  it('steps through the catalog for the next and previous scene, wrapping round', () => {
    const { session, open, ofType } = harness('1-3d-portal');
    open();
    session.received(room('1-3d-portal'));
    expect(session.selectSceneAfter(-1)?.id).toBe('bigger-inside');
    session.received(room('bigger-inside'));
    expect(session.selectSceneAfter(1)?.id).toBe('1-3d-portal');
    expect(ofType('select_scene').map((message) => message.scene)).toEqual(['bigger-inside', '1-3d-portal']);
  });
});

describe('frame-rate cap (ack pacing)', () => {
  it('sends every ack at once without a cap', () => {
    const acks: number[] = [];
    const pacer = new AckPacer((id) => acks.push(id), fakeTimers());
    pacer.finished(1);
    pacer.finished(2);
    expect(acks).toEqual([1, 2]);
  });

  it('releases acks one at a time, in frame order, at most maxFps a second', () => {
    const acks: [number, number][] = [];
    const timers = fakeTimers();
    const pacer = new AckPacer((id) => acks.push([id, timers.now()]), timers);
    pacer.setMaxFps(20); // 50 ms apart
    pacer.finished(2);
    pacer.finished(1);
    pacer.finished(3);
    timers.run(200);
    // 2 went at once; 1 and 3 waited, and went lowest first, 50 ms apart.
    expect(acks).toEqual([
      [2, 0],
      [1, 50],
      [3, 100],
    ]);
  });

  it('is what the session acknowledges through, and a new connection drops what was waiting', () => {
    const { session, open, ofType, timers } = harness('1-3d-portal');
    open();
    session.received(room('1-3d-portal'));
    session.setMaxFps(10);
    for (let id = 1; id <= 4; id++) session.frameFinished(id);
    expect(ofType('ack')).toHaveLength(1);
    timers.run(100);
    expect(ofType('ack')).toHaveLength(2);
    session.socketClosed();
    timers.run(1000);
    expect(ofType('ack').map((ack) => ack.frame)).toEqual([1, 2]);
  });
});

describe('settings', () => {
  it('falls back to the default, field by field, for anything stored that is not valid', () => {
    expect(parseSettings(null)).toEqual(DEFAULT_SETTINGS);
    expect(parseSettings({ sensitivity: 2.5, invertY: 'yes', maxFps: 30, resolutionScale: 0.3, fovDeg: 70 })).toEqual({
      ...DEFAULT_SETTINGS,
      sensitivity: 2.5,
      maxFps: 30,
      fovDeg: 70,
    });
    expect(parseSettings({ sensitivity: 99, maxFps: 31, quality: 'best' })).toEqual(DEFAULT_SETTINGS);
  });

  it('persists changes, keeps the current value when a change is invalid, and reads them back', () => {
    const stored = new Map<string, string>();
    const storage = { getItem: (key: string) => stored.get(key) ?? null, setItem: (key: string, value: string) => void stored.set(key, value) };
    const store = new SettingsStore(storage);
    const seen: number[] = [];
    store.onChange((settings) => seen.push(settings.sensitivity));
    store.update({ sensitivity: 1.7, invertY: true });
    store.update({ sensitivity: -3, maxFps: 15 });
    expect(store.value).toMatchObject({ sensitivity: 1.7, invertY: true, maxFps: 15 });
    expect(seen).toEqual([1.7, 1.7]);
    expect(JSON.parse(stored.get(SETTINGS_STORAGE_KEY) ?? '{}')).toMatchObject({ sensitivity: 1.7, invertY: true, maxFps: 15 });
    expect(new SettingsStore(storage).value).toEqual(store.value);
    stored.set(SETTINGS_STORAGE_KEY, '{not json');
    expect(new SettingsStore(storage).value).toEqual(DEFAULT_SETTINGS);
    const refusing = { getItem: () => null, setItem: () => { throw new Error('QuotaExceededError'); } };
    const unsaved = new SettingsStore(refusing);
    unsaved.update({ invertY: true });
    expect(unsaved.value.invertY).toBe(true);
  });

  it('keeps a name the server would take, else none', () => {
    expect(parseSettings({ name: 'Zsófia' }).name).toBe('Zsófia');
    expect(parseSettings({ name: 'a\nb' }).name).toBe('');
    expect(parseSettings({ name: 'x'.repeat(65) }).name).toBe('');
    expect(parseSettings({ name: 7 }).name).toBe('');
  });

  it('tells the server field of view and quality, leaving defaults out', () => {
    expect(streamSettingsOf(DEFAULT_SETTINGS)).toEqual({});
    expect(streamSettingsOf({ ...DEFAULT_SETTINGS, fovDeg: 70, jpegQuality: 50 })).toEqual({ fov_deg: 70, jpeg_quality: 50 });
    // In auto the server picks the JPEG quality.
    expect(streamSettingsOf({ ...DEFAULT_SETTINGS, quality: 'auto', jpegQuality: 50 })).toEqual({ quality: 'auto' });
  });

  it('scales the view asked for by the resolution setting, within the protocol’s dpr', () => {
    expect(scaleView({ width: 800, height: 600, dpr: 2 }, 0.5)).toEqual({ width: 800, height: 600, dpr: 1 });
    expect(scaleView({ width: 800, height: 600, dpr: 1 }, 0.75)).toEqual({ width: 800, height: 600, dpr: 0.75 });
    // 1 x 0.25 is below the smallest dpr (0.5): half the CSS pixels at dpr 0.5 instead.
    expect(scaleView({ width: 800, height: 600, dpr: 1 }, 0.25)).toEqual({ width: 400, height: 300, dpr: 0.5 });
  });
});

describe('looking and walking from every source', () => {
  it('applies sensitivity and invert-Y to look motion', () => {
    expect(applyLookSettings({ dx: 10, dy: -4 }, { sensitivity: 1.5, invertY: false })).toEqual({ dx: 15, dy: -6 });
    expect(applyLookSettings({ dx: 10, dy: -4 }, { sensitivity: 1, invertY: true })).toEqual({ dx: 10, dy: 4 });
  });

  it('turns with the arrow keys at a fixed rate', () => {
    const keys = new TurnKeys();
    expect(keys.active).toBe(false);
    keys.set('right', true);
    keys.set('up', true);
    const half = keys.counts(0.5);
    expect(half.dx * DEGREES_PER_COUNT).toBeCloseTo(KEY_TURN_DEGREES_PER_SECOND / 2);
    expect(half.dy * DEGREES_PER_COUNT).toBeCloseTo(-KEY_TURN_DEGREES_PER_SECOND / 2); // up looks up
    keys.set('left', true); // left and right cancel
    expect(keys.counts(1).dx).toBe(0);
    keys.releaseAll();
    expect(keys.active).toBe(false);
  });

  it('holds W A S D while any source holds them', () => {
    const changes: string[] = [];
    const keys = new MoveKeys((key, down) => changes.push(`${key}${down ? '+' : '-'}`));
    keys.press('keyboard', 'w', true);
    keys.set('touch', new Set(['w', 'd']));
    keys.set('touch', new Set());
    keys.press('keyboard', 'w', false);
    expect(changes).toEqual(['w+', 'd+', 'd-', 'w-']);
  });

  it('turns a stick position into keys: eight directions past a threshold', () => {
    const sorted = (x: number, y: number): string => [...stickKeys(x, y)].sort().join('');
    expect(sorted(0, -1)).toBe('w');
    expect(sorted(0.7, -0.7)).toBe('dw');
    expect(sorted(-1, 0.1)).toBe('a');
    expect(sorted(0, 0.9)).toBe('s');
    expect(sorted(0.2, 0.1)).toBe(''); // within the threshold
    expect(stickPosition(30, -40, 25)).toEqual({ x: 0.6, y: -0.8 }); // clamped to the rim
    expect(stickPosition(5, 0, 25)).toEqual({ x: 0.2, y: 0 });
  });
});

describe('gamepads', () => {
  const pad = (axes: number[], pressed: number[] = []): PadState & { index: number; connected: boolean } => ({
    index: 0,
    connected: true,
    axes,
    buttons: Array.from({ length: 17 }, (_, index) => ({ pressed: pressed.includes(index) })),
  });

  it('walks with the left stick and d-pad, looks with the right stick past its deadzone', () => {
    const reading = readPad(pad([0.1, -0.9, 1, 0.05], [15]), []);
    expect([...reading.keys].sort()).toEqual(['d', 'w']);
    expect(reading.look.x).toBeCloseTo(1);
    expect(reading.look.y).toBeCloseTo(0.05 * (((Math.hypot(1, 0.05) - 0.15) / 0.85) ** 2 / Math.hypot(1, 0.05)));
    expect(readPad(pad([0, 0, 0.1, -0.1]), []).look).toEqual({ x: 0, y: 0 });
  });

  it('reports a button once when it goes down, and not for buttons held when the pad appears', () => {
    let state = pad([0, 0, 0, 0], [1]);
    const poller = new GamepadPoller(() => [null, state]);
    expect(poller.poll()?.commands).toEqual([]); // B was already down
    state = pad([0, 0, 0, 0], [0, 1]);
    expect(poller.poll()?.commands).toEqual(['mode']);
    expect(poller.poll()?.commands).toEqual([]);
    state = pad([0, 0, 0, 0], [5, 9]);
    expect(poller.poll()?.commands).toEqual(['nextScene', 'help']);
    expect(new GamepadPoller(() => [null]).poll()).toBeNull();
    expect(new GamepadPoller(() => { throw new Error('SecurityError'); }).poll()).toBeNull();
  });
});

describe('help', () => {
  const text = HELP_SECTIONS.flatMap((section) => section.rows.map((row) => `${row.keys} ${row.does}`)).join('\n');

  it('lists every key the page acts on and every gamepad button', () => {
    for (const code of Object.keys(COMMAND_KEY_CODES)) {
      const label = { BracketLeft: '[', BracketRight: ']' }[code] ?? code.replace(/^Key/, '');
      expect(text).toMatch(new RegExp(`(^|\\s)${label.replace(/[[\]]/g, '\\$&')}( |$)`, 'm'));
    }
    expect(text).toContain(Object.keys(MOVE_KEY_CODES).map((code) => code.replace(/^Key/, '')).join(' '));
    expect(Object.keys(TURN_KEY_CODES)).toHaveLength(4);
    expect(text).toContain('← → ↑ ↓');
    for (const name of ['A', 'B', 'X', 'Y', 'Left bumper', 'Right bumper', 'Start']) expect(text).toMatch(new RegExp(`^${name} `, 'm'));
    expect(Object.keys(PAD_BUTTON_COMMANDS)).toHaveLength(7);
    expect(text).toContain('H or ?');
    expect(text).toContain('1 – 8');
    expect(HELP_SECTIONS.map((section) => section.title)).toEqual(['Keyboard and mouse', 'Keys', 'Touch', 'Gamepad']);
  });
});

describe('loading cover', () => {
  const facts = (change: Partial<LoadingFacts>): LoadingFacts => ({
    fatal: null,
    connected: true,
    linkNotice: null,
    retryInMs: null,
    waitingForPicture: false,
    sceneName: 'Rotating tunnel',
    pictureOfWantedScene: true,
    ...change,
  });

  it('is hidden while the wanted scene streams', () => {
    expect(describeLoading(facts({})).visible).toBe(false);
  });

  it('covers another scene opaquely while the wanted one loads, a stale picture of it translucently', () => {
    expect(describeLoading(facts({ waitingForPicture: true, pictureOfWantedScene: false }))).toEqual({
      visible: true,
      text: 'Loading Rotating tunnel…',
      opaque: true,
      spinner: true,
      action: null,
    });
    expect(describeLoading(facts({ waitingForPicture: true })).opaque).toBe(false);
  });

  it('offers "Retry now" while waiting to reconnect, and a reload when out of date', () => {
    const down = describeLoading(facts({ connected: false, linkNotice: 'Reconnecting…', retryInMs: 3800 }));
    expect(down).toMatchObject({ visible: true, text: 'Reconnecting… (next try in 4 s)', action: 'retry', spinner: false });
    expect(describeLoading(facts({ connected: false, linkNotice: 'Reconnecting…' }))).toMatchObject({ action: null, spinner: true });
    expect(describeLoading(facts({ connected: false })).text).toBe('Connecting…');
    expect(describeLoading(facts({ fatal: 'out of date — reload', connected: false })).action).toBe('reload');
  });
});

describe('address bar', () => {
  it('follows the room and scene, keeping other parameters', () => {
    expect(pageUrl('http://h:8080/', 'lobby', '1-3d-portal')).toBe('http://h:8080/?room=lobby&scene=1-3d-portal');
    expect(pageUrl('http://h/?scene=2-simple-portal&debug=1&room=x', 'x', '3-infinite-tunnel')).toBe(
      'http://h/?scene=3-infinite-tunnel&debug=1&room=x',
    );
    expect(pageUrl('http://h/?room=x&scene=y', 'x', null)).toBe('http://h/?room=x');
  });
});

describe('shared rooms', () => {
  const switched = (chosen_by: number, chosen_by_name: string): RoomMessage => ({
    type: 'room',
    room: 'lobby',
    scene: '7-rotating-tunnel',
    scene_name: 'Rotating tunnel',
    viewers: [],
    creator: 1,
    locked: false,
    chosen_by,
    chosen_by_name,
  });

  it('says who switched the scene', () => {
    expect(switchNotice(switched(4, 'Béla'), 2)).toBe('Béla switched the room to Rotating tunnel');
    expect(switchNotice(switched(4, ''), 2)).toBe('Viewer 4 switched the room to Rotating tunnel');
    expect(switchNotice(switched(2, 'Ana'), 2)).toBe('You switched the room to Rotating tunnel');
  });

  it('names viewers, this one marked', () => {
    expect(viewerLabel({ id: 3, name: 'Ana' }, 3)).toBe('Ana (you)');
    expect(viewerLabel({ id: 5, name: '' }, 3)).toBe('Viewer 5');
  });

  it('tells the page of a switch someone chose, not of the room it joined', () => {
    const seen: string[] = [];
    const session = new ViewerSession(() => true, 'lobby', null, {
      changed: () => undefined,
      serverError: () => undefined,
      fatal: () => undefined,
      sceneSwitched: (room) => seen.push(`${room.chosen_by}:${room.scene}`),
    });
    session.socketOpened();
    session.received({ ...switched(0, ''), scene: '1-3d-portal' });
    session.received(switched(4, 'Béla'));
    session.received({ ...switched(4, 'Béla'), viewers: [] }); // the same scene again: no news
    expect(seen).toEqual(['4:7-rotating-tunnel']);
  });
});

describe('a pose in the link', () => {
  it('round-trips through Copy link and ?pose=', () => {
    const pose = { position: [650.04, -0.01, 123.456] as [number, number, number], yawDeg: -29.96, pitchDeg: 4.44 };
    const link = pageUrl('http://h/?room=a', 'a', '4-compressed-tunnel', pose);
    const read = readUrlOptions(new URL(link).search);
    expect(read.scene).toBe('4-compressed-tunnel');
    expect(read.pose).toEqual({ position: [650, 0, 123.5], yawDeg: -30, pitchDeg: 4.4 });
    expect(read.warnings).toEqual([]);
    // The address bar drops it: a reload starts at the scene's start.
    expect(new URL(pageUrl(link, 'a', '4-compressed-tunnel')).searchParams.has('pose')).toBe(false);
  });

  it('refuses what the server would', () => {
    expect(parsePose('1,2,3,4')).toBeNull();
    expect(parsePose('1,2,3,4,90')).toBeNull();
    expect(parsePose('1,2,1e9,0,0')).toBeNull();
    expect(parsePose('1,,3,0,0')).toBeNull();
    expect(readUrlOptions('?pose=nonsense').warnings).toHaveLength(1);
  });
});
