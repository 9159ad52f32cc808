// What the overlay says about frames: drawn per second, bytes received per second, and the last
// frame's size and server timings.

import { SlidingWindow } from './sliding-window';
import type { FrameHeader } from './protocol';

export class FrameMetrics {
  framesDrawn = 0;
  framesReceived = 0;
  /** Binary messages that were not frames this client understands (bad header, bad JPEG). */
  framesRejected = 0;
  lastHeader: FrameHeader | null = null;
  lastFrameBytes = 0;

  private readonly drawnPerSecond = new SlidingWindow(1000);
  private readonly bytesPerSecond = new SlidingWindow(1000);

  received(bytes: number, now: number): void {
    this.framesReceived++;
    this.bytesPerSecond.add(now, bytes);
  }

  drawn(header: FrameHeader, bytes: number, now: number): void {
    this.framesDrawn++;
    this.lastHeader = header;
    this.lastFrameBytes = bytes;
    this.drawnPerSecond.add(now);
  }

  rejected(): void {
    this.framesRejected++;
  }

  fps(now: number): number {
    return this.drawnPerSecond.total(now);
  }

  kilobytesPerSecond(now: number): number {
    return this.bytesPerSecond.total(now) / 1000;
  }
}
