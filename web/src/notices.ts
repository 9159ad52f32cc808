// On-screen messages: one status line in the middle (connecting, reconnecting, or a persistent
// notice that only a reload can clear) and short-lived messages (server errors) in a stack.

const FLASH_MS = 5000;

export class NoticeBoard {
  private status: string | null = null;
  private fatal: string | null = null;
  private readonly flashes: { text: string; element: HTMLElement }[] = [];

  constructor(
    private readonly statusElement: HTMLElement,
    private readonly flashContainer: HTMLElement,
  ) {}

  /** The connection state to show, or null for none; ignored once a fatal notice is up. */
  setStatus(text: string | null): void {
    this.status = text;
    this.render();
  }

  /** A notice that stays: the page cannot go on without a reload. */
  setFatal(text: string): void {
    this.fatal = text;
    this.render();
  }

  /** A message shown for a few seconds. */
  flash(text: string, durationMs = FLASH_MS): void {
    const element = document.createElement('div');
    element.className = 'flash';
    element.textContent = text;
    this.flashContainer.append(element);
    const entry = { text, element };
    this.flashes.push(entry);
    setTimeout(() => {
      element.remove();
      this.flashes.splice(this.flashes.indexOf(entry), 1);
    }, durationMs);
  }

  /** Everything on screen now, for tests. */
  visibleTexts(): string[] {
    const central = this.fatal ?? this.status;
    return [...(central === null ? [] : [central]), ...this.flashes.map((flash) => flash.text)];
  }

  private render(): void {
    const text = this.fatal ?? this.status;
    this.statusElement.textContent = text ?? '';
    this.statusElement.hidden = text === null;
    this.statusElement.classList.toggle('fatal', this.fatal !== null);
  }
}
