// The stats overlay (top left; key I toggles it): what the stream costs and what the server says.

import { FRAME_FLAG_FINAL, FRAME_FLAG_REFINEMENT, type FrameHeader, type Mode, type Shading } from './protocol';

export interface OverlayFacts {
  connected: boolean;
  fps: number;
  latencyLastMs: number | null;
  latencyMedianMs: number | null;
  kilobytesPerSecond: number;
  header: FrameHeader | null;
  frameBytes: number;
  sceneName: string | null;
  sceneId: string | null;
  room: string;
  viewers: number | null;
  position: readonly number[] | null;
  scale: number | null;
  shading: Shading | null;
  mode: Mode | null;
}

const ms = (value: number | null): string => (value === null ? '–' : `${value.toFixed(0)} ms`);
const orDash = (value: string | number | null): string => (value === null ? '–' : String(value));

function refinement(flags: number): string {
  if ((flags & FRAME_FLAG_FINAL) !== 0) return ' (final)';
  if ((flags & FRAME_FLAG_REFINEMENT) !== 0) return ' (refining)';
  return '';
}

export function formatOverlay(facts: OverlayFacts): string[] {
  const header = facts.header;
  const frame =
    header === null
      ? 'frame –'
      : `frame ${header.width}×${header.height} · ${(facts.frameBytes / 1000).toFixed(1)} kB · ` +
        `${header.samples} spp${refinement(header.flags)}`;
  const server =
    header === null
      ? 'render – · encode –'
      : `render ${(header.render_us / 1000).toFixed(1)} ms · encode ${(header.encode_us / 1000).toFixed(1)} ms`;
  const position = facts.position === null ? '–' : facts.position.map((value) => value.toFixed(2)).join(' ');
  return [
    `${facts.connected ? 'connected' : 'disconnected'} · ${facts.fps} fps · ${facts.kilobytesPerSecond.toFixed(0)} kB/s`,
    `latency ${ms(facts.latencyLastMs)} (median ${ms(facts.latencyMedianMs)})`,
    frame,
    server,
    `scene ${orDash(facts.sceneName)}${facts.sceneId === null ? '' : ` (${facts.sceneId})`}`,
    `room ${facts.room} · ${orDash(facts.viewers)} viewer${facts.viewers === 1 ? '' : 's'}`,
    `position ${position} · scale ${facts.scale === null ? '–' : facts.scale.toPrecision(4)}`,
    `shading ${orDash(facts.shading)} · mode ${orDash(facts.mode)}`,
  ];
}

export class Overlay {
  constructor(private readonly element: HTMLElement) {}

  get visible(): boolean {
    return !this.element.hidden;
  }

  toggle(): void {
    this.element.hidden = !this.element.hidden;
  }

  show(lines: readonly string[]): void {
    if (this.element.hidden) return;
    const text = lines.join('\n');
    if (this.element.textContent !== text) this.element.textContent = text;
  }
}
