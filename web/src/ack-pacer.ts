// The frame-rate cap. The server sends a viewer a frame only while fewer than two are
// unacknowledged, so acks are its pacing: releasing them one at a time, at most `maxFps` a
// second, keeps the stream (and the server's rendering for this viewer) at that rate. Acks go out
// in frame order, one frame each, so the cap holds whether the server counts them one by one or
// takes an ack as covering every frame before it.

export interface AckTimers {
  now(): number;
  later(action: () => void, delayMs: number): () => void;
}

const browserTimers: AckTimers = {
  now: () => performance.now(),
  later(action, delayMs) {
    const timer = setTimeout(action, delayMs);
    return () => clearTimeout(timer);
  },
};

export class AckPacer {
  private readonly waiting: number[] = [];
  private maxFps = 0;
  private lastSentAt = Number.NEGATIVE_INFINITY;
  private cancelTimer: (() => void) | null = null;

  constructor(
    private readonly send: (frameId: number) => void,
    private readonly timers: AckTimers = browserTimers,
  ) {}

  /** 0: no cap, every ack at once. */
  setMaxFps(fps: number): void {
    this.maxFps = Number.isFinite(fps) && fps > 0 ? fps : 0;
    this.cancelTimer?.();
    this.cancelTimer = null;
    this.release();
  }

  /** The page is done with this frame (drawn, superseded, undecodable or not wanted). */
  finished(frameId: number): void {
    this.waiting.push(frameId);
    this.release();
  }

  /** A new connection: its frames are numbered anew, and the old ones' acks mean nothing. */
  clear(): void {
    this.waiting.length = 0;
    this.cancelTimer?.();
    this.cancelTimer = null;
    this.lastSentAt = Number.NEGATIVE_INFINITY;
  }

  private release(): void {
    if (this.maxFps === 0) {
      for (const id of this.waiting.splice(0)) this.send(id);
      return;
    }
    if (this.cancelTimer !== null || this.waiting.length === 0) return;
    const interval = 1000 / this.maxFps;
    const wait = this.lastSentAt + interval - this.timers.now();
    if (wait > 0) {
      this.cancelTimer = this.timers.later(() => {
        this.cancelTimer = null;
        this.release();
      }, wait);
      return;
    }
    this.waiting.sort((a, b) => a - b);
    const id = this.waiting.shift();
    if (id === undefined) return;
    this.lastSentAt = this.timers.now();
    this.send(id);
    if (this.waiting.length > 0) this.release();
  }
}
