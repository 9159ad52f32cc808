// Short-lived messages (server errors, "link copied") in a stack at the top right. The connection
// state and scene loading are the loading screen's (loading-screen.ts).

const FLASH_MS = 5000;

export class NoticeBoard {
  private readonly flashes: { text: string; element: HTMLElement }[] = [];

  constructor(private readonly flashContainer: HTMLElement) {}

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

  /** The messages on screen now, for tests. */
  visibleTexts(): string[] {
    return this.flashes.map((flash) => flash.text);
  }
}
