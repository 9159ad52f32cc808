// Collects input between two sends: key and mode events in the order they happened, and mouse
// motion summed into one delta (the server wants accumulated pointer-lock counts, not every
// mousemove). `take` hands out what one `input` message may carry.

import { MAX_INPUT_EVENTS, MAX_MOUSE_DELTA, type InputEvent, type Mode, type MoveKey } from './protocol-types';

export class InputBatcher {
  private readonly ordered: InputEvent[] = [];
  private dx = 0;
  private dy = 0;

  key(key: MoveKey, down: boolean): void {
    this.ordered.push({ kind: 'key', key, down });
  }

  mode(mode: Mode): void {
    this.ordered.push({ kind: 'mode', mode });
  }

  mouse(dx: number, dy: number): void {
    if (Number.isFinite(dx)) this.dx += dx;
    if (Number.isFinite(dy)) this.dy += dy;
  }

  get hasPending(): boolean {
    return this.ordered.length > 0 || this.dx !== 0 || this.dy !== 0;
  }

  /**
   * The events for one message (at most 64: the key and mode events in order, then one mouse
   * event), or null when nothing is pending. What does not fit, including mouse motion beyond
   * the +-10000 a single event may carry, stays for the next message.
   */
  take(): InputEvent[] | null {
    if (!this.hasPending) return null;
    const hasMouse = this.dx !== 0 || this.dy !== 0;
    const events = this.ordered.splice(0, hasMouse ? MAX_INPUT_EVENTS - 1 : MAX_INPUT_EVENTS);
    if (hasMouse) {
      const dx = clamp(this.dx, MAX_MOUSE_DELTA);
      const dy = clamp(this.dy, MAX_MOUSE_DELTA);
      this.dx -= dx;
      this.dy -= dy;
      events.push({ kind: 'mouse', dx, dy });
    }
    return events;
  }

  clear(): void {
    this.ordered.length = 0;
    this.dx = 0;
    this.dy = 0;
  }
}

function clamp(value: number, limit: number): number {
  return Math.max(-limit, Math.min(limit, value));
}
