// The help overlay (H or ?): every control, built from controls.ts. A modal <dialog>, so focus
// stays inside it and Esc closes it; H or ? close it too.

import { COMMAND_KEY_CODES, HELP_CHARACTER, HELP_SECTIONS } from './controls';

export class HelpOverlay {
  constructor(
    private readonly dialog: HTMLDialogElement,
    content: HTMLElement,
    closeButton: HTMLButtonElement,
    private readonly closed: () => void,
  ) {
    content.replaceChildren(
      ...HELP_SECTIONS.map((section) => {
        const block = document.createElement('section');
        const title = document.createElement('h3');
        title.textContent = section.title;
        const list = document.createElement('dl');
        for (const row of section.rows) {
          const keys = document.createElement('dt');
          keys.textContent = row.keys;
          const does = document.createElement('dd');
          does.textContent = row.does;
          list.append(keys, does);
        }
        block.append(title, list);
        return block;
      }),
    );
    closeButton.addEventListener('click', () => this.close());
    dialog.addEventListener('close', () => this.closed());
    dialog.addEventListener('keydown', (event) => {
      if (event.key === HELP_CHARACTER || COMMAND_KEY_CODES[event.code] === 'help') {
        event.preventDefault();
        // Closing gives the view its focus back, and the view must not take this key as its own.
        event.stopPropagation();
        this.close();
      }
    });
  }

  get open(): boolean {
    return this.dialog.open;
  }

  toggle(): void {
    if (this.dialog.open) this.close();
    else this.dialog.showModal();
  }

  close(): void {
    if (this.dialog.open) this.dialog.close();
  }
}
