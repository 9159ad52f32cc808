// Every control in one place: the keys the input code acts on and the help overlay's text are
// both made from these tables, so the help cannot leave a control out or list one that is gone.

import { PAD_BUTTON_COMMANDS } from './gamepad';
import type { TurnDirection } from './look';
import type { MoveKey } from './protocol-types';

export type Command =
  | 'shading'
  | 'reset'
  | 'mode'
  | 'stats'
  | 'help'
  | 'settings'
  | 'fullscreen'
  | 'copyLink'
  | 'previousScene'
  | 'nextScene';

// Physical key positions (event.code), so WASD stays WASD on other keyboard layouts.
export const MOVE_KEY_CODES: Readonly<Record<string, MoveKey>> = { KeyW: 'w', KeyA: 'a', KeyS: 's', KeyD: 'd' };
export const TURN_KEY_CODES: Readonly<Record<string, TurnDirection>> = {
  ArrowLeft: 'left',
  ArrowRight: 'right',
  ArrowUp: 'up',
  ArrowDown: 'down',
};
export const COMMAND_KEY_CODES: Readonly<Record<string, Command>> = {
  KeyQ: 'shading',
  KeyE: 'reset',
  KeyF: 'mode',
  KeyI: 'stats',
  KeyH: 'help',
  KeyM: 'fullscreen',
  BracketLeft: 'previousScene',
  BracketRight: 'nextScene',
};
/** Matched by the character typed, wherever a layout puts it. */
export const HELP_CHARACTER = '?';

/** Digits 1-8 (top row or keypad) select the thesis scene with that number. */
export function sceneDigit(code: string): number | null {
  const match = /^(?:Digit|Numpad)([1-8])$/.exec(code);
  return match === null ? null : Number(match[1]);
}

export const COMMAND_DESCRIPTIONS: Readonly<Record<Command, string>> = {
  shading: 'Switch shading: Lambert or Phong',
  reset: "Back to the scene's start",
  mode: 'Switch walking and flying (flying, W goes where you look)',
  stats: 'Show or hide the stats: fps, latency, bandwidth, render time',
  help: 'Show or hide this help',
  settings: 'Settings: mouse sensitivity, invert Y, frame rate, resolution',
  fullscreen: 'Full screen',
  copyLink: 'Copy a link to this room and scene',
  previousScene: 'Previous scene in the menu (for everyone in the room)',
  nextScene: 'Next scene in the menu (for everyone in the room)',
};

const PAD_BUTTON_NAMES: Readonly<Record<number, string>> = {
  0: 'A',
  1: 'B',
  2: 'X',
  3: 'Y',
  4: 'Left bumper',
  5: 'Right bumper',
  9: 'Start',
};

function keyLabel(code: string): string {
  const named: Record<string, string> = { BracketLeft: '[', BracketRight: ']' };
  return named[code] ?? code.replace(/^Key/, '');
}

export interface HelpRow {
  keys: string;
  does: string;
}
export interface HelpSection {
  title: string;
  rows: HelpRow[];
}

const commandRows = (bindings: Readonly<Record<string | number, Command>>, label: (binding: string) => string): HelpRow[] => {
  const byCommand = new Map<Command, string[]>();
  for (const [binding, command] of Object.entries(bindings)) byCommand.set(command, [...(byCommand.get(command) ?? []), label(binding)]);
  return [...byCommand].map(([command, labels]) => ({ keys: labels.join(' or '), does: COMMAND_DESCRIPTIONS[command] }));
};

export const HELP_SECTIONS: readonly HelpSection[] = [
  {
    title: 'Keyboard and mouse',
    rows: [
      { keys: 'Click the view', does: 'Take the mouse pointer to look around (Esc gives it back)' },
      { keys: 'Mouse', does: 'Look around' },
      { keys: Object.keys(MOVE_KEY_CODES).map(keyLabel).join(' '), does: 'Walk: forward, left, back, right' },
      { keys: '← → ↑ ↓', does: 'Turn, look up and down' },
      { keys: 'Tab, Enter, Space', does: 'Move between the buttons and menus, and use them' },
      { keys: 'Esc', does: 'Give the pointer back; close this help, the settings or the scene card' },
    ],
  },
  {
    title: 'Keys',
    rows: [
      ...commandRows(COMMAND_KEY_CODES, keyLabel).map((row) =>
        row.does === COMMAND_DESCRIPTIONS.help ? { ...row, keys: `${row.keys} or ${HELP_CHARACTER}` } : row,
      ),
      { keys: '1 – 8', does: "Switch the room's scene to thesis scene 1 to 8 (for everyone in the room)" },
    ],
  },
  {
    title: 'Touch',
    rows: [
      { keys: 'Stick, bottom left', does: 'Walk' },
      { keys: 'Drag anywhere else', does: 'Look around' },
      { keys: 'Buttons, top right', does: 'Scenes, help, settings, stats, full screen, copy link' },
    ],
  },
  {
    title: 'Gamepad',
    rows: [
      { keys: 'Left stick or d-pad', does: 'Walk' },
      { keys: 'Right stick', does: 'Look around' },
      ...commandRows(PAD_BUTTON_COMMANDS, (index) => PAD_BUTTON_NAMES[Number(index)] ?? `Button ${index}`),
    ],
  },
];
