// Types and constants of the Bolyai wire protocol, version 1 (protocol/README.md).
// Wire structures keep the wire's field names (snake_case), so what a test or the debug
// object shows can be compared with the protocol documentation and vectors directly.

export const PROTOCOL_VERSION = 1;

/** Largest message the server accepts (the WebSocket layer closes with 1009 above it). */
export const MAX_MESSAGE_BYTES = 64 * 1024;

/** Room names and scene ids: 1-64 characters of A-Za-z0-9_- (also keeps paths out). */
export const NAME_PATTERN = /^[A-Za-z0-9_-]{1,64}$/;

export const MAX_INPUT_EVENTS = 64;
export const MAX_MOUSE_DELTA = 10000;
export const MAX_VIEW_SIZE = 16384;
export const MIN_DPR = 0.5;
export const MAX_DPR = 4;
/** Of a viewer's name, in UTF-8 bytes. */
export const MAX_VIEWER_NAME_BYTES = 64;
/** A viewer's own field of view and JPEG quality (`settings`). */
export const FOV_DEG_LIMITS = { min: 30, max: 150 } as const;
export const JPEG_QUALITY_LIMITS = { min: 10, max: 100 } as const;
export const QUALITY_MODES = ['fixed', 'auto'] as const;
export type QualityMode = (typeof QUALITY_MODES)[number];
export const MAX_UINT32 = 4294967295;
export const MAX_CLIENT_NAME_LENGTH = 128;

export type MoveKey = 'w' | 'a' | 's' | 'd';
export type Shading = 'lambert' | 'phong';
export type Mode = 'walk' | 'fly';

export const MOVE_KEYS: readonly MoveKey[] = ['w', 'a', 's', 'd'];
export const SHADINGS: readonly Shading[] = ['lambert', 'phong'];
export const MODES: readonly Mode[] = ['walk', 'fly'];

// ---- client to server ----

export interface KeyInputEvent {
  kind: 'key';
  key: MoveKey;
  down: boolean;
}
export interface MouseInputEvent {
  kind: 'mouse';
  dx: number;
  dy: number;
}
export interface ModeInputEvent {
  kind: 'mode';
  mode: Mode;
}
export type InputEvent = KeyInputEvent | MouseInputEvent | ModeInputEvent;

export interface HelloMessage {
  type: 'hello';
  protocol: number;
  client?: string;
}
export interface JoinMessage {
  type: 'join';
  room: string;
  scene?: string;
  name?: string;
  locked?: boolean;
}
export interface PlaceMessage {
  type: 'place';
  position: [number, number, number];
  yaw_deg: number;
  pitch_deg: number;
}
export const MAX_PLACE_COORDINATE = 1e7;
/** Where a body is and which way it faces: what a shared link carries. */
export interface Pose {
  position: [number, number, number];
  yawDeg: number;
  pitchDeg: number;
}
export const MAX_PITCH_DEG = 89.9;
export interface LockMessage {
  type: 'lock';
  locked: boolean;
}
export interface ViewMessage {
  type: 'view';
  width: number;
  height: number;
  dpr?: number;
}
export interface InputMessage {
  type: 'input';
  seq: number;
  events: InputEvent[];
}
export interface ShadingMessage {
  type: 'shading';
  shading: Shading;
}
export interface ResetMessage {
  type: 'reset';
}
export interface SelectSceneMessage {
  type: 'select_scene';
  scene: string;
}
export interface AckMessage {
  type: 'ack';
  frame: number;
}
/** How this viewer's frames are made; each one replaces the last, a field left out is its default. */
export interface SettingsMessage {
  type: 'settings';
  fov_deg?: number;
  jpeg_quality?: number;
  quality?: QualityMode;
}
export type ClientMessage =
  | HelloMessage
  | JoinMessage
  | ViewMessage
  | InputMessage
  | ShadingMessage
  | ResetMessage
  | SelectSceneMessage
  | AckMessage
  | SettingsMessage
  | LockMessage
  | PlaceMessage;

// ---- server to client ----

export type ErrorCode =
  | 'version_mismatch'
  | 'not_json'
  | 'bad_message'
  | 'too_large'
  | 'rate_limited'
  | 'unknown_scene'
  | 'room_full'
  | 'server_full'
  | 'not_ready'
  | 'scene_failed'
  | 'room_locked'
  | 'not_creator';

export const ERROR_CODES: readonly ErrorCode[] = [
  'version_mismatch',
  'not_json',
  'bad_message',
  'too_large',
  'rate_limited',
  'unknown_scene',
  'room_full',
  'server_full',
  'not_ready',
  'scene_failed',
  'room_locked',
  'not_creator',
];

export interface WelcomeMessage {
  type: 'welcome';
  protocol: number;
  viewer: number;
  /** Which server instance this is (behind a proxy, each room lives on one). */
  instance: string;
  max_width: number;
  max_height: number;
  tick_hz: number;
}
export interface SceneEntry {
  id: string;
  name: string;
  /** The digit key that selects this scene (1-8 for the thesis scenes), 0 for none. */
  key: number;
  /** What the scene is, and what to try in it (the scene file's; absent or empty when it has none). */
  description?: string;
  hint?: string;
}
export interface ScenesMessage {
  type: 'scenes';
  scenes: SceneEntry[];
}
export interface RoomViewer {
  id: number;
  scale: number;
  /** Empty when the viewer gave none. */
  name: string;
  /** Its avatar's colour, "#rrggbb". */
  colour: string;
}
export interface RoomMessage {
  type: 'room';
  room: string;
  scene: string;
  scene_name: string;
  viewers: RoomViewer[];
  creator: number;
  locked: boolean;
  /** Whose choice the scene is (0: nobody's, the default) and its name (empty if none or gone). */
  chosen_by: number;
  chosen_by_name: string;
}
export interface StatsMessage {
  type: 'stats';
  position: [number, number, number];
  /** Which way the body faces, as a `place` takes it (0: down -z). */
  yaw_deg: number;
  pitch_deg: number;
  scale: number;
  mode: Mode;
  shading: Shading;
  render_ms: number;
  encode_ms: number;
  frames: number;
  viewers: number;
  /** Of the stream's size the server renders at (below 1 in auto quality on a slow link). */
  render_scale: number;
  /** Of moving frames. */
  jpeg_quality: number;
  /** What this viewer's acks show its link carries (auto quality); 0 when not measured. */
  link_bytes_per_second: number;
}
export interface ErrorMessage {
  type: 'error';
  code: ErrorCode;
  message: string;
}
export type ServerMessage = WelcomeMessage | ScenesMessage | RoomMessage | StatsMessage | ErrorMessage;

// ---- frames ----

/** The 32-byte header in front of each frame's JPEG bytes. */
export interface FrameHeader {
  /** Bit 0: refinement of a still view; bit 1: final (converged). */
  flags: number;
  frame_id: number;
  /** The last input `seq` applied before this frame's state (0 before any input). */
  last_input_seq: number;
  width: number;
  height: number;
  render_us: number;
  encode_us: number;
  /** Samples per pixel accumulated in this image. */
  samples: number;
}

export const FRAME_HEADER_SIZE = 32;
export const FRAME_HEADER_VERSION = 1;
export const FRAME_FLAG_REFINEMENT = 1;
export const FRAME_FLAG_FINAL = 2;

/** Thrown by decoders for input the protocol does not allow. */
export class ProtocolError extends Error {
  override name = 'ProtocolError';
}
