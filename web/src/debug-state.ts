// window.__bolyai: a plain object the page keeps up to date for tests and for curious people
// (read it, do not write it).

import type { LoadingView } from './loading-screen';
import type { FrameHeader, Mode, RoomMessage, SceneEntry, Shading, StatsMessage } from './protocol';
import type { Settings } from './settings';

export interface BolyaiDebugState {
  framesDrawn: number;
  lastFrameId: number | null;
  lastHeader: FrameHeader | null;
  stats: StatsMessage | null;
  room: RoomMessage | null;
  /** Welcomed by the server on the current socket. */
  connected: boolean;
  /** Input-to-frame latency of the newest confirmed input, and the median of recent ones. */
  latencyMs: number | null;
  latencyMedianMs: number | null;
  shading: Shading | null;
  mode: Mode | null;
  // Beyond the brief, for tests and debugging:
  roomName: string;
  viewer: number | null;
  scenes: SceneEntry[];
  framesReceived: number;
  framesRejected: number;
  pointerLockRequests: number;
  pointerLocked: boolean;
  pointerLockError: string | null;
  pointerLockUnadjusted: boolean;
  /** How many times the socket was opened (1 + reconnects). */
  connections: number;
  /** Connection attempts, failed ones included. */
  connectionAttempts: number;
  notices: string[];
  /** The scene the page is after, and the one its picture shows. */
  wantedScene: string | null;
  showingScene: string | null;
  loading: LoadingView | null;
  /** The scene whose start card is up, null when none is. */
  startCard: string | null;
  helpOpen: boolean;
  settingsOpen: boolean;
  statsVisible: boolean;
  touchStick: boolean;
  gamepad: boolean;
  settings: Settings | null;
  /** Look counts sent so far (after sensitivity and invert-Y), summed. */
  lookSent: { dx: number; dy: number };
  /** The page's address as it follows the room and scene. */
  url: string;
}

declare global {
  interface Window {
    __bolyai: BolyaiDebugState;
  }
}

export function createDebugState(roomName: string): BolyaiDebugState {
  const state: BolyaiDebugState = {
    framesDrawn: 0,
    lastFrameId: null,
    lastHeader: null,
    stats: null,
    room: null,
    connected: false,
    latencyMs: null,
    latencyMedianMs: null,
    shading: null,
    mode: null,
    roomName,
    viewer: null,
    scenes: [],
    framesReceived: 0,
    framesRejected: 0,
    pointerLockRequests: 0,
    pointerLocked: false,
    pointerLockError: null,
    pointerLockUnadjusted: false,
    connections: 0,
    connectionAttempts: 0,
    notices: [],
    wantedScene: null,
    showingScene: null,
    loading: null,
    startCard: null,
    helpOpen: false,
    settingsOpen: false,
    statsVisible: false,
    touchStick: false,
    gamepad: false,
    settings: null,
    lookSent: { dx: 0, dy: 0 },
    url: '',
  };
  window.__bolyai = state;
  return state;
}
