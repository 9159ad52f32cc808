// The viewer's settings, kept per browser (localStorage). Each field is checked on the way in, so
// a hand-edited or older stored value falls back to its default instead of breaking the page.

import { isViewerName } from './client-messages';
import type { QualityMode } from './protocol-types';
import type { StreamSettings } from './session';

export type { QualityMode };

export interface Settings {
  /** Shown to the others in the room; empty for none. */
  name: string;
  /** Multiplies every look motion (mouse, arrow keys, touch, gamepad). */
  sensitivity: number;
  /** Moving the mouse (stick, finger) up looks down. */
  invertY: boolean;
  /** Frames per second at most; 0 for no cap (acks are paced, see ack-pacer.ts). */
  maxFps: number;
  /** The fraction of the window's device pixels the server renders (sent as `view`). */
  resolutionScale: number;
  // The three below go to the server (`settings`, see streamSettingsOf).
  /** Vertical field of view in degrees; null for the scene's own. */
  fovDeg: number | null;
  /** JPEG quality of moving frames; null for the server's. */
  jpegQuality: number | null;
  /** auto: the server fits resolution and JPEG quality to the link (jpegQuality then unused). */
  quality: QualityMode;
}

export const DEFAULT_SETTINGS: Readonly<Settings> = {
  name: '',
  sensitivity: 1,
  invertY: false,
  maxFps: 0,
  resolutionScale: 1,
  fovDeg: null,
  jpegQuality: null,
  quality: 'fixed',
};

export const SENSITIVITY_RANGE = { min: 0.1, max: 5, step: 0.1 } as const;
export const FOV_RANGE = { min: 40, max: 120, step: 1 } as const;
export const MAX_FPS_CHOICES: readonly number[] = [0, 15, 30, 60];
export const RESOLUTION_SCALES: readonly number[] = [1, 0.75, 0.5, 0.25];
export const JPEG_QUALITY_CHOICES: readonly number[] = [50, 70, 80, 90];

/** Which settings the server can be told about; any others are shown disabled. */
export const SERVER_SUPPORTS: Readonly<Record<'fov' | 'jpegQuality' | 'quality', boolean>> = {
  fov: true,
  jpegQuality: true,
  quality: true,
};

/** What the server is told of the settings (`settings` message); defaults are left out. */
export function streamSettingsOf(settings: Readonly<Settings>): StreamSettings {
  const stream: StreamSettings = {};
  if (settings.fovDeg !== null) stream.fov_deg = settings.fovDeg;
  if (settings.quality === 'auto') stream.quality = 'auto';
  else if (settings.jpegQuality !== null) stream.jpeg_quality = settings.jpegQuality;
  return stream;
}

export const SETTINGS_STORAGE_KEY = 'bolyai.settings.v1';

const isNumber = (value: unknown): value is number => typeof value === 'number' && Number.isFinite(value);
const within = (value: unknown, min: number, max: number): value is number => isNumber(value) && value >= min && value <= max;
const oneOf = <T>(value: unknown, choices: readonly T[]): value is T => choices.includes(value as T);

/** The settings in `stored` (parsed JSON, anything), each invalid or missing field its default. */
export function parseSettings(stored: unknown): Settings {
  const source = typeof stored === 'object' && stored !== null ? (stored as Record<string, unknown>) : {};
  const pick = <T>(name: keyof Settings, valid: (value: unknown) => value is T, fallback: T): T => {
    const value = source[name];
    return valid(value) ? value : fallback;
  };
  return {
    name: pick('name', (v): v is string => v === '' || isViewerName(v), DEFAULT_SETTINGS.name),
    sensitivity: pick('sensitivity', (v): v is number => within(v, SENSITIVITY_RANGE.min, SENSITIVITY_RANGE.max), DEFAULT_SETTINGS.sensitivity),
    invertY: pick('invertY', (v): v is boolean => typeof v === 'boolean', DEFAULT_SETTINGS.invertY),
    maxFps: pick('maxFps', (v): v is number => oneOf(v, MAX_FPS_CHOICES), DEFAULT_SETTINGS.maxFps),
    resolutionScale: pick('resolutionScale', (v): v is number => oneOf(v, RESOLUTION_SCALES), DEFAULT_SETTINGS.resolutionScale),
    fovDeg: pick('fovDeg', (v): v is number | null => v === null || within(v, FOV_RANGE.min, FOV_RANGE.max), DEFAULT_SETTINGS.fovDeg),
    jpegQuality: pick('jpegQuality', (v): v is number | null => v === null || oneOf(v, JPEG_QUALITY_CHOICES), DEFAULT_SETTINGS.jpegQuality),
    quality: pick('quality', (v): v is QualityMode => v === 'fixed' || v === 'auto', DEFAULT_SETTINGS.quality),
  };
}

type SettingsStorage = Pick<Storage, 'getItem' | 'setItem'>;

/** The settings, read once from storage and written back on every change. */
export class SettingsStore {
  private current: Settings;
  private readonly listeners: ((settings: Settings) => void)[] = [];

  constructor(
    private readonly storage: SettingsStorage | null,
    private readonly key = SETTINGS_STORAGE_KEY,
  ) {
    this.current = parseSettings(readJson(storage, key));
  }

  get value(): Readonly<Settings> {
    return this.current;
  }

  /** Applies the valid fields of `change` (invalid ones are ignored), stores and tells listeners. */
  update(change: Partial<Settings>): void {
    const next = parseSettings({ ...this.current, ...change });
    // parseSettings gives an invalid field its default; an invalid change keeps the current value.
    for (const name of Object.keys(change) as (keyof Settings)[]) keepIfRefused(next, this.current, change, name);
    this.current = next;
    try {
      this.storage?.setItem(this.key, JSON.stringify(this.current));
    } catch {
      // Storage full or refused (private windows): the settings still apply to this page.
    }
    for (const listener of this.listeners) listener(this.current);
  }

  onChange(listener: (settings: Settings) => void): void {
    this.listeners.push(listener);
  }
}

function keepIfRefused<K extends keyof Settings>(next: Settings, current: Settings, change: Partial<Settings>, name: K): void {
  if (next[name] !== change[name]) next[name] = current[name];
}

function readJson(storage: SettingsStorage | null, key: string): unknown {
  try {
    const text = storage?.getItem(key);
    return text ? JSON.parse(text) : null;
  } catch {
    return null;
  }
}

/** localStorage, or null where the browser refuses it (storage disabled, sandboxed frames). */
export function browserStorage(): SettingsStorage | null {
  try {
    return window.localStorage;
  } catch {
    return null;
  }
}
