// Keyboard and mouse on the canvas. A click takes pointer lock (Esc releases it: the browser
// does that). Keys act while the canvas has focus or the pointer is locked; mouse motion counts
// only while locked. W A S D are reported as held/released (auto-repeat ignored), the other keys
// are commands.

import type { MoveKey } from './protocol';

export interface InputActions {
  moveKey(key: MoveKey, down: boolean): void;
  look(dx: number, dy: number): void;
  toggleShading(): void;
  reset(): void;
  toggleMode(): void;
  /** A digit 1-8: the scene with that key. */
  sceneKey(digit: number): void;
  toggleOverlay(): void;
  /** Pointer lock was taken, released or refused. */
  pointerLockChanged(): void;
}

// Physical key positions (event.code), so WASD stays WASD on other keyboard layouts.
const MOVE_KEY_CODES: Readonly<Record<string, MoveKey>> = { KeyW: 'w', KeyA: 'a', KeyS: 's', KeyD: 'd' };

function sceneDigit(code: string): number | null {
  const match = /^(?:Digit|Numpad)([1-8])$/.exec(code);
  return match === null ? null : Number(match[1]);
}

export class InputController {
  /** How many times a click asked for pointer lock (tests read it where headless cannot lock). */
  pointerLockRequests = 0;
  pointerLockError: string | null = null;
  /** Whether the last pointer lock request asked for (and has not been refused) raw motion. */
  unadjustedMovement = false;
  private readonly held = new Set<MoveKey>();

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly actions: InputActions,
  ) {}

  get pointerLocked(): boolean {
    return document.pointerLockElement === this.canvas;
  }

  attach(): void {
    const canvas = this.canvas;
    canvas.tabIndex = 0;
    canvas.focus();
    canvas.addEventListener('click', () => {
      canvas.focus();
      if (!this.pointerLocked) this.requestPointerLock();
    });
    document.addEventListener('mousemove', (event) => {
      if (this.pointerLocked) this.actions.look(event.movementX, event.movementY);
    });
    document.addEventListener('pointerlockerror', () => {
      this.pointerLockError = 'the browser refused pointer lock';
      this.actions.pointerLockChanged();
    });
    document.addEventListener('pointerlockchange', () => {
      // The raw-motion attempt may have failed (and said so) before the plain one succeeded.
      if (this.pointerLocked) this.pointerLockError = null;
      this.actions.pointerLockChanged();
    });
    window.addEventListener('keydown', (event) => this.keyDown(event));
    window.addEventListener('keyup', (event) => this.keyUp(event));
    // Without focus no keyup arrives: let go of held keys rather than walk on forever.
    window.addEventListener('blur', () => this.releaseAll());
    canvas.addEventListener('blur', () => {
      if (!this.pointerLocked) this.releaseAll();
    });
    document.addEventListener('visibilitychange', () => {
      if (document.hidden) this.releaseAll();
    });
  }

  private get active(): boolean {
    return this.pointerLocked || document.activeElement === this.canvas;
  }

  /** Raw (unaccelerated) motion where the browser offers it, else plain pointer lock. */
  private requestPointerLock(): void {
    this.pointerLockRequests++;
    this.pointerLockError = null;
    this.unadjustedMovement = true;
    const plain = (): void => {
      this.unadjustedMovement = false;
      try {
        void Promise.resolve(this.canvas.requestPointerLock()).catch((error: unknown) => {
          this.pointerLockError = String(error);
        });
      } catch (error) {
        this.pointerLockError = String(error);
      }
    };
    try {
      void Promise.resolve(this.canvas.requestPointerLock({ unadjustedMovement: true })).catch(plain);
    } catch {
      plain();
    }
  }

  private keyDown(event: KeyboardEvent): void {
    if (!this.active || event.ctrlKey || event.metaKey || event.altKey) return;
    const moveKey = MOVE_KEY_CODES[event.code];
    if (moveKey !== undefined) {
      event.preventDefault();
      if (!event.repeat && !this.held.has(moveKey)) {
        this.held.add(moveKey);
        this.actions.moveKey(moveKey, true);
      }
      return;
    }
    const digit = sceneDigit(event.code);
    const command = this.command(event.code, digit);
    if (command === null) return;
    event.preventDefault();
    if (!event.repeat) command();
  }

  private command(code: string, digit: number | null): (() => void) | null {
    if (digit !== null) return () => this.actions.sceneKey(digit);
    switch (code) {
      case 'KeyQ':
        return () => this.actions.toggleShading();
      case 'KeyE':
        return () => this.actions.reset();
      case 'KeyF':
        return () => this.actions.toggleMode();
      case 'KeyI':
        return () => this.actions.toggleOverlay();
      default:
        return null;
    }
  }

  private keyUp(event: KeyboardEvent): void {
    // Released wherever focus is, so a key pressed on the canvas never stays held.
    const moveKey = MOVE_KEY_CODES[event.code];
    if (moveKey === undefined || !this.held.delete(moveKey)) return;
    this.actions.moveKey(moveKey, false);
  }

  private releaseAll(): void {
    for (const key of this.held) this.actions.moveKey(key, false);
    this.held.clear();
  }
}
