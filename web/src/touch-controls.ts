// Touch: a thumb-stick at the bottom left walks (it holds W A S D like the keys), a finger
// dragged anywhere else on the view looks around. The stick shows on touch screens, and on any
// screen once it is touched.

import { DEGREES_PER_COUNT, TOUCH_DEGREES_PER_PIXEL, type LookDelta } from './look';
import { stickKeys } from './move-keys';
import type { MoveKey } from './protocol-types';

export interface TouchActions {
  moveKeys(keys: ReadonlySet<MoveKey>): void;
  /** Counts, as the mouse's (right and down positive). */
  look(delta: LookDelta): void;
}

/** The stick's position for a finger at (dx, dy) from its centre: -1..1 each way, within the circle. */
export function stickPosition(dx: number, dy: number, radius: number): { x: number; y: number } {
  const length = Math.hypot(dx, dy);
  const scale = length > radius ? radius / length : 1;
  return { x: (dx * scale) / radius, y: (dy * scale) / radius };
}

export class TouchControls {
  private stickPointer: number | null = null;
  private lookPointer: { id: number; x: number; y: number } | null = null;

  constructor(
    private readonly view: HTMLElement,
    private readonly stick: HTMLElement,
    private readonly knob: HTMLElement,
    private readonly actions: TouchActions,
  ) {}

  attach(): void {
    if (window.matchMedia?.('(pointer: coarse)').matches) this.stick.hidden = false;
    this.stick.addEventListener('pointerdown', (event) => this.stickDown(event));
    this.stick.addEventListener('pointermove', (event) => this.stickMove(event));
    for (const type of ['pointerup', 'pointercancel', 'lostpointercapture'] as const) {
      this.stick.addEventListener(type, (event) => this.stickUp(event));
    }
    this.view.addEventListener('pointerdown', (event) => this.lookDown(event));
    this.view.addEventListener('pointermove', (event) => this.lookMove(event));
    for (const type of ['pointerup', 'pointercancel'] as const) {
      this.view.addEventListener(type, (event) => {
        if (event.pointerId === this.lookPointer?.id) this.lookPointer = null;
      });
    }
  }

  get stickVisible(): boolean {
    return !this.stick.hidden;
  }

  private stickDown(event: PointerEvent): void {
    if (this.stickPointer !== null) return;
    event.preventDefault();
    this.stickPointer = event.pointerId;
    this.stick.setPointerCapture(event.pointerId);
    this.stickMove(event);
  }

  private stickMove(event: PointerEvent): void {
    if (event.pointerId !== this.stickPointer) return;
    const box = this.stick.getBoundingClientRect();
    const radius = box.width / 2;
    const { x, y } = stickPosition(event.clientX - (box.left + radius), event.clientY - (box.top + radius), radius);
    this.knob.style.transform = `translate(${(x * radius * 0.6).toFixed(1)}px, ${(y * radius * 0.6).toFixed(1)}px)`;
    this.actions.moveKeys(stickKeys(x, y));
  }

  private stickUp(event: PointerEvent): void {
    if (event.pointerId !== this.stickPointer) return;
    this.stickPointer = null;
    this.knob.style.transform = '';
    this.actions.moveKeys(new Set());
  }

  private lookDown(event: PointerEvent): void {
    if (event.pointerType !== 'touch' || this.lookPointer !== null) return;
    this.stick.hidden = false; // a touch screen after all
    this.lookPointer = { id: event.pointerId, x: event.clientX, y: event.clientY };
  }

  private lookMove(event: PointerEvent): void {
    const pointer = this.lookPointer;
    if (pointer === null || event.pointerId !== pointer.id) return;
    const countsPerPixel = TOUCH_DEGREES_PER_PIXEL / DEGREES_PER_COUNT;
    this.actions.look({ dx: (event.clientX - pointer.x) * countsPerPixel, dy: (event.clientY - pointer.y) * countsPerPixel });
    pointer.x = event.clientX;
    pointer.y = event.clientY;
  }
}
