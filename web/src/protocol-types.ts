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
export type ClientMessage =
  | HelloMessage
  | JoinMessage
  | ViewMessage
  | InputMessage
  | ShadingMessage
  | ResetMessage
  | SelectSceneMessage
  | AckMessage;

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
  | 'scene_failed';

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
}
export interface RoomMessage {
  type: 'room';
  room: string;
  scene: string;
  scene_name: string;
  viewers: RoomViewer[];
}
export interface StatsMessage {
  type: 'stats';
  position: [number, number, number];
  scale: number;
  mode: Mode;
  shading: Shading;
  render_ms: number;
  encode_ms: number;
  frames: number;
  viewers: number;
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
