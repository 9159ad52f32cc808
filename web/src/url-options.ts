// The page's query string: ?room=NAME (default "lobby") and optionally ?scene=ID, the scene a new
// room starts with. Names the server would reject are replaced, with a warning to show.

import { NAME_PATTERN } from './protocol-types';

export const DEFAULT_ROOM = 'lobby';

export interface UrlOptions {
  room: string;
  scene: string | null;
  warnings: string[];
}

export function readUrlOptions(search: string): UrlOptions {
  const params = new URLSearchParams(search);
  const warnings: string[] = [];
  let room = params.get('room') ?? DEFAULT_ROOM;
  if (!NAME_PATTERN.test(room)) {
    warnings.push(`Room name "${room}" is not 1-64 characters of A-Z a-z 0-9 _ -; joining "${DEFAULT_ROOM}"`);
    room = DEFAULT_ROOM;
  }
  let scene = params.get('scene');
  if (scene !== null && !NAME_PATTERN.test(scene)) {
    warnings.push(`Scene id "${scene}" is not valid; using the room's scene`);
    scene = null;
  }
  return { room, scene, warnings };
}
