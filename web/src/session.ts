// One viewer's conversation with the server, independent of the DOM and the socket so it can be
// tested with a fake `send`: hello -> welcome -> join -> room -> view, then input, acks and the
// user's commands. Each new connection starts it again and restores what the server forgot
// about a lost viewer: its room (and the room's scene), shading, mode and the keys still held.

import { InputBatcher } from './input-batcher';
import { LatencyTracker } from './latency';
import {
  encodeAck,
  encodeHello,
  encodeInput,
  encodeJoin,
  encodeReset,
  encodeSelectScene,
  encodeShading,
  encodeView,
  PROTOCOL_VERSION,
  type ErrorMessage,
  type FrameHeader,
  type Mode,
  type MoveKey,
  type RoomMessage,
  type SceneEntry,
  type ServerMessage,
  type Shading,
  type StatsMessage,
  type WelcomeMessage,
} from './protocol';
import { OUT_OF_DATE_NOTICE } from './close-reasons';
import { ServerSyncedSetting } from './server-synced';
import { SlidingWindow } from './sliding-window';
import type { ViewSize } from './view-size';

export const CLIENT_NAME = 'bolyai-web/1';

/**
 * The server closes a viewer that sends over 200 messages a second for 2 seconds. Acks and
 * commands always go; input is held back (and keeps accumulating) once this many messages went
 * out in the last second, so input at 125 Hz plus an ack per frame can never get us closed.
 */
export const INPUT_MESSAGE_BUDGET_PER_SECOND = 150;

/** Shading and mode the server starts a viewer with, assumed until `stats` says otherwise. */
const DEFAULT_SHADING: Shading = 'phong';
const DEFAULT_MODE: Mode = 'walk';

export interface SessionListener {
  /** Anything shown changed (room, scenes, stats, connection state). */
  changed(): void;
  /** The server reported an error; show it for a while. */
  serverError(error: ErrorMessage): void;
  /** The page cannot talk to this server at all; show it and stop reconnecting. */
  fatal(notice: string): void;
}

export class ViewerSession {
  welcome: WelcomeMessage | null = null;
  scenes: SceneEntry[] = [];
  room: RoomMessage | null = null;
  stats: StatsMessage | null = null;
  readonly shading = new ServerSyncedSetting<Shading>();
  readonly mode = new ServerSyncedSetting<Mode>();
  readonly latency = new LatencyTracker();

  private readonly input = new InputBatcher();
  private readonly sentMessages = new SlidingWindow(1000);
  private readonly heldKeys = new Set<MoveKey>();
  private socketOpen = false;
  private inRoom = false;
  private joinedWithScene: string | null = null;
  private lastSeq = 0;
  private viewSize: ViewSize | null = null;
  private sentView: ViewSize | null = null;
  /** The scene the room showed last: a room recreated after a server restart starts with it. */
  private lastRoomScene: string | null;

  constructor(
    private readonly send: (text: string) => boolean,
    private readonly roomName: string,
    initialScene: string | null,
    private readonly listener: SessionListener,
    private readonly clock: () => number = () => performance.now(),
  ) {
    this.lastRoomScene = initialScene;
  }

  /** Has the server welcomed this connection? */
  get connected(): boolean {
    return this.welcome !== null;
  }

  /** In a room, so the server is streaming frames and accepting input. */
  get ready(): boolean {
    return this.inRoom;
  }

  // ---- connection lifecycle ----

  socketOpened(): void {
    this.socketOpen = true;
    this.inRoom = false;
    this.lastSeq = 0; // seq is per viewer, and a new connection is a new viewer
    this.latency.reset();
    this.input.clear();
    this.sentView = null;
    this.transmit(encodeHello(CLIENT_NAME));
  }

  socketClosed(): void {
    this.socketOpen = false;
    this.inRoom = false;
    this.welcome = null;
    this.input.clear();
    this.listener.changed();
  }

  received(message: ServerMessage): void {
    switch (message.type) {
      case 'welcome':
        if (message.protocol !== PROTOCOL_VERSION) {
          this.listener.fatal(OUT_OF_DATE_NOTICE);
          return;
        }
        this.welcome = message;
        this.join(this.lastRoomScene);
        break;
      case 'scenes':
        this.scenes = message.scenes;
        break;
      case 'room':
        this.room = message;
        this.lastRoomScene = message.scene;
        if (!this.inRoom) this.enteredRoom();
        break;
      case 'stats': {
        this.stats = message;
        const now = this.clock();
        this.shading.reportedByServer(message.shading, now);
        this.mode.reportedByServer(message.mode, now);
        break;
      }
      case 'error':
        this.receivedError(message);
        break;
    }
    this.listener.changed();
  }

  private join(scene: string | null): void {
    this.joinedWithScene = scene;
    this.transmit(scene === null ? encodeJoin(this.roomName) : encodeJoin(this.roomName, scene));
  }

  private enteredRoom(): void {
    this.inRoom = true;
    this.sendViewIfChanged();
    // The server keeps nothing for a lost viewer: restore what this page knows.
    if (this.shading.chosenByUser && this.shading.value !== null) this.transmit(encodeShading(this.shading.value));
    if (this.mode.chosenByUser && this.mode.value !== null) this.input.mode(this.mode.value);
    for (const key of this.heldKeys) this.input.key(key, true);
  }

  private receivedError(error: ErrorMessage): void {
    if (error.code === 'version_mismatch') {
      this.listener.fatal(OUT_OF_DATE_NOTICE);
      return;
    }
    // A join naming a scene this server cannot start (unknown, or it failed to load) still
    // deserves a room: join again with the server's default scene.
    const sceneRefused = error.code === 'unknown_scene' || error.code === 'scene_failed';
    if (sceneRefused && !this.inRoom && this.welcome !== null && this.joinedWithScene !== null) {
      this.lastRoomScene = null;
      this.join(null);
    }
    this.listener.serverError(error);
  }

  // ---- view size ----

  /** The canvas size changed (or is known for the first time); sent once in a room. */
  setViewSize(size: ViewSize): void {
    this.viewSize = size;
    this.sendViewIfChanged();
  }

  private sendViewIfChanged(): void {
    const size = this.viewSize;
    if (!this.inRoom || size === null) return;
    const last = this.sentView;
    if (last !== null && last.width === size.width && last.height === size.height && last.dpr === size.dpr) return;
    this.sentView = size;
    this.transmit(encodeView(size.width, size.height, size.dpr));
  }

  // ---- input ----

  moveKey(key: MoveKey, down: boolean): void {
    if (down) this.heldKeys.add(key);
    else this.heldKeys.delete(key);
    if (this.inRoom) this.input.key(key, down);
  }

  look(dx: number, dy: number): void {
    if (this.inRoom) this.input.mouse(dx, dy);
  }

  toggleMode(): Mode {
    const next: Mode = (this.mode.value ?? DEFAULT_MODE) === 'walk' ? 'fly' : 'walk';
    this.mode.setLocally(next, this.clock());
    if (this.inRoom) this.input.mode(next);
    this.listener.changed();
    return next;
  }

  /** Sends what input accumulated since the last call, if any and if the rate budget allows. */
  flushInput(): void {
    if (!this.inRoom || !this.input.hasPending) return;
    const now = this.clock();
    if (this.sentMessages.total(now) >= INPUT_MESSAGE_BUDGET_PER_SECOND) return;
    const events = this.input.take();
    if (events === null) return;
    const seq = ++this.lastSeq;
    if (this.transmit(encodeInput(seq, events))) this.latency.inputSent(seq, now);
  }

  // ---- commands ----

  toggleShading(): Shading {
    const next: Shading = (this.shading.value ?? DEFAULT_SHADING) === 'phong' ? 'lambert' : 'phong';
    this.shading.setLocally(next, this.clock());
    if (this.inRoom) this.transmit(encodeShading(next));
    this.listener.changed();
    return next;
  }

  reset(): void {
    if (this.inRoom) this.transmit(encodeReset());
  }

  selectScene(id: string): void {
    if (this.inRoom) this.transmit(encodeSelectScene(id));
  }

  /** The scene whose `key` is `digit`, selected; null when the catalog has none on that key. */
  selectSceneByKey(digit: number): SceneEntry | null {
    const scene = this.scenes.find((entry) => entry.key === digit) ?? null;
    if (scene !== null) this.selectScene(scene.id);
    return scene;
  }

  // ---- frames ----

  /** A frame was drawn: confirm the inputs it shows and acknowledge it. */
  frameDrawn(header: FrameHeader): void {
    this.latency.frameDrawn(header.last_input_seq, this.clock());
    this.frameFinished(header.frame_id);
  }

  /**
   * The client is done with a frame, drawn or not (superseded by a newer one, or undecodable).
   * Acks are flow control: an unacknowledged frame would hold one of the server's two slots.
   */
  frameFinished(frameId: number): void {
    if (this.inRoom) this.transmit(encodeAck(frameId));
  }

  private transmit(text: string): boolean {
    if (!this.socketOpen) return false;
    const sent = this.send(text);
    if (sent) this.sentMessages.add(this.clock());
    return sent;
  }
}
