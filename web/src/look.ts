// Looking around from every source in one unit: the server's pointer-lock counts (0.1 degree
// each, protocol/README.md). The mouse gives counts; arrow keys and sticks turn at a rate, a
// finger by the pixels it moves. The user's sensitivity and invert-Y apply to all of them.

import type { Settings } from './settings';

/** What one count turns the view by on the server. */
export const DEGREES_PER_COUNT = 0.1;
/** Arrow keys turn this fast. */
export const KEY_TURN_DEGREES_PER_SECOND = 90;
/** A stick pushed all the way turns this fast. */
export const STICK_TURN_DEGREES_PER_SECOND = 180;
/** A finger dragged across the view turns it by this much per CSS pixel. */
export const TOUCH_DEGREES_PER_PIXEL = 0.25;

export interface LookDelta {
  dx: number;
  dy: number;
}

export function applyLookSettings(delta: LookDelta, settings: Pick<Settings, 'sensitivity' | 'invertY'>): LookDelta {
  return { dx: delta.dx * settings.sensitivity, dy: (settings.invertY ? -delta.dy : delta.dy) * settings.sensitivity };
}

/** Counts for turning at `degreesPerSecond` in each axis (-1..1 each) for `seconds`. */
export function turnCounts(x: number, y: number, degreesPerSecond: number, seconds: number): LookDelta {
  const counts = (degreesPerSecond * seconds) / DEGREES_PER_COUNT;
  return { dx: x * counts, dy: y * counts };
}

export type TurnDirection = 'left' | 'right' | 'up' | 'down';

/** The arrow keys held: right and down are positive, as the mouse's counts. */
export class TurnKeys {
  private readonly held = new Set<TurnDirection>();

  set(direction: TurnDirection, down: boolean): void {
    if (down) this.held.add(direction);
    else this.held.delete(direction);
  }

  releaseAll(): void {
    this.held.clear();
  }

  get active(): boolean {
    return this.held.size > 0;
  }

  /** The turn for `seconds` of holding what is held now. */
  counts(seconds: number): LookDelta {
    const axis = (minus: TurnDirection, plus: TurnDirection): number =>
      (this.held.has(plus) ? 1 : 0) - (this.held.has(minus) ? 1 : 0);
    return turnCounts(axis('left', 'right'), axis('up', 'down'), KEY_TURN_DEGREES_PER_SECOND, seconds);
  }
}
