// Decodes one frame at a time and keeps at most one waiting: a frame that arrives while another
// is decoding replaces any older waiting frame, so a slow decoder shows the newest picture
// instead of working through a backlog.

export interface LatestOnlyHandlers<In, Out> {
  decode(input: In): Promise<Out>;
  decoded(input: In, output: Out): void;
  /** A waiting input replaced by a newer one before it was decoded. */
  superseded(input: In): void;
  failed(input: In, error: unknown): void;
  /** An output nobody wants any more (decoded for a connection that is gone): free it. */
  discard(output: Out): void;
}

export class LatestOnlyDecoder<In, Out> {
  private busy = false;
  private waiting: In | null = null;
  /** Bumped by `clear`, so a decode that finishes for an old connection is discarded. */
  private generation = 0;

  constructor(private readonly handlers: LatestOnlyHandlers<In, Out>) {}

  push(input: In): void {
    if (!this.busy) {
      void this.run(input);
      return;
    }
    if (this.waiting !== null) this.handlers.superseded(this.waiting);
    this.waiting = input;
  }

  /** Forgets the waiting input and the result of the one being decoded. */
  clear(): void {
    this.generation++;
    this.waiting = null;
  }

  private async run(input: In): Promise<void> {
    this.busy = true;
    const generation = this.generation;
    try {
      const output = await this.handlers.decode(input);
      if (generation === this.generation) this.handlers.decoded(input, output);
      else this.handlers.discard(output);
    } catch (error) {
      if (generation === this.generation) this.handlers.failed(input, error);
    } finally {
      this.busy = false;
      const next = this.waiting;
      this.waiting = null;
      if (next !== null) void this.run(next);
    }
  }
}
