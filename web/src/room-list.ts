// Who is in the room: each viewer's name in its avatar's colour, this viewer marked, and the
// room's lock (only its creator may switch scenes), which only the creator can change.

import type { RoomMessage } from './protocol-types';

export function viewerLabel(viewer: { id: number; name: string }, me: number | null): string {
  const name = viewer.name === '' ? `Viewer ${viewer.id}` : viewer.name;
  return viewer.id === me ? `${name} (you)` : name;
}

/** Who made a scene switch, for the notice every viewer in the room gets. */
export function switchNotice(room: RoomMessage, me: number | null): string {
  const who = room.chosen_by === me ? 'You' : room.chosen_by_name === '' ? `Viewer ${room.chosen_by}` : room.chosen_by_name;
  return `${who} switched the room to ${room.scene_name}`;
}

export class RoomList {
  constructor(
    private readonly container: HTMLElement,
    private readonly list: HTMLUListElement,
    private readonly lock: HTMLInputElement,
    setLocked: (locked: boolean) => void,
  ) {
    lock.addEventListener('change', () => setLocked(lock.checked));
  }

  show(room: RoomMessage | null, me: number | null): void {
    this.container.hidden = room === null;
    if (room === null) return;
    const items = room.viewers.map((viewer) => {
      const item = document.createElement('li');
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = viewer.colour;
      item.append(swatch, viewerLabel(viewer, me));
      if (viewer.id === room.creator) item.title = 'Made this room';
      return item;
    });
    // Rebuilt only when something shown changed: refresh() runs several times a second.
    const text = items.map((item) => `${item.textContent ?? ''}|${(item.firstChild as HTMLElement).style.background}`).join('\n');
    if (this.list.dataset['shown'] !== text) {
      this.list.replaceChildren(...items);
      this.list.dataset['shown'] = text;
    }
    this.lock.checked = room.locked;
    this.lock.disabled = room.creator !== me;
    this.lock.title = room.creator === me ? 'Only you can switch scenes while locked' : 'Only the room’s creator can lock or unlock it';
  }
}
