// The scene menu: a <select> listing the server's catalog; choosing one switches the room's scene.

import type { SceneEntry } from './protocol';

export class SceneMenu {
  private listed = '';

  constructor(
    private readonly select: HTMLSelectElement,
    onChoose: (sceneId: string) => void,
    onDone: () => void,
  ) {
    select.addEventListener('change', () => {
      if (select.value !== '') onChoose(select.value);
      onDone();
    });
  }

  /** Lists `scenes`, marks the room's; usable only in a room (`ready`), where choosing works. */
  setScenes(scenes: readonly SceneEntry[], currentId: string | null, ready: boolean): void {
    // Rebuilding the options would close an open menu, so only do it when the catalog changed.
    const listed = JSON.stringify(scenes);
    if (listed !== this.listed) {
      this.listed = listed;
      this.select.replaceChildren(
        ...scenes.map((scene) => {
          const label = scene.key > 0 ? `${scene.key} · ${scene.name}` : scene.name;
          return new Option(label, scene.id);
        }),
      );
    }
    this.select.disabled = scenes.length === 0 || !ready;
    if (currentId !== null && this.select.value !== currentId) this.select.value = currentId;
  }
}
