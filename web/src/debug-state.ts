// window.__bolyai: a plain object the page keeps up to date for tests and for curious people
// (read it, do not write it).

import type { FrameHeader, Mode, RoomMessage, SceneEntry, Shading, StatsMessage } from './protocol';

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
  notices: string[];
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
    notices: [],
  };
  window.__bolyai = state;
  return state;
}
