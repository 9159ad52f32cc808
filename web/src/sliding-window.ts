// Sums of timestamped amounts over the last N milliseconds: frames per second, bytes per second,
// messages sent per second.

export class SlidingWindow {
  private readonly times: number[] = [];
  private readonly amounts: number[] = [];
  private sum = 0;

  constructor(private readonly windowMs = 1000) {}

  add(now: number, amount = 1): void {
    this.times.push(now);
    this.amounts.push(amount);
    this.sum += amount;
    this.expire(now);
  }

  /** The sum of the amounts added within the window ending at `now`. */
  total(now: number): number {
    this.expire(now);
    return this.sum;
  }

  clear(): void {
    this.times.length = 0;
    this.amounts.length = 0;
    this.sum = 0;
  }

  private expire(now: number): void {
    let drop = 0;
    while (drop < this.times.length && (this.times[drop] ?? now) <= now - this.windowMs) {
      this.sum -= this.amounts[drop] ?? 0;
      drop++;
    }
    if (drop > 0) {
      this.times.splice(0, drop);
      this.amounts.splice(0, drop);
    }
  }
}

export function median(values: readonly number[]): number | null {
  if (values.length === 0) return null;
  const sorted = [...values].sort((a, b) => a - b);
  const middle = Math.floor(sorted.length / 2);
  return sorted.length % 2 === 1 ? (sorted[middle] ?? null) : ((sorted[middle - 1] ?? 0) + (sorted[middle] ?? 0)) / 2;
}
