// The card a scene starts with: its name, what it is and what to try, and the few controls one
// needs first. It stays until the viewer dismisses it or starts moving, and comes back for each
// new scene.

import type { SceneEntry } from './protocol-types';

export const FIRST_CONTROLS = 'Click the view to look around · W A S D walk · ? all controls';

export class StartCard {
  private sceneId: string | null = null;

  constructor(
    private readonly card: HTMLElement,
    private readonly parts: { title: HTMLElement; description: HTMLElement; hint: HTMLElement; controls: HTMLElement },
    dismissButton: HTMLButtonElement,
    private readonly dismissed: () => void,
  ) {
    parts.controls.textContent = FIRST_CONTROLS;
    dismissButton.addEventListener('click', () => this.dismiss());
  }

  get visible(): boolean {
    return !this.card.hidden;
  }

  /** The scene shown (or being loaded) is `scene`: a new one brings its card up. */
  sceneIs(scene: SceneEntry | null): void {
    if (scene === null || scene.id === this.sceneId) return;
    this.sceneId = scene.id;
    this.parts.title.textContent = scene.name;
    setText(this.parts.description, scene.description ?? '');
    this.parts.description.title = scene.description ?? ''; // the whole text where it is clamped
    setText(this.parts.hint, scene.hint ?? '');
    this.card.hidden = false;
    document.body.classList.add('card-open');
  }

  dismiss(): void {
    if (this.card.hidden) return;
    this.card.hidden = true;
    document.body.classList.remove('card-open');
    this.dismissed();
  }

  /** What the card says, for tests. */
  get shownSceneId(): string | null {
    return this.visible ? this.sceneId : null;
  }
}

/** An empty part is hidden rather than left as an empty line. */
function setText(element: HTMLElement, text: string): void {
  const target = element.querySelector<HTMLElement>('[data-text]') ?? element;
  target.textContent = text;
  element.hidden = text === '';
}
