// The page's query string: ?room=NAME (default "lobby") and optionally ?scene=ID, the scene a new
// room starts with, and ?lock=1, which locks a room the page creates. Names the server would reject are replaced, with a warning to show.

import { NAME_PATTERN } from './protocol-types';

export const DEFAULT_ROOM = 'lobby';

export interface UrlOptions {
  room: string;
  scene: string | null;
  /** ?lock=1: a room this page creates is locked (only its creator switches scenes). */
  lock: boolean;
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
  return { room, scene, lock: params.get('lock') === '1', warnings };
}

/**
 * The page's address for a room and scene, keeping anything else in it: what the address bar
 * shows (history.replaceState) and what "Copy link" copies. A pose cannot go in yet: the server
 * starts every viewer at the scene's start (a `join` with a start pose would be needed).
 */
export function pageUrl(current: string, room: string, scene: string | null): string {
  const url = new URL(current);
  url.searchParams.set('room', room);
  if (scene === null) url.searchParams.delete('scene');
  else url.searchParams.set('scene', scene);
  return url.toString();
}
