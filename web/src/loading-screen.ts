// What covers the picture while it is not the one wanted: the link is down (with "Retry now"), a
// scene is loading, or the page is out of date. Over a picture of another scene (or none) the
// cover is opaque, so that an old scene is never on screen after asking for a new one; over a
// stale picture of the right scene it only dims it.

export interface LoadingFacts {
  /** A notice only a reload can clear (protocol mismatch). */
  fatal: string | null;
  /** Welcomed by the server on the current socket. */
  connected: boolean;
  /** Why the link is down (close-reasons.ts), or null while a first attempt is under way. */
  linkNotice: string | null;
  /** Milliseconds until the next automatic attempt, null while an attempt is under way. */
  retryInMs: number | null;
  /** No frame of the wanted scene drawn yet (it is loading, or the link came back). */
  waitingForPicture: boolean;
  /** The wanted scene's name, when the catalog has it. */
  sceneName: string | null;
  /** The canvas shows a frame of the wanted scene (stale or not). */
  pictureOfWantedScene: boolean;
}

export type LoadingAction = 'retry' | 'reload' | null;

export interface LoadingView {
  visible: boolean;
  text: string;
  opaque: boolean;
  spinner: boolean;
  action: LoadingAction;
}

const HIDDEN: LoadingView = { visible: false, text: '', opaque: false, spinner: false, action: null };

export function describeLoading(facts: LoadingFacts): LoadingView {
  const opaque = !facts.pictureOfWantedScene;
  if (facts.fatal !== null) return { visible: true, text: facts.fatal, opaque, spinner: false, action: 'reload' };
  if (!facts.connected) {
    if (facts.linkNotice === null) return { visible: true, text: 'Connecting…', opaque, spinner: true, action: null };
    const next = facts.retryInMs === null ? 'trying now' : `next try in ${Math.ceil(facts.retryInMs / 1000)} s`;
    const waiting = facts.retryInMs !== null;
    return { visible: true, text: `${facts.linkNotice} (${next})`, opaque, spinner: !waiting, action: waiting ? 'retry' : null };
  }
  if (facts.waitingForPicture) {
    const text = facts.sceneName === null ? 'Loading…' : `Loading ${facts.sceneName}…`;
    return { visible: true, text, opaque, spinner: true, action: null };
  }
  return HIDDEN;
}

export class LoadingScreen {
  constructor(
    private readonly cover: HTMLElement,
    private readonly text: HTMLElement,
    private readonly button: HTMLButtonElement,
    actions: { retry(): void; reload(): void },
  ) {
    button.addEventListener('click', () => (button.dataset['action'] === 'reload' ? actions.reload() : actions.retry()));
  }

  show(view: LoadingView): void {
    this.cover.hidden = !view.visible;
    this.cover.classList.toggle('opaque', view.opaque);
    this.cover.classList.toggle('fatal', view.action === 'reload');
    this.cover.classList.toggle('busy', view.spinner);
    if (this.text.textContent !== view.text) this.text.textContent = view.text;
    this.button.hidden = view.action === null;
    if (view.action !== null) {
      this.button.dataset['action'] = view.action;
      this.button.textContent = view.action === 'reload' ? 'Reload' : 'Retry now';
    }
  }
}
