// Reconnect delays: 250 ms doubling to 5 s, back to the start once a connection works again.

export class Backoff {
  private nextDelayMs: number;

  constructor(
    private readonly initialMs = 250,
    private readonly maxMs = 5000,
  ) {
    this.nextDelayMs = initialMs;
  }

  /** The delay before the next attempt; each call doubles the one after it, up to the maximum. */
  nextDelay(): number {
    const delay = this.nextDelayMs;
    this.nextDelayMs = Math.min(this.maxMs, this.nextDelayMs * 2);
    return delay;
  }

  /** For closes where retrying soon cannot help (room full, the server asked us to go away). */
  skipToMaximum(): void {
    this.nextDelayMs = this.maxMs;
  }

  reset(): void {
    this.nextDelayMs = this.initialMs;
  }
}
