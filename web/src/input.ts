// Keyboard and mouse on the canvas. A click takes pointer lock (Esc releases it: the browser
// does that). Keys act while the canvas has focus or the pointer is locked; mouse motion counts
// only while locked. W A S D and the arrows are reported as held/released (auto-repeat
// ignored); the other keys are commands (controls.ts has the tables).

import {
  COMMAND_KEY_CODES,
  HELP_CHARACTER,
  MOVE_KEY_CODES,
  TURN_KEY_CODES,
  sceneDigit,
  type Command,
} from './controls';
import type { TurnDirection } from './look';
import type { MoveKey } from './protocol';

export interface InputActions {
  moveKey(key: MoveKey, down: boolean): void;
  turnKey(direction: TurnDirection, down: boolean): void;
  /** Mouse counts while the pointer is locked. */
  look(dx: number, dy: number): void;
  command(command: Command): void;
  /** A digit 1-8: the scene with that key. */
  sceneKey(digit: number): void;
  /** Esc while the pointer is free. */
  escape(): void;
  /** Pointer lock was taken, released or refused. */
  pointerLockChanged(): void;
}

export class InputController {
  /** How many times a click asked for pointer lock (tests read it where headless cannot lock). */
  pointerLockRequests = 0;
  pointerLockError: string | null = null;
  /** Whether the last pointer lock request asked for (and has not been refused) raw motion. */
  unadjustedMovement = false;
  private readonly held = new Set<MoveKey>();
  private readonly turning = new Set<TurnDirection>();
  /** Taps on a touch screen do not take the pointer (there is none to take). */
  private lastPointerType = 'mouse';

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
    canvas.addEventListener('pointerdown', (event) => {
      this.lastPointerType = event.pointerType;
    });
    canvas.addEventListener('click', () => {
      canvas.focus();
      if (!this.pointerLocked && this.lastPointerType !== 'touch') this.requestPointerLock();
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

  /** Gives the pointer back (a dialog is opening). */
  releasePointer(): void {
    if (this.pointerLocked) document.exitPointerLock();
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
    const turn = TURN_KEY_CODES[event.code];
    if (moveKey !== undefined || turn !== undefined) {
      event.preventDefault();
      if (moveKey !== undefined && !this.held.has(moveKey)) {
        this.held.add(moveKey);
        this.actions.moveKey(moveKey, true);
      }
      if (turn !== undefined && !this.turning.has(turn)) {
        this.turning.add(turn);
        this.actions.turnKey(turn, true);
      }
      return;
    }
    const action = this.commandFor(event);
    if (action === null) return;
    event.preventDefault();
    if (!event.repeat) action();
  }

  private commandFor(event: KeyboardEvent): (() => void) | null {
    const digit = sceneDigit(event.code);
    if (digit !== null) return () => this.actions.sceneKey(digit);
    if (event.key === HELP_CHARACTER) return () => this.actions.command('help');
    if (event.code === 'Escape') return () => this.actions.escape();
    const command = COMMAND_KEY_CODES[event.code];
    return command === undefined ? null : () => this.actions.command(command);
  }

  private keyUp(event: KeyboardEvent): void {
    // Released wherever focus is, so a key pressed on the canvas never stays held.
    const moveKey = MOVE_KEY_CODES[event.code];
    if (moveKey !== undefined && this.held.delete(moveKey)) this.actions.moveKey(moveKey, false);
    const turn = TURN_KEY_CODES[event.code];
    if (turn !== undefined && this.turning.delete(turn)) this.actions.turnKey(turn, false);
  }

  private releaseAll(): void {
    for (const key of this.held) this.actions.moveKey(key, false);
    for (const turn of this.turning) this.actions.turnKey(turn, false);
    this.held.clear();
    this.turning.clear();
  }
}
