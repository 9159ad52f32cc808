// W A S D from several sources at once (keyboard, the touch stick, a gamepad): a key is held while
// any source holds it, so letting go of the stick does not stop a walk the keyboard still holds.

import { MOVE_KEYS, type MoveKey } from './protocol-types';

export type MoveSource = 'keyboard' | 'touch' | 'gamepad';

export class MoveKeys {
  private readonly bySource = new Map<MoveSource, ReadonlySet<MoveKey>>();

  constructor(private readonly changed: (key: MoveKey, down: boolean) => void) {}

  /** What `source` holds now; reports each key whose combined state changed. */
  set(source: MoveSource, keys: ReadonlySet<MoveKey>): void {
    const before = this.held();
    this.bySource.set(source, new Set(keys));
    const after = this.held();
    for (const key of MOVE_KEYS) {
      if (before.has(key) !== after.has(key)) this.changed(key, after.has(key));
    }
  }

  /** One key of one source. */
  press(source: MoveSource, key: MoveKey, down: boolean): void {
    const keys = new Set(this.bySource.get(source));
    if (down) keys.add(key);
    else keys.delete(key);
    this.set(source, keys);
  }

  held(): Set<MoveKey> {
    const all = new Set<MoveKey>();
    for (const keys of this.bySource.values()) for (const key of keys) all.add(key);
    return all;
  }
}

/**
 * The keys for a stick's position (x right, y down, each -1..1): a direction is held once the
 * stick leans past `threshold` towards it, so diagonals hold two keys.
 */
export function stickKeys(x: number, y: number, threshold = 0.35): Set<MoveKey> {
  const keys = new Set<MoveKey>();
  if (Math.hypot(x, y) < threshold) return keys;
  const angle = Math.atan2(y, x);
  // Eight sectors of 45 degrees: within 67.5 degrees of an axis direction holds its key.
  const near = (target: number): boolean => Math.abs(Math.atan2(Math.sin(angle - target), Math.cos(angle - target))) < (3 * Math.PI) / 8;
  if (near(-Math.PI / 2)) keys.add('w');
  if (near(Math.PI / 2)) keys.add('s');
  if (near(Math.PI)) keys.add('a');
  if (near(0)) keys.add('d');
  return keys;
}
