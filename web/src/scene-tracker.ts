// Which scene the page wants to show and whether a frame may show it. The server switches a
// room's scene only once the scene has loaded (seconds, the first time), and a new room starts
// with the default scene and switches to the one asked for; meanwhile frames of the old scene keep
// coming, and one may still follow the `room` message announcing the switch. So: no frame is
// drawn while the room does not show the wanted scene, and after a switch only frames whose
// `last_input_seq` reaches an input sent once the switch was known (the fence) are drawn.

import type { FrameHeader, RoomMessage } from './protocol-types';

/**
 * What the session must do when the room shows the wanted scene:
 * - `fresh`: no frame was asked for on this connection yet; send `view` and restore mode and keys.
 * - `fence`: frames are streaming and some may show the old scene: send an input (restoring mode
 *   and keys), mark it as the fence, and `view` again so that a frame past the fence comes.
 */
export type ReadyAction = 'fresh' | 'fence';

export class SceneTracker {
  /** The scene this page is after: asked for in the URL, selected, or the room's. */
  wanted: string | null;
  /** The scene of the picture on the canvas (null: nothing drawn yet). */
  showing: string | null = null;
  /** Frames with an older `last_input_seq` than this may show the previous scene. */
  private fenceSeq = 0;
  private ready = false;
  /** Asked for `wanted` in `join`: a room that starts with another scene will switch to it. */
  private joinedAsking = false;
  /** Sent `select_scene` for `wanted` and the room has not switched yet. */
  private selecting = false;
  /** A frame of the wanted scene was drawn since it became ready on this connection. */
  private drawnSinceReady = false;

  constructor(initialScene: string | null) {
    this.wanted = initialScene;
  }

  /** The room shows the wanted scene and frames of it may be drawn. */
  get isReady(): boolean {
    return this.ready;
  }

  /** True until a frame of the wanted scene is on the canvas (loading, or after a reconnect). */
  get waitingForPicture(): boolean {
    return !this.ready || !this.drawnSinceReady;
  }

  /** A new connection: nothing is known about the room yet. */
  connectionOpened(): void {
    this.ready = false;
    this.fenceSeq = 0;
    this.joinedAsking = false;
    this.selecting = false;
    this.drawnSinceReady = false;
  }

  /** `join` went out asking for `scene` (null: whatever the room shows). */
  joined(scene: string | null): void {
    this.joinedAsking = scene !== null;
    if (scene === null) this.wanted = null;
  }

  /** `select_scene` went out. */
  selected(scene: string): void {
    this.wanted = scene;
    this.selecting = true;
    this.ready = false;
    this.drawnSinceReady = false;
  }

  /**
   * The server refused the scene asked for (unknown, or it failed to load): settle for what the
   * room shows. Before any `room` message the session joins again without a scene.
   */
  refused(room: RoomMessage | null, viewSent: boolean): ReadyAction | null {
    this.joinedAsking = false;
    this.selecting = false;
    if (room === null) {
      this.wanted = null;
      return null;
    }
    this.wanted = room.scene;
    this.ready = true;
    // The picture left on the canvas is the room's again, unless the room switched meanwhile.
    this.drawnSinceReady = this.showing === room.scene;
    if (!viewSent) return 'fresh';
    return this.drawnSinceReady ? null : 'fence';
  }

  /**
   * A `room` message. Returns what to do when the room now shows the wanted scene (null when it
   * does not, or nothing changed). `me` is this viewer's id; `viewSent` whether `view` went out.
   */
  roomReported(room: RoomMessage, me: number | null, viewSent: boolean): ReadyAction | null {
    if (this.ready && room.scene === this.wanted) return null; // viewers came or went
    if (room.scene !== this.wanted) {
      // Wait for the switch we asked for: our own selection, or a room just made for us (it
      // starts with the default scene; a room others are in shows its scene, whatever we asked).
      const alone = room.viewers.every((viewer) => viewer.id === me);
      const switchComing = this.selecting || (this.joinedAsking && alone);
      if (switchComing) return null;
      this.wanted = room.scene; // someone else switched, or the room had its own scene
    }
    this.joinedAsking = false;
    this.selecting = false;
    this.ready = true;
    this.drawnSinceReady = false;
    return viewSent ? 'fence' : 'fresh';
  }

  /** The input with this seq went out after the switch was known. */
  fenced(seq: number): void {
    this.fenceSeq = seq;
  }

  /** Whether a frame with this header may be drawn (checked on arrival and again once decoded). */
  accepts(header: FrameHeader): boolean {
    return this.ready && header.last_input_seq >= this.fenceSeq;
  }

  /** An accepted frame was drawn. */
  drawn(): void {
    this.showing = this.wanted;
    this.drawnSinceReady = true;
  }
}
