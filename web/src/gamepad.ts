// Gamepads through the Gamepad API, polled with the input timer (the API has no events for
// sticks). Standard mapping: left stick or d-pad walk, right stick looks, face and shoulder
// buttons are the keyboard's commands (controls.ts lists them for the help overlay).

import type { Command } from './controls';
import { stickKeys } from './move-keys';
import type { MoveKey } from './protocol-types';

/** Standard-mapping button indices (w3c.github.io/gamepad, "Standard Gamepad"). */
export const PAD_BUTTON_COMMANDS: Readonly<Record<number, Command>> = {
  0: 'mode', // A / cross
  1: 'reset', // B / circle
  2: 'shading', // X / square
  3: 'stats', // Y / triangle
  4: 'previousScene', // left bumper
  5: 'nextScene', // right bumper
  9: 'help', // start / options
};
const DPAD_KEYS: Readonly<Record<number, MoveKey>> = { 12: 'w', 13: 's', 14: 'a', 15: 'd' };

/** Sticks rest a little off centre; this much lean is ignored. */
export const STICK_DEADZONE = 0.15;

export interface PadState {
  readonly axes: readonly number[];
  readonly buttons: readonly { readonly pressed: boolean }[];
}

export interface PadReading {
  /** W A S D held by the left stick and the d-pad. */
  keys: Set<MoveKey>;
  /** The right stick, -1..1 each way (right, down), past the deadzone and on a square curve for fine aim. */
  look: { x: number; y: number };
  /** Commands whose buttons went down since the last reading. */
  commands: Command[];
}

function stick(x: number, y: number): { x: number; y: number } {
  const length = Math.hypot(x, y);
  if (!(length > STICK_DEADZONE)) return { x: 0, y: 0 };
  const scaled = Math.min(1, (length - STICK_DEADZONE) / (1 - STICK_DEADZONE));
  const factor = (scaled * scaled) / length;
  return { x: x * factor, y: y * factor };
}

const axis = (pad: PadState, index: number): number => {
  const value = pad.axes[index];
  return value !== undefined && Number.isFinite(value) ? value : 0;
};

/** One pad's reading; `wasPressed` is the buttons' state at the last reading (updated in place). */
export function readPad(pad: PadState, wasPressed: boolean[]): PadReading {
  const keys = stickKeys(axis(pad, 0), axis(pad, 1), 0.5);
  for (const [index, key] of Object.entries(DPAD_KEYS)) if (pad.buttons[Number(index)]?.pressed) keys.add(key);
  const commands: Command[] = [];
  pad.buttons.forEach((button, index) => {
    const command = PAD_BUTTON_COMMANDS[index];
    if (command !== undefined && button.pressed && !wasPressed[index]) commands.push(command);
    wasPressed[index] = button.pressed;
  });
  return { keys, look: stick(axis(pad, 2), axis(pad, 3)), commands };
}

/** Reads the first connected pad on each poll; null while there is none. */
export class GamepadPoller {
  private readonly wasPressed = new Map<number, boolean[]>();

  constructor(private readonly pads: () => readonly (PadState & { index: number; connected: boolean } | null)[]) {}

  poll(): PadReading | null {
    let pads: readonly (PadState & { index: number; connected: boolean } | null)[];
    try {
      pads = this.pads();
    } catch {
      return null; // refused (a permissions policy): as if there were none
    }
    const pad = pads.find((candidate) => candidate !== null && candidate.connected) ?? null;
    if (pad === null) return null;
    let pressed = this.wasPressed.get(pad.index);
    if (pressed === undefined) {
      // Buttons already down when the pad is first seen are not presses.
      pressed = pad.buttons.map((button) => button.pressed);
      this.wasPressed.set(pad.index, pressed);
    }
    return readPad(pad, pressed);
  }
}

export function browserGamepads(): readonly (Gamepad | null)[] {
  return typeof navigator.getGamepads === 'function' ? navigator.getGamepads() : [];
}
