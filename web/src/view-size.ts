// The size the server renders at: the canvas' CSS size and the device pixel ratio, within the
// limits of the `view` message.

import { MAX_DPR, MAX_VIEW_SIZE, MIN_DPR } from './protocol';

/** The `view` message's content: CSS pixels and the device pixel ratio. */
export interface ViewSize {
  width: number;
  height: number;
  dpr: number;
}

export function measureView(canvas: HTMLCanvasElement, devicePixelRatio: number): ViewSize {
  const rect = canvas.getBoundingClientRect();
  const dpr = Number.isFinite(devicePixelRatio) && devicePixelRatio > 0 ? devicePixelRatio : 1;
  return {
    width: clamp(Math.round(rect.width), 1, MAX_VIEW_SIZE),
    height: clamp(Math.round(rect.height), 1, MAX_VIEW_SIZE),
    // Rounded so a zoom level's 1.100000023841858 travels as 1.1.
    dpr: Math.round(clamp(dpr, MIN_DPR, MAX_DPR) * 1000) / 1000,
  };
}

/**
 * The view to ask the server for at a resolution scale (settings): fewer device pixels per CSS
 * pixel, and where that would go below the protocol's smallest dpr, fewer CSS pixels. The canvas
 * stays at the window's resolution and scales the frames up.
 */
export function scaleView(size: ViewSize, scale: number): ViewSize {
  const dpr = size.dpr * scale;
  if (dpr >= MIN_DPR) return { ...size, dpr: Math.round(dpr * 1000) / 1000 };
  const shrink = dpr / MIN_DPR;
  return {
    width: Math.max(1, Math.round(size.width * shrink)),
    height: Math.max(1, Math.round(size.height * shrink)),
    dpr: MIN_DPR,
  };
}

/** Calls `action` once calls have stopped for `delayMs` (a resize fires many events). */
export function debounce(action: () => void, delayMs: number): () => void {
  let timer: ReturnType<typeof setTimeout> | null = null;
  return () => {
    if (timer !== null) clearTimeout(timer);
    timer = setTimeout(() => {
      timer = null;
      action();
    }, delayMs);
  };
}

function clamp(value: number, min: number, max: number): number {
  return Math.max(min, Math.min(max, value));
}
