// A per-viewer setting (shading, mode) that the user toggles and the server reports back in
// `stats` about once a second. A toggle must act on what the user last chose, not on a report
// that may predate it, so reports are only adopted when no local change is still in transit.

/** Reports arriving this soon after a local change may have been sent before it. */
const IN_TRANSIT_MS = 1500;

export class ServerSyncedSetting<T> {
  private current: T | null = null;
  private lastChosen: T | null = null;
  private changedLocallyAt = Number.NEGATIVE_INFINITY;

  constructor(private readonly inTransitMs = IN_TRANSIT_MS) {}

  /** What the user chose last, or what the server reported; null before either. */
  get value(): T | null {
    return this.current;
  }

  /**
   * What the user chose last (null if never): what to restore after a reconnect or a scene
   * switch, even when a server that forgot it has reported its default since.
   */
  get chosen(): T | null {
    return this.lastChosen;
  }

  setLocally(value: T, now: number): void {
    this.current = value;
    this.lastChosen = value;
    this.changedLocallyAt = now;
  }

  reportedByServer(value: T, now: number): void {
    if (now - this.changedLocallyAt >= this.inTransitMs) this.current = value;
  }
}
