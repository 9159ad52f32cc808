// Wires the page together: the socket, the viewer session, the frame decoder and canvas, input
// (keyboard, mouse, touch, gamepad), the start card, help, settings, stats overlay, loading
// screen, the scene menu, the address bar and on-screen notices.

import './style.css';
import { Connection, webSocketUrl } from './connection';
import type { Command } from './controls';
import { createDebugState } from './debug-state';
import { FrameMetrics } from './frame-metrics';
import { CanvasPresenter, decodeJpeg } from './frame-presenter';
import { browserGamepads, GamepadPoller } from './gamepad';
import { HelpOverlay } from './help-overlay';
import { InputController } from './input';
import { LatestOnlyDecoder } from './latest-only-decoder';
import { describeLoading, LoadingScreen, type LoadingView } from './loading-screen';
import { applyLookSettings, STICK_TURN_DEGREES_PER_SECOND, TurnKeys, turnCounts, type LookDelta } from './look';
import { MoveKeys } from './move-keys';
import { NoticeBoard } from './notices';
import { Overlay, formatOverlay } from './overlay';
import { decodeFrame, ProtocolError, type FrameHeader } from './protocol';
import { SceneMenu } from './scene-menu';
import { ViewerSession } from './session';
import { SettingsPanel } from './settings-panel';
import { browserStorage, SettingsStore, streamSettingsOf } from './settings';
import { StartCard } from './start-card';
import { TouchControls } from './touch-controls';
import { RoomList, switchNotice } from './room-list';
import { pageUrl, readUrlOptions } from './url-options';
import { debounce, measureView, scaleView } from './view-size';

/** How often accumulated input is sent (the server simulates at 120 Hz). */
const INPUT_INTERVAL_MS = 8;
const OVERLAY_INTERVAL_MS = 250;
const RESIZE_DEBOUNCE_MS = 150;
/** A pause in the input timer longer than this (a background tab) does not turn the view. */
const MAX_TURN_STEP_S = 0.1;

interface ReceivedFrame {
  header: FrameHeader;
  jpeg: Uint8Array<ArrayBuffer>;
  bytes: number;
}

function element<T extends HTMLElement>(id: string, type: new () => T): T {
  const found = document.getElementById(id);
  if (!(found instanceof type)) throw new Error(`index.html lacks #${id}`);
  return found;
}

const options = readUrlOptions(location.search);
const canvas = element('view', HTMLCanvasElement);
const presenter = new CanvasPresenter(canvas);
const notices = new NoticeBoard(element('flashes', HTMLDivElement));
const overlay = new Overlay(element('overlay', HTMLPreElement));
const settings = new SettingsStore(browserStorage());
const metrics = new FrameMetrics();
const debug = createDebugState(options.room);
const now = (): number => performance.now();
let fatalNotice: string | null = null;
let linkNotice: string | null = null;

const connection: Connection = new Connection(webSocketUrl(location, options.room), {
  opened() {
    debug.connections++;
    session.socketOpened();
  },
  text(message) {
    if (message.type === 'welcome') {
      connection.confirmHealthy();
      linkNotice = null;
    }
    session.received(message);
  },
  frame(data) {
    try {
      const { header, jpeg } = decodeFrame(data);
      metrics.received(data.byteLength, now());
      // Frames that may show another scene than the one wanted are acknowledged, not drawn.
      if (session.acceptsFrame(header)) decoder.push({ header, jpeg, bytes: data.byteLength });
      else session.frameFinished(header.frame_id);
    } catch (error) {
      if (!(error instanceof ProtocolError)) throw error;
      metrics.rejected();
      console.warn(`Bolyai: dropped a frame: ${error.message}`);
    }
  },
  invalidMessage(problem) {
    console.warn(`Bolyai: the server sent a message this page does not understand: ${problem}`);
  },
  closed(code, meaning, retryInMs) {
    session.socketClosed();
    decoder.clear();
    if (retryInMs === null && meaning.reconnect === 'never') fatalNotice = meaning.notice;
    linkNotice = meaning.notice;
    console.info(`Bolyai: socket closed (${code})${retryInMs === null ? '' : `, retrying in ${retryInMs} ms`}`);
    refresh();
  },
});

const session: ViewerSession = new ViewerSession((text) => connection.send(text), options.room, options.scene, {
  changed: refresh,
  serverError(error) {
    notices.flash(`Server: ${error.message} (${error.code})`);
  },
  fatal(notice) {
    fatalNotice = notice;
    connection.stop();
    refresh();
  },
  sceneSwitched(room) {
    notices.flash(switchNotice(room, session.welcome?.viewer ?? null), 6000);
  },
});
session.createLocked = options.lock;
session.placeOnArrival(options.pose, options.scene);

const decoder = new LatestOnlyDecoder<ReceivedFrame, ImageBitmap>({
  decode: (frame) => decodeJpeg(frame.jpeg),
  decoded(frame, image) {
    // The wanted scene may have changed while it decoded.
    if (!session.acceptsFrame(frame.header)) {
      image.close();
      session.frameFinished(frame.header.frame_id);
      return;
    }
    presenter.show(image);
    metrics.drawn(frame.header, frame.bytes, now());
    session.frameDrawn(frame.header);
    refresh();
  },
  superseded: (frame) => session.frameFinished(frame.header.frame_id),
  failed(frame, error) {
    metrics.rejected();
    console.warn(`Bolyai: frame ${frame.header.frame_id} did not decode: ${String(error)}`);
    session.frameFinished(frame.header.frame_id);
  },
  discard: (image) => image.close(),
});

// ---- on screen ----

const loadingScreen = new LoadingScreen(element('loading', HTMLDivElement), element('status', HTMLDivElement), element('retry', HTMLButtonElement), {
  retry: () => connection.retryNow(),
  reload: () => location.reload(),
});

const backToView = (): void => canvas.focus();

const startCardElement = element('start-card', HTMLElement);
const startCard = new StartCard(
  startCardElement,
  {
    title: element('start-card-title', HTMLElement),
    description: element('start-card-description', HTMLParagraphElement),
    hint: element('start-card-hint', HTMLParagraphElement),
    controls: element('start-card-controls', HTMLParagraphElement),
  },
  element('start-card-close', HTMLButtonElement),
  () => {
    // Focus on the card's button (or nowhere, once it is hidden) goes back to the view.
    const focused = document.activeElement;
    if (focused === null || focused === document.body || startCardElement.contains(focused)) backToView();
    refresh();
  },
);

const help = new HelpOverlay(element('help-dialog', HTMLDialogElement), element('help-content', HTMLDivElement), element('help-close', HTMLButtonElement), () => {
  backToView();
  refresh();
});

const settingsPanel = new SettingsPanel(
  element('settings-dialog', HTMLDialogElement),
  {
    name: element('setting-name', HTMLInputElement),
    sensitivity: element('setting-sensitivity', HTMLInputElement),
    sensitivityValue: element('setting-sensitivity-value', HTMLOutputElement),
    invertY: element('setting-invert-y', HTMLInputElement),
    maxFps: element('setting-max-fps', HTMLSelectElement),
    resolutionScale: element('setting-resolution', HTMLSelectElement),
    fov: element('setting-fov', HTMLInputElement),
    fovValue: element('setting-fov-value', HTMLOutputElement),
    quality: element('setting-quality', HTMLSelectElement),
    jpegQuality: element('setting-jpeg-quality', HTMLSelectElement),
    defaults: element('settings-defaults', HTMLButtonElement),
    close: element('settings-close', HTMLButtonElement),
  },
  settings,
  () => {
    backToView();
    refresh();
  },
);

const menu = new SceneMenu(element('scene-menu', HTMLSelectElement), (sceneId) => session.selectScene(sceneId), backToView);

const roomList = new RoomList(element('room-list', HTMLElement), element('room-viewers', HTMLUListElement), element('room-lock', HTMLInputElement), (locked) =>
  session.setLocked(locked),
);

const statsButton = element('stats-button', HTMLButtonElement);
const fullscreenButton = element('fullscreen-button', HTMLButtonElement);

// ---- input ----

const moveKeys = new MoveKeys((key, down) => session.moveKey(key, down));
const turnKeys = new TurnKeys();
const gamepads = new GamepadPoller(browserGamepads);

/** Every look motion goes through here: the user's sensitivity and invert-Y. */
function look(delta: LookDelta): void {
  const { dx, dy } = applyLookSettings(delta, settings.value);
  if (dx === 0 && dy === 0) return;
  session.look(dx, dy);
  debug.lookSent.dx += dx;
  debug.lookSent.dy += dy;
  startCard.dismiss();
}

function toggleFullscreen(): void {
  const leaving = document.fullscreenElement !== null;
  const request = leaving ? document.exitFullscreen() : document.documentElement.requestFullscreen();
  request.catch((error: unknown) => notices.flash(`Full screen: the browser refused (${String(error)})`));
}

async function copyLink(): Promise<void> {
  const link = pageUrl(location.href, options.room, session.scene.wanted, session.pose);
  try {
    await navigator.clipboard.writeText(link);
    notices.flash(`Link copied: ${link}`, 4000);
  } catch {
    notices.flash('Could not copy: the address bar has the link to this room and scene', 6000);
  }
}

function openDialog(toggle: () => void): void {
  input.releasePointer();
  toggle();
  refresh();
}

function runCommand(command: Command): void {
  switch (command) {
    case 'shading':
      session.toggleShading();
      break;
    case 'reset':
      session.reset();
      break;
    case 'mode':
      session.toggleMode();
      break;
    case 'stats':
      overlay.toggle();
      break;
    case 'help':
      openDialog(() => help.toggle());
      break;
    case 'settings':
      openDialog(() => settingsPanel.toggle());
      break;
    case 'fullscreen':
      toggleFullscreen();
      break;
    case 'copyLink':
      void copyLink();
      break;
    case 'previousScene':
      session.selectSceneAfter(-1);
      break;
    case 'nextScene':
      session.selectSceneAfter(1);
      break;
  }
  refresh();
}

const input = new InputController(canvas, {
  moveKey(key, down) {
    moveKeys.press('keyboard', key, down);
    if (down) startCard.dismiss();
  },
  turnKey(direction, down) {
    turnKeys.set(direction, down);
  },
  look: (dx, dy) => look({ dx, dy }),
  command: runCommand,
  sceneKey(digit) {
    if (session.selectSceneByKey(digit) === null) notices.flash(`No scene on key ${digit}`, 2000);
  },
  escape: () => startCard.dismiss(),
  pointerLockChanged() {
    if (input.pointerLocked) startCard.dismiss();
    refresh();
  },
});

const touch = new TouchControls(canvas, element('touch-stick', HTMLDivElement), element('touch-knob', HTMLDivElement), {
  moveKeys(keys) {
    moveKeys.set('touch', keys);
    if (keys.size > 0) startCard.dismiss();
  },
  look,
});

const toolbarCommands: [string, Command][] = [
  ['help-button', 'help'],
  ['settings-button', 'settings'],
  ['stats-button', 'stats'],
  ['fullscreen-button', 'fullscreen'],
  ['copy-link-button', 'copyLink'],
];
for (const [id, command] of toolbarCommands) element(id, HTMLButtonElement).addEventListener('click', () => runCommand(command));
document.addEventListener('fullscreenchange', refresh);
// The view's focus ring is for people moving around with Tab, not for every click or page load.
window.addEventListener('keydown', (event) => {
  if (event.key === 'Tab') document.body.classList.add('keyboard-focus');
});
window.addEventListener('pointerdown', () => document.body.classList.remove('keyboard-focus'));

let lastTick = now();
/** The input timer: arrow keys and gamepads turn by the time that passed, then input is sent. */
function inputTick(): void {
  const at = now();
  const seconds = Math.min(MAX_TURN_STEP_S, (at - lastTick) / 1000);
  lastTick = at;
  if (turnKeys.active) look(turnKeys.counts(seconds));
  const pad = gamepads.poll();
  debug.gamepad = pad !== null;
  if (pad !== null) {
    moveKeys.set('gamepad', pad.keys);
    if (pad.keys.size > 0) startCard.dismiss();
    look(turnCounts(pad.look.x, pad.look.y, STICK_TURN_DEGREES_PER_SECOND, seconds));
    for (const command of pad.commands) runCommand(command);
  }
  session.flushInput();
}

// ---- state to screen ----

function loadingView(): LoadingView {
  const wanted = session.wantedScene;
  return describeLoading({
    fatal: fatalNotice,
    connected: session.connected,
    linkNotice,
    retryInMs: connection.retryAt === null ? null : Math.max(0, connection.retryAt - now()),
    waitingForPicture: session.scene.waitingForPicture,
    sceneName: wanted?.name ?? null,
    pictureOfWantedScene: session.scene.showing !== null && session.scene.showing === session.scene.wanted,
  });
}

/** Brings the debug object, overlay, menu, cover and address bar up to date (cheap: a few strings). */
function refresh(): void {
  const at = now();
  const stats = session.stats;
  const wanted = session.wantedScene;
  const loading = loadingView();
  loadingScreen.show(loading);
  startCard.sceneIs(wanted);
  menu.setScenes(session.scenes, session.scene.wanted, session.ready);
  roomList.show(session.ready ? session.room : null, session.welcome?.viewer ?? null);
  statsButton.setAttribute('aria-pressed', String(overlay.visible));
  fullscreenButton.textContent = document.fullscreenElement === null ? 'Full screen' : 'Leave full screen';
  if (session.scene.wanted !== null) {
    const url = pageUrl(location.href, options.room, session.scene.wanted);
    if (url !== location.href) history.replaceState(history.state, '', url);
  }
  Object.assign(debug, {
    framesDrawn: metrics.framesDrawn,
    lastFrameId: metrics.lastHeader?.frame_id ?? null,
    lastHeader: metrics.lastHeader,
    stats,
    room: session.room,
    connected: session.connected,
    latencyMs: session.latency.last,
    latencyMedianMs: session.latency.median,
    shading: session.shading.value,
    mode: session.mode.value,
    viewer: session.welcome?.viewer ?? debug.viewer,
    scenes: session.scenes,
    framesReceived: metrics.framesReceived,
    framesRejected: metrics.framesRejected,
    pointerLockRequests: input.pointerLockRequests,
    pointerLocked: input.pointerLocked,
    pointerLockError: input.pointerLockError,
    pointerLockUnadjusted: input.unadjustedMovement,
    connectionAttempts: connection.attempts,
    notices: [...(loading.visible ? [loading.text] : []), ...notices.visibleTexts()],
    wantedScene: session.scene.wanted,
    showingScene: session.scene.showing,
    loading,
    startCard: startCard.shownSceneId,
    helpOpen: help.open,
    settingsOpen: settingsPanel.open,
    statsVisible: overlay.visible,
    touchStick: touch.stickVisible,
    settings: { ...settings.value },
    url: location.href,
  });
  overlay.show(
    formatOverlay({
      connected: session.connected,
      fps: metrics.fps(at),
      latencyLastMs: session.latency.last,
      latencyMedianMs: session.latency.median,
      kilobytesPerSecond: metrics.kilobytesPerSecond(at),
      header: metrics.lastHeader,
      frameBytes: metrics.lastFrameBytes,
      sceneName: session.room?.scene_name ?? null,
      sceneId: session.room?.scene ?? null,
      room: options.room,
      viewers: session.room?.viewers.length ?? stats?.viewers ?? null,
      position: stats?.position ?? null,
      scale: stats?.scale ?? null,
      shading: session.shading.value,
      mode: session.mode.value,
    }),
  );
}

function applyViewSize(): void {
  const size = measureView(canvas, window.devicePixelRatio);
  presenter.resize(size);
  session.setViewSize(scaleView(size, settings.value.resolutionScale));
}

function applySettings(): void {
  session.setMaxFps(settings.value.maxFps);
  session.setStreamSettings(streamSettingsOf(settings.value));
  session.setName(settings.value.name);
  applyViewSize();
  refresh();
}

const sendViewSoon = debounce(applyViewSize, RESIZE_DEBOUNCE_MS);
window.addEventListener('resize', () => {
  // Redraw at the new size at once; tell the server only once the resizing has settled.
  presenter.resize(measureView(canvas, window.devicePixelRatio));
  sendViewSoon();
});

for (const warning of options.warnings) notices.flash(warning, 8000);
settings.onChange(applySettings);
input.attach();
touch.attach();
applySettings();
connection.start();
setInterval(inputTick, INPUT_INTERVAL_MS);
// Rates (fps, kB/s) and the retry countdown change while nothing arrives, so refresh on a timer too.
setInterval(refresh, OVERLAY_INTERVAL_MS);
refresh();
