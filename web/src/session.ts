// One viewer's conversation with the server, independent of the DOM and the socket so it can be
// tested with a fake `send`: hello -> welcome -> join -> room -> view, then input, acks and the
// user's commands. Each new connection starts it again and restores what the server forgot
// about a lost viewer: its room (and the room's scene), shading, mode and the keys still held.
// A scene switch resets every body in the room, so mode and held keys are restored after each
// one too; which frames may be drawn around a switch is the scene tracker's business.

import { AckPacer, type AckTimers } from './ack-pacer';
import { InputBatcher } from './input-batcher';
import { LatencyTracker } from './latency';
import {
  encodeAck,
  encodeHello,
  encodeInput,
  encodeJoin,
  encodeLock,
  encodePlace,
  encodeReset,
  encodeSelectScene,
  encodeSettings,
  encodeShading,
  encodeView,
  PROTOCOL_VERSION,
  type ErrorMessage,
  type Pose,
  type FrameHeader,
  type Mode,
  type MoveKey,
  type RoomMessage,
  type SceneEntry,
  type ServerMessage,
  type SettingsMessage,
  type Shading,
  type StatsMessage,
  type WelcomeMessage,
} from './protocol';
import { OUT_OF_DATE_NOTICE } from './close-reasons';
import { SceneTracker, type ReadyAction } from './scene-tracker';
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

/** The `settings` message's fields, left out for the server's defaults. */
export type StreamSettings = Omit<SettingsMessage, 'type'>;

export interface SessionListener {
  /** Anything shown changed (room, scenes, stats, connection state). */
  changed(): void;
  /** The server reported an error; show it for a while. */
  serverError(error: ErrorMessage): void;
  /** The page cannot talk to this server at all; show it and stop reconnecting. */
  fatal(notice: string): void;
  /** The room switched scenes by another viewer's choice: tell the user who. */
  sceneSwitched?(room: RoomMessage): void;
}

export class ViewerSession {
  welcome: WelcomeMessage | null = null;
  scenes: SceneEntry[] = [];
  room: RoomMessage | null = null;
  stats: StatsMessage | null = null;
  readonly shading = new ServerSyncedSetting<Shading>();
  readonly mode = new ServerSyncedSetting<Mode>();
  readonly latency = new LatencyTracker();
  readonly scene: SceneTracker;

  private readonly input = new InputBatcher();
  private readonly sentMessages = new SlidingWindow(1000);
  private readonly heldKeys = new Set<MoveKey>();
  private readonly acks: AckPacer;
  private socketOpen = false;
  private inRoom = false;
  private joinedWithScene: string | null = null;
  private lastSeq = 0;
  private viewSize: ViewSize | null = null;
  private sentView: ViewSize | null = null;
  /** Field of view and quality (`settings`), as JSON: compared to skip sending what is known. */
  private streamSettings = '{}';
  private name = '';
  /** A room this page creates is locked: only this viewer switches its scenes (`?lock=1`). */
  createLocked = false;
  /** Where a shared link said to stand, and in which scene: asked for once, when the room first shows it. */
  private startPose: { pose: Pose; scene: string } | null = null;

  constructor(
    private readonly send: (text: string) => boolean,
    private readonly roomName: string,
    initialScene: string | null,
    private readonly listener: SessionListener,
    private readonly clock: () => number = () => performance.now(),
    timers?: AckTimers,
  ) {
    this.scene = new SceneTracker(initialScene);
    this.acks = new AckPacer((frameId) => this.transmit(encodeAck(frameId)), timers);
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
    this.stats = null; // the last connection's
    this.latency.reset();
    this.input.clear();
    this.sentView = null;
    this.scene.connectionOpened();
    this.acks.clear();
    this.transmit(encodeHello(CLIENT_NAME));
  }

  socketClosed(): void {
    this.socketOpen = false;
    this.inRoom = false;
    this.welcome = null;
    this.input.clear();
    this.acks.clear();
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
        this.join(this.scene.wanted);
        break;
      case 'scenes':
        this.scenes = message.scenes;
        break;
      case 'room': {
        const previous = this.room;
        this.room = message;
        // The last stats tell of a body in the scene before: none until the next (Copy link's pose).
        if (previous !== null && previous.scene !== message.scene) this.stats = null;
        // Others' choices only: this viewer knows what it chose.
        const chosenByOther = message.chosen_by !== 0 && message.chosen_by !== this.welcome?.viewer;
        if (previous !== null && previous.scene !== message.scene && chosenByOther) this.listener.sceneSwitched?.(message);
        if (!this.inRoom) this.enteredRoom();
        this.perform(this.scene.roomReported(message, this.welcome?.viewer ?? null, this.sentView !== null));
        break;
      }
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
    this.scene.joined(scene);
    this.transmit(encodeJoin(this.roomName, scene ?? undefined, this.name || undefined, this.createLocked || undefined));
  }

  private enteredRoom(): void {
    this.inRoom = true;
    // The server keeps nothing for a lost viewer: restore what this page knows. Shading belongs
    // to the connection; mode and keys to the body, restored once the room shows our scene.
    const shading = this.shading.chosen;
    if (shading !== null) this.transmit(encodeShading(shading));
    if (this.streamSettings !== '{}') this.transmit(encodeSettings(JSON.parse(this.streamSettings) as StreamSettings));
  }

  /** The room shows the wanted scene: ask for frames of it (scene-tracker.ts says how). */
  private perform(action: ReadyAction | null): void {
    if (action === null) return;
    if (action === 'fresh') {
      if (this.startPose !== null && this.room?.scene === this.startPose.scene) this.transmit(encodePlace(this.startPose.pose));
      this.startPose = null;
      this.sendViewIfChanged();
      const mode = this.mode.chosen;
      if (mode !== null) this.input.mode(mode);
      for (const key of this.heldKeys) this.input.key(key, true);
      return;
    }
    // The switch reset our body: its mode (and held keys) go in the fence input.
    this.input.mode(this.mode.chosen ?? DEFAULT_MODE);
    for (const key of this.heldKeys) this.input.key(key, true);
    const seq = this.sendInput();
    if (seq !== null) this.scene.fenced(seq);
    this.sentView = null; // a new `view` is answered with a new frame, past the fence
    this.sendViewIfChanged();
  }

  private receivedError(error: ErrorMessage): void {
    if (error.code === 'version_mismatch') {
      this.listener.fatal(OUT_OF_DATE_NOTICE);
      return;
    }
    // A locked room refuses the switch as a failed load would: the page keeps the room's scene.
    const sceneRefused = error.code === 'unknown_scene' || error.code === 'scene_failed' || error.code === 'room_locked';
    if (sceneRefused && this.welcome !== null) {
      if (!this.inRoom && this.joinedWithScene !== null) {
        // A join naming a scene this server cannot start still deserves a room: join again
        // with the server's default scene.
        this.scene.refused(null, false);
        this.join(null);
      } else if (this.inRoom) {
        this.perform(this.scene.refused(this.room, this.sentView !== null));
      }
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
    // No frames are asked for before the room shows our scene (a new room starts with another).
    if (!this.inRoom || size === null || (this.sentView === null && !this.scene.isReady)) return;
    const last = this.sentView;
    if (last !== null && last.width === size.width && last.height === size.height && last.dpr === size.dpr) return;
    this.sentView = size;
    this.transmit(encodeView(size.width, size.height, size.dpr));
  }

  /** The viewer's field of view and quality; sent when they change, and again on each new connection. */
  setStreamSettings(settings: StreamSettings): void {
    const text = JSON.stringify(settings);
    if (text === this.streamSettings) return;
    this.streamSettings = text;
    if (this.inRoom) this.transmit(encodeSettings(settings));
  }

  /** How the others see this viewer; a new name goes to the room at once (a `join` of the room it is in). */
  setName(name: string): void {
    if (name === this.name) return;
    this.name = name;
    if (this.inRoom && name !== '') this.transmit(encodeJoin(this.roomName, undefined, name));
  }

  /** The pose a shared link gives in its scene, taken when the room first shows that scene (not if it shows another). */
  placeOnArrival(pose: Pose | null, scene: string | null): void {
    this.startPose = pose === null || scene === null ? null : { pose, scene };
  }

  /** Where this viewer stands and looks, from the last `stats`: what "Copy link" shares. */
  get pose(): Pose | null {
    const stats = this.stats;
    return stats === null ? null : { position: stats.position, yawDeg: stats.yaw_deg, pitchDeg: stats.pitch_deg };
  }

  /** Locks or unlocks the room (the server refuses it from anyone but the room's creator). */
  setLocked(locked: boolean): void {
    if (this.inRoom) this.transmit(encodeLock(locked));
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
    if (this.sentMessages.total(this.clock()) >= INPUT_MESSAGE_BUDGET_PER_SECOND) return;
    this.sendInput();
  }

  /** One `input` with what is pending; its seq, or null when nothing went. */
  private sendInput(): number | null {
    const events = this.input.take();
    if (events === null) return null;
    const seq = ++this.lastSeq;
    if (!this.transmit(encodeInput(seq, events))) return null;
    this.latency.inputSent(seq, this.clock());
    return seq;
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

  /** Switches the room's scene (not when it shows that scene already: that would reset everyone). */
  selectScene(id: string): void {
    if (!this.inRoom || (id === this.scene.wanted && this.scene.isReady)) return;
    this.scene.selected(id);
    this.transmit(encodeSelectScene(id));
    this.listener.changed();
  }

  /** The catalog entry of the scene this page wants to show (being loaded, or shown). */
  get wantedScene(): SceneEntry | null {
    return this.scenes.find((entry) => entry.id === this.scene.wanted) ?? null;
  }

  /** The scene `step` places after (or before, negative) the wanted one in the catalog, selected. */
  selectSceneAfter(step: number): SceneEntry | null {
    if (this.scenes.length === 0) return null;
    const at = this.scenes.findIndex((entry) => entry.id === this.scene.wanted);
    const next = this.scenes[(((at + step) % this.scenes.length) + this.scenes.length) % this.scenes.length] ?? null;
    if (next !== null) this.selectScene(next.id);
    return next;
  }

  /** The scene whose `key` is `digit`, selected; null when the catalog has none on that key. */
  selectSceneByKey(digit: number): SceneEntry | null {
    const scene = this.scenes.find((entry) => entry.key === digit) ?? null;
    if (scene !== null) this.selectScene(scene.id);
    return scene;
  }

  // ---- frames ----

  /** Whether a frame may be drawn: it shows the scene wanted (checked again once decoded). */
  acceptsFrame(header: FrameHeader): boolean {
    return this.inRoom && this.scene.accepts(header);
  }

  /** A frame was drawn: confirm the inputs it shows and acknowledge it. */
  frameDrawn(header: FrameHeader): void {
    this.latency.frameDrawn(header.last_input_seq, this.clock());
    this.scene.drawn();
    this.frameFinished(header.frame_id);
  }

  /**
   * The client is done with a frame, drawn or not (superseded, undecodable or not wanted).
   * Acks are flow control: an unacknowledged frame would hold one of the server's two slots;
   * the frame-rate cap paces them.
   */
  frameFinished(frameId: number): void {
    if (this.inRoom) this.acks.finished(frameId);
  }

  /** The frame-rate cap (0: none). */
  setMaxFps(fps: number): void {
    this.acks.setMaxFps(fps);
  }

  private transmit(text: string): boolean {
    if (!this.socketOpen) return false;
    const sent = this.send(text);
    if (sent) this.sentMessages.add(this.clock());
    return sent;
  }
}
