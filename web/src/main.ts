// Wires the page together: the socket, the viewer session, the frame decoder and canvas, input,
// the overlay, the scene menu and on-screen notices.

import './style.css';
import { Connection, webSocketUrl } from './connection';
import { createDebugState } from './debug-state';
import { FrameMetrics } from './frame-metrics';
import { CanvasPresenter, decodeJpeg } from './frame-presenter';
import { InputController } from './input';
import { LatestOnlyDecoder } from './latest-only-decoder';
import { NoticeBoard } from './notices';
import { Overlay, formatOverlay } from './overlay';
import { decodeFrame, ProtocolError, type FrameHeader } from './protocol';
import { SceneMenu } from './scene-menu';
import { ViewerSession } from './session';
import { readUrlOptions } from './url-options';
import { debounce, measureView } from './view-size';

/** How often accumulated input is sent (the server simulates at 120 Hz). */
const INPUT_INTERVAL_MS = 8;
const OVERLAY_INTERVAL_MS = 250;
const RESIZE_DEBOUNCE_MS = 150;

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
const notices = new NoticeBoard(element('status', HTMLDivElement), element('flashes', HTMLDivElement));
const overlay = new Overlay(element('overlay', HTMLPreElement));
const metrics = new FrameMetrics();
const debug = createDebugState(options.room);
const now = (): number => performance.now();

const connection: Connection = new Connection(webSocketUrl(location, options.room), {
  opened() {
    debug.connections++;
    session.socketOpened();
  },
  text(message) {
    if (message.type === 'welcome') connection.confirmHealthy();
    session.received(message);
  },
  frame(data) {
    try {
      const { header, jpeg } = decodeFrame(data);
      metrics.received(data.byteLength, now());
      decoder.push({ header, jpeg, bytes: data.byteLength });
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
    if (retryInMs === null) {
      if (meaning.reconnect === 'never') notices.setFatal(meaning.notice);
    } else {
      notices.setStatus(meaning.notice);
    }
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
    notices.setFatal(notice);
    connection.stop();
  },
});

const decoder = new LatestOnlyDecoder<ReceivedFrame, ImageBitmap>({
  decode: (frame) => decodeJpeg(frame.jpeg),
  decoded(frame, image) {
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

const menu = new SceneMenu(
  element('scene-menu', HTMLSelectElement),
  (sceneId) => session.selectScene(sceneId),
  () => canvas.focus(),
);

const input = new InputController(canvas, {
  moveKey: (key, down) => session.moveKey(key, down),
  look: (dx, dy) => session.look(dx, dy),
  toggleShading: () => session.toggleShading(),
  reset: () => session.reset(),
  toggleMode: () => session.toggleMode(),
  sceneKey(digit) {
    if (session.selectSceneByKey(digit) === null) notices.flash(`No scene on key ${digit}`, 2000);
  },
  toggleOverlay() {
    overlay.toggle();
    refresh();
  },
  pointerLockChanged: refresh,
});

/** Brings the debug object, overlay, menu and status line up to date (cheap: a few strings). */
function refresh(): void {
  if (session.ready) notices.setStatus(null);
  menu.setScenes(session.scenes, session.room?.scene ?? null, session.ready);
  const at = now();
  const stats = session.stats;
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
    notices: notices.visibleTexts(),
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
  session.setViewSize(size);
}

const sendViewSoon = debounce(applyViewSize, RESIZE_DEBOUNCE_MS);
window.addEventListener('resize', () => {
  // Redraw at the new size at once; tell the server only once the resizing has settled.
  presenter.resize(measureView(canvas, window.devicePixelRatio));
  sendViewSoon();
});

for (const warning of options.warnings) notices.flash(warning, 8000);
notices.setStatus('Connecting…');
input.attach();
applyViewSize();
connection.start();
setInterval(() => session.flushInput(), INPUT_INTERVAL_MS);
// Rates (fps, kB/s) decay while nothing arrives, so refresh on a timer too.
setInterval(refresh, OVERLAY_INTERVAL_MS);
refresh();
