// The client's logic without a browser: the viewer session's conversation (with a fake socket
// and clock), input batching, latency, the newest-frame-only decoder, backoff and close codes.

import { describe, expect, it } from 'vitest';
import { Backoff } from '../src/backoff';
import { describeClose, OUT_OF_DATE_NOTICE } from '../src/close-reasons';
import { webSocketUrl } from '../src/connection';
import { InputBatcher } from '../src/input-batcher';
import { LatencyTracker } from '../src/latency';
import { LatestOnlyDecoder } from '../src/latest-only-decoder';
import { formatOverlay } from '../src/overlay';
import { validateClientText, type ClientMessage, type FrameHeader, type ServerMessage } from '../src/protocol';
import { ServerSyncedSetting } from '../src/server-synced';
import { INPUT_MESSAGE_BUDGET_PER_SECOND, ViewerSession, type SessionListener } from '../src/session';
import { median, SlidingWindow } from '../src/sliding-window';
import { readUrlOptions } from '../src/url-options';

const WELCOME: ServerMessage = { type: 'welcome', protocol: 1, viewer: 7, instance: 'test-instance', max_width: 1920, max_height: 1080, tick_hz: 120 };
const SCENES: ServerMessage = {
  type: 'scenes',
  scenes: [
    { id: '1-3d-portal', name: '3D portal', key: 1 },
    { id: '3-infinite-tunnel', name: 'Infinite tunnel', key: 3 },
    { id: 'bigger-inside', name: 'Bigger inside', key: 0 },
  ],
};
const room = (scene: string): ServerMessage => ({
  type: 'room',
  room: 'lobby',
  scene,
  scene_name: scene,
  viewers: [{ id: 7, scale: 1, name: '', colour: '#d9a441' }],
  creator: 7,
  locked: false,
  chosen_by: 0,
  chosen_by_name: '',
});
const header = (frame_id: number, last_input_seq: number): FrameHeader => ({
  flags: 0,
  frame_id,
  last_input_seq,
  width: 800,
  height: 600,
  render_us: 1000,
  encode_us: 500,
  samples: 1,
});

/** A session over a fake socket that records (and validates) everything sent. */
function harness(initialScene: string | null = null) {
  const sent: ClientMessage[] = [];
  const events: string[] = [];
  let time = 1000;
  const listener: SessionListener = {
    changed: () => undefined,
    serverError: (error) => events.push(`error:${error.code}`),
    fatal: (notice) => events.push(`fatal:${notice}`),
  };
  const session = new ViewerSession(
    (text) => {
      const result = validateClientText(text);
      if (!result.ok) throw new Error(`the session sent an invalid message: ${text}`);
      sent.push(result.message);
      return true;
    },
    'lobby',
    initialScene,
    listener,
    () => time,
  );
  const advance = (ms: number): void => {
    time += ms;
  };
  const connect = (scene = '1-3d-portal'): void => {
    session.socketOpened();
    session.received(WELCOME);
    session.received(SCENES);
    session.received(room(scene));
  };
  const types = (): string[] => sent.map((message) => message.type);
  return { session, sent, events, advance, connect, types };
}

describe('viewer session', () => {
  it('says hello, joins on welcome, sends its view once in the room', () => {
    const { session, sent, types } = harness('3-infinite-tunnel');
    session.setViewSize({ width: 800, height: 600, dpr: 2 });
    expect(sent).toEqual([]); // nothing before the socket opens
    session.socketOpened();
    expect(sent).toEqual([{ type: 'hello', protocol: 1, client: 'bolyai-web/1' }]);
    session.received(WELCOME);
    expect(sent[1]).toEqual({ type: 'join', room: 'lobby', scene: '3-infinite-tunnel' });
    expect(types()).toEqual(['hello', 'join']); // no view before the room exists
    session.received(room('3-infinite-tunnel'));
    expect(sent[2]).toEqual({ type: 'view', width: 800, height: 600, dpr: 2 });
    session.setViewSize({ width: 800, height: 600, dpr: 2 });
    expect(sent).toHaveLength(3); // unchanged size: not sent again
    session.setViewSize({ width: 1024, height: 600, dpr: 2 });
    expect(sent[3]).toEqual({ type: 'view', width: 1024, height: 600, dpr: 2 });
  });

  it('sends accumulated input with increasing seqs and measures latency from frame headers', () => {
    const { session, sent, advance, connect } = harness();
    connect();
    session.moveKey('w', true);
    session.look(3, -1);
    session.look(2, 1);
    session.flushInput();
    session.flushInput(); // nothing pending: nothing sent
    session.moveKey('w', false);
    session.flushInput();
    const inputs = sent.filter((message) => message.type === 'input');
    expect(inputs).toEqual([
      {
        type: 'input',
        seq: 1,
        events: [
          { kind: 'key', key: 'w', down: true },
          { kind: 'mouse', dx: 5, dy: 0 },
        ],
      },
      { type: 'input', seq: 2, events: [{ kind: 'key', key: 'w', down: false }] },
    ]);
    advance(40);
    session.frameDrawn(header(5, 1));
    expect(session.latency.last).toBe(40);
    expect(sent.at(-1)).toEqual({ type: 'ack', frame: 5 });
    advance(10);
    session.frameDrawn(header(6, 2));
    expect(session.latency.last).toBe(50);
  });

  it('holds input back rather than exceed the server rate limit', () => {
    const { session, sent, connect, advance } = harness();
    connect();
    for (let i = 0; i < 400; i++) {
      session.look(1, 0);
      session.flushInput();
      session.frameFinished(i);
      advance(2); // 500 attempts a second
    }
    // Over the 0.8 s, the sliding one-second count never passes the budget plus the acks.
    expect(sent.filter((message) => message.type === 'input').length).toBeLessThan(INPUT_MESSAGE_BUDGET_PER_SECOND);
    expect(sent.filter((message) => message.type === 'ack')).toHaveLength(400);
    const moved = sent.flatMap((message) => (message.type === 'input' ? message.events : []));
    // Nothing is lost: held-back motion goes out with a later message.
    advance(2000);
    session.flushInput();
    const all = sent.flatMap((message) => (message.type === 'input' ? message.events : []));
    const total = all.reduce((sum, event) => sum + (event.kind === 'mouse' ? event.dx : 0), 0);
    expect(moved.length).toBeLessThan(all.length);
    expect(total).toBe(400);
  });

  it('restores room scene, shading, mode and held keys after a reconnect', () => {
    const { session, sent, connect, advance } = harness();
    session.setViewSize({ width: 640, height: 360, dpr: 1 });
    connect();
    session.selectSceneByKey(3);
    session.received(room('3-infinite-tunnel'));
    expect(session.toggleShading()).toBe('lambert');
    expect(session.toggleMode()).toBe('fly');
    session.moveKey('a', true);
    session.flushInput();
    session.socketClosed();
    advance(5000);
    sent.length = 0;
    connect('3-infinite-tunnel');
    session.flushInput();
    expect(sent).toEqual([
      { type: 'hello', protocol: 1, client: 'bolyai-web/1' },
      { type: 'join', room: 'lobby', scene: '3-infinite-tunnel' },
      { type: 'shading', shading: 'lambert' },
      { type: 'view', width: 640, height: 360, dpr: 1 },
      {
        type: 'input',
        seq: 1, // a new connection is a new viewer: seqs start again
        events: [
          { kind: 'mode', mode: 'fly' },
          { kind: 'key', key: 'a', down: true },
        ],
      },
    ]);
  });

  it('joins with the default scene when the requested one is refused', () => {
    const { session, sent, events } = harness('no-such-scene');
    session.socketOpened();
    session.received(WELCOME);
    session.received({ type: 'error', code: 'unknown_scene', message: 'no such scene' });
    expect(sent.at(-1)).toEqual({ type: 'join', room: 'lobby' });
    expect(events).toEqual(['error:unknown_scene']);
  });

  it('sends field of view and quality when they change, and again on each new connection', () => {
    const { session, sent, connect } = harness();
    session.setStreamSettings({ fov_deg: 70, quality: 'auto' });
    connect();
    expect(sent.filter((message) => message.type === 'settings')).toEqual([{ type: 'settings', fov_deg: 70, quality: 'auto' }]);
    session.setStreamSettings({ fov_deg: 70, quality: 'auto' });
    session.setStreamSettings({});
    expect(sent.filter((message) => message.type === 'settings')).toHaveLength(2);
    expect(sent.at(-1)).toEqual({ type: 'settings' });
    session.socketClosed();
    sent.length = 0;
    connect();
    expect(sent.some((message) => message.type === 'settings')).toBe(false); // the defaults: nothing to restore
  });

  it('joins with its name, sends a new one at once, and locks the room it creates when asked to', () => {
    const { session, sent, connect } = harness();
    session.setName('Ana');
    session.createLocked = true;
    connect();
    expect(sent.find((message) => message.type === 'join')).toEqual({ type: 'join', room: 'lobby', name: 'Ana', locked: true });
    session.setName('Anna');
    expect(sent.at(-1)).toEqual({ type: 'join', room: 'lobby', name: 'Anna' });
    session.setLocked(false);
    expect(sent.at(-1)).toEqual({ type: 'lock', locked: false });
  });

  it('forgets the stats of the scene before a switch (their pose is not this scene’s)', () => {
    const { session, connect } = harness();
    connect();
    session.received({ type: 'stats', position: [1, 2, 3], yaw_deg: 4, pitch_deg: 5, scale: 1, mode: 'walk', shading: 'phong', render_ms: 1, encode_ms: 1, frames: 1, viewers: 1, render_scale: 1, jpeg_quality: 80, link_bytes_per_second: 0 });
    expect(session.pose).toEqual({ position: [1, 2, 3], yawDeg: 4, pitchDeg: 5 });
    session.received(room('3-infinite-tunnel'));
    expect(session.pose).toBeNull();
  });

  it('stands where a shared link says, once, when the room shows the link’s scene', () => {
    const { session, sent, connect } = harness('1-3d-portal');
    session.placeOnArrival({ position: [-150, 0, 40.5], yawDeg: 170, pitchDeg: -5 }, '1-3d-portal');
    session.setViewSize({ width: 800, height: 600, dpr: 1 });
    connect();
    const places = () => sent.filter((message) => message.type === 'place');
    expect(places()).toEqual([{ type: 'place', position: [-150, 0, 40.5], yaw_deg: 170, pitch_deg: -5 }]);
    expect(sent.findIndex((message) => message.type === 'place')).toBeLessThan(sent.findIndex((message) => message.type === 'view'));
    session.socketClosed();
    connect();
    expect(places()).toHaveLength(1); // a reconnect starts where the server puts it
  });

  it('gives up for good on a protocol mismatch', () => {
    const { session, events } = harness();
    session.socketOpened();
    session.received({ type: 'error', code: 'version_mismatch', message: 'server speaks 2' });
    expect(events).toEqual([`fatal:${OUT_OF_DATE_NOTICE}`]);
  });

  it('selects scenes by key from the catalog, and says when a key has none', () => {
    const { session, sent, connect } = harness();
    connect();
    expect(session.selectSceneByKey(3)?.id).toBe('3-infinite-tunnel');
    expect(sent.at(-1)).toEqual({ type: 'select_scene', scene: '3-infinite-tunnel' });
    expect(session.selectSceneByKey(5)).toBeNull();
  });

  it('adopts the server-reported shading only when no local change is in transit', () => {
    const { session, connect, advance } = harness();
    connect();
    const stats = (shading: 'lambert' | 'phong'): ServerMessage => ({
      type: 'stats',
      position: [0, 0, 0],
      yaw_deg: 0,
      pitch_deg: 0,
      scale: 1,
      mode: 'walk',
      shading,
      render_ms: 1,
      encode_ms: 1,
      frames: 1,
      viewers: 1,
      render_scale: 1,
      jpeg_quality: 80,
      link_bytes_per_second: 0,
    });
    session.received(stats('phong'));
    expect(session.shading.value).toBe('phong');
    session.toggleShading();
    advance(200);
    session.received(stats('phong')); // sent before the toggle arrived
    expect(session.shading.value).toBe('lambert');
    expect(session.toggleShading()).toBe('phong');
    advance(3000);
    session.received(stats('lambert'));
    expect(session.shading.value).toBe('lambert');
  });
});

describe('input batcher', () => {
  it('keeps key events in order and sums the mouse into one event', () => {
    const batcher = new InputBatcher();
    expect(batcher.take()).toBeNull();
    batcher.key('w', true);
    batcher.mouse(1.5, 2);
    batcher.key('a', true);
    batcher.mouse(-0.5, 1);
    batcher.mode('fly');
    expect(batcher.take()).toEqual([
      { kind: 'key', key: 'w', down: true },
      { kind: 'key', key: 'a', down: true },
      { kind: 'mode', mode: 'fly' },
      { kind: 'mouse', dx: 1, dy: 3 },
    ]);
    expect(batcher.hasPending).toBe(false);
  });

  it('splits what does not fit in one message, without losing anything', () => {
    const batcher = new InputBatcher();
    for (let i = 0; i < 100; i++) batcher.key('s', i % 2 === 0);
    batcher.mouse(25000, -12000);
    const first = batcher.take() ?? [];
    expect(first).toHaveLength(64);
    expect(first.at(-1)).toEqual({ kind: 'mouse', dx: 10000, dy: -10000 });
    const second = batcher.take() ?? [];
    expect(second).toHaveLength(38);
    expect(second.at(-1)).toEqual({ kind: 'mouse', dx: 10000, dy: -2000 });
    expect(batcher.take()).toEqual([{ kind: 'mouse', dx: 5000, dy: 0 }]);
    expect(batcher.take()).toBeNull();
  });
});

describe('latency tracker', () => {
  it('confirms every input up to the frame seq, reporting the newest', () => {
    const tracker = new LatencyTracker();
    tracker.inputSent(1, 0);
    tracker.inputSent(2, 8);
    tracker.inputSent(3, 16);
    tracker.frameDrawn(2, 50);
    expect(tracker.last).toBe(42);
    expect(tracker.median).toBe(46);
    tracker.frameDrawn(2, 60); // a refinement of the same state confirms nothing new
    expect(tracker.last).toBe(42);
    tracker.frameDrawn(3, 66);
    expect(tracker.last).toBe(50);
    expect(tracker.median).toBe(50); // samples 50, 42, 50
  });
});

describe('latest-only decoder', () => {
  it('decodes one at a time and skips to the newest waiting frame', async () => {
    const resolvers: (() => void)[] = [];
    const log: string[] = [];
    const decoder = new LatestOnlyDecoder<number, string>({
      decode: (frame) => new Promise((resolve) => resolvers.push(() => resolve(`image ${frame}`))),
      decoded: (frame, image) => log.push(`drawn ${frame} (${image})`),
      superseded: (frame) => log.push(`skipped ${frame}`),
      failed: (frame) => log.push(`failed ${frame}`),
      discard: (image) => log.push(`discarded ${image}`),
    });
    decoder.push(1);
    decoder.push(2);
    decoder.push(3); // 2 is superseded before it starts
    expect(resolvers).toHaveLength(1);
    resolvers[0]?.();
    await new Promise((resolve) => setTimeout(resolve, 0));
    expect(resolvers).toHaveLength(2); // now decoding 3
    decoder.clear(); // the connection went away: 3's result is unwanted
    resolvers[1]?.();
    await new Promise((resolve) => setTimeout(resolve, 0));
    expect(log).toEqual(['skipped 2', 'drawn 1 (image 1)', 'discarded image 3']);
  });
});

describe('small pieces', () => {
  it('backs off from 250 ms doubling to 5 s', () => {
    const backoff = new Backoff();
    expect([1, 2, 3, 4, 5, 6, 7].map(() => backoff.nextDelay())).toEqual([250, 500, 1000, 2000, 4000, 5000, 5000]);
    backoff.reset();
    expect(backoff.nextDelay()).toBe(250);
  });

  it('never reconnects after a protocol mismatch, slowly after deliberate closes', () => {
    expect(describeClose(4000)).toEqual({ notice: OUT_OF_DATE_NOTICE, reconnect: 'never' });
    for (const code of [4001, 4002, 4003]) expect(describeClose(code).reconnect).toBe('slow');
    expect(describeClose(4003).notice).toMatch(/full/);
    expect(describeClose(1006)).toEqual({ notice: 'Reconnecting…', reconnect: 'backoff' });
  });

  it('puts the room in the WebSocket URL, for a proxy to route on', () => {
    expect(webSocketUrl({ protocol: 'http:', host: '127.0.0.1:8080' }, 'lobby')).toBe('ws://127.0.0.1:8080/ws?room=lobby');
    expect(webSocketUrl({ protocol: 'https:', host: 'bolyai.example' }, 'e2e-two')).toBe('wss://bolyai.example/ws?room=e2e-two');
  });

  it('reads room and scene from the URL, refusing names the server would reject', () => {
    expect(readUrlOptions('')).toEqual({ room: 'lobby', scene: null, lock: false, pose: null, warnings: [] });
    expect(readUrlOptions('?room=e2e-two&scene=3-infinite-tunnel&lock=1')).toEqual({
      room: 'e2e-two',
      scene: '3-infinite-tunnel',
      lock: true,
      pose: null,
      warnings: [],
    });
    const bad = readUrlOptions('?room=../etc&scene=a/b');
    expect(bad.room).toBe('lobby');
    expect(bad.scene).toBeNull();
    expect(bad.warnings).toHaveLength(2);
  });

  it('sums a sliding window and takes medians', () => {
    const window = new SlidingWindow(1000);
    window.add(0, 5);
    window.add(500, 7);
    expect(window.total(900)).toBe(12);
    expect(window.total(1200)).toBe(7);
    expect(median([3, 1, 2])).toBe(2);
    expect(median([4, 1, 2, 3])).toBe(2.5);
    expect(median([])).toBeNull();
  });

  it('keeps a synced setting null until someone says', () => {
    const setting = new ServerSyncedSetting<string>();
    expect(setting.value).toBeNull();
    setting.reportedByServer('phong', 0);
    expect(setting.value).toBe('phong');
    expect(setting.chosen).toBeNull();
    setting.setLocally('lambert', 10);
    setting.reportedByServer('phong', 5000); // a server that forgot it
    expect(setting.value).toBe('phong');
    expect(setting.chosen).toBe('lambert');
  });

  it('formats the overlay', () => {
    const lines = formatOverlay({
      connected: true,
      fps: 30,
      latencyLastMs: 41.6,
      latencyMedianMs: 40,
      kilobytesPerSecond: 1234.4,
      header: { ...header(9, 3), flags: 1, samples: 4 },
      frameBytes: 54321,
      sceneName: 'Infinite tunnel',
      sceneId: '3-infinite-tunnel',
      room: 'lobby',
      viewers: 2,
      position: [0, 0, -12.5],
      scale: 1,
      shading: 'phong',
      mode: 'walk',
    });
    expect(lines).toEqual([
      'connected · 30 fps · 1234 kB/s',
      'latency 42 ms (median 40 ms)',
      'frame 800×600 · 54.3 kB · 4 spp (refining)',
      'render 1.0 ms · encode 0.5 ms',
      'scene Infinite tunnel (3-infinite-tunnel)',
      'room lobby · 2 viewers',
      'position 0.00 0.00 -12.50 · scale 1.000',
      'shading phong · mode walk',
    ]);
  });
});
