// Input-to-frame latency: each input message's send time is remembered by its seq; when a drawn
// frame's header says that seq has been applied (last_input_seq >= seq), the latency of that
// input is the time from sending it to drawing the frame.

import { median } from './sliding-window';

const SAMPLES_KEPT = 100;
/** Inputs never confirmed (e.g. the view did not change) are forgotten after this. */
const FORGET_AFTER_MS = 10_000;

export class LatencyTracker {
  private readonly sentAt = new Map<number, number>();
  private readonly samples: number[] = [];
  private lastMs: number | null = null;

  inputSent(seq: number, now: number): void {
    this.sentAt.set(seq, now);
    for (const [oldSeq, time] of this.sentAt) {
      if (time >= now - FORGET_AFTER_MS) break; // insertion order is send order
      this.sentAt.delete(oldSeq);
    }
  }

  /**
   * A frame showing every input up to `lastInputSeq` was drawn at `now`. Each input it confirms
   * for the first time adds a sample; the latest is that of `lastInputSeq` itself.
   */
  frameDrawn(lastInputSeq: number, now: number): void {
    for (const [seq, time] of this.sentAt) {
      if (seq > lastInputSeq) break;
      this.addSample(now - time);
      this.sentAt.delete(seq);
    }
  }

  /** The latency of the newest input a drawn frame has confirmed, in ms. */
  get last(): number | null {
    return this.lastMs;
  }

  /** The median of the last 100 samples, in ms. */
  get median(): number | null {
    return median(this.samples);
  }

  /** A new connection numbers its inputs from 1 again. */
  reset(): void {
    this.sentAt.clear();
  }

  private addSample(ms: number): void {
    this.lastMs = ms;
    this.samples.push(ms);
    if (this.samples.length > SAMPLES_KEPT) this.samples.shift();
  }
}
