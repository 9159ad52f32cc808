// The page's query string: ?room=NAME (default "lobby") and optionally ?scene=ID, the scene a new
// room starts with, and ?lock=1, which locks a room the page creates. Names the server would reject are replaced, with a warning to show.

import { MAX_PITCH_DEG, MAX_PLACE_COORDINATE, NAME_PATTERN, type Pose } from './protocol-types';

export const DEFAULT_ROOM = 'lobby';

export interface UrlOptions {
  room: string;
  scene: string | null;
  /** ?lock=1: a room this page creates is locked (only its creator switches scenes). */
  lock: boolean;
  /** ?pose=x,y,z,yaw,pitch: where to stand once the scene shows (a shared link's). */
  pose: Pose | null;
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
  const poseText = params.get('pose');
  const pose = poseText === null ? null : parsePose(poseText);
  if (poseText !== null && pose === null) warnings.push(`Pose "${poseText}" is not x,y,z,yaw,pitch; starting at the scene's start`);
  return { room, scene, lock: params.get('lock') === '1', pose, warnings };
}

export function parsePose(text: string): Pose | null {
  const parts = text.split(',');
  if (parts.length !== 5 || parts.some((part) => part.trim() === '')) return null;
  const [x, y, z, yaw, pitch] = parts.map(Number) as [number, number, number, number, number];
  const within = (value: number, limit: number): boolean => Number.isFinite(value) && Math.abs(value) <= limit;
  if (![x, y, z].every((value) => within(value, MAX_PLACE_COORDINATE)) || !within(yaw, 360) || !within(pitch, MAX_PITCH_DEG)) return null;
  return { position: [x, y, z], yawDeg: yaw, pitchDeg: pitch };
}

/** A pose as ?pose= carries it: a tenth of a unit and of a degree is close enough. */
export function poseText(pose: Pose): string {
  const tenth = (value: number): string => String(Math.round(value * 10) / 10);
  return [...pose.position, pose.yawDeg, pose.pitchDeg].map(tenth).join(',');
}

/**
 * The page's address for a room and scene, keeping anything else in it but a pose: what the
 * address bar shows (history.replaceState; a reload starts at the scene's start). "Copy link"
 * adds the viewer's pose, which the page that opens it asks the server for (`place`).
 */
export function pageUrl(current: string, room: string, scene: string | null, pose: Pose | null = null): string {
  const url = new URL(current);
  url.searchParams.set('room', room);
  if (scene === null) url.searchParams.delete('scene');
  else url.searchParams.set('scene', scene);
  if (pose === null) url.searchParams.delete('pose');
  else url.searchParams.set('pose', poseText(pose));
  return url.toString();
}
