// Server-to-client text messages: a decoder that accepts exactly what schema/server.json accepts,
// so a server that drifts from the protocol is noticed at once instead of half-working.

import {
  checkFields,
  checkItems,
  isFiniteNumber,
  isInteger,
  isIntegerIn,
  isJsonObject,
  isOneOf,
  isString,
  optional,
  required,
  type FieldRules,
} from './json-checks';
import { ERROR_CODES, MODES, ProtocolError, SHADINGS, type ServerMessage } from './protocol-types';

const typeIs = (type: string) => required(`"${type}"`, (value) => value === type);
const NUMBER = 'a number';
const INTEGER = 'an integer';

const SCENE_ENTRY_RULES: FieldRules = {
  id: required('a string', isString),
  name: required('a string', isString),
  key: required('an integer from 0 to 9', (value) => isIntegerIn(value, 0, 9)),
  description: optional('a string', isString),
  hint: optional('a string', isString),
};

const ROOM_VIEWER_RULES: FieldRules = {
  id: required(INTEGER, isInteger),
  scale: required(NUMBER, isFiniteNumber),
  name: required('a string', isString),
  colour: required('"#rrggbb"', (value) => isString(value) && /^#[0-9a-f]{6}$/.test(value)),
};

function arrayOf(rules: FieldRules, what: string): (value: unknown) => boolean {
  const checkItem = (item: unknown, context: string): string | null =>
    isJsonObject(item) ? checkFields(item, rules, context) : `${context}: ${what} must be an object`;
  return (value) => Array.isArray(value) && checkItems(value, checkItem, what) === null;
}

const isPosition = (value: unknown): boolean =>
  Array.isArray(value) && value.length === 3 && value.every(isFiniteNumber);

const MESSAGE_RULES: Readonly<Record<ServerMessage['type'], FieldRules>> = {
  welcome: {
    type: typeIs('welcome'),
    protocol: required(INTEGER, isInteger),
    viewer: required(INTEGER, isInteger),
    instance: required('a string of 1-64 characters', (value) => isString(value) && value.length >= 1 && value.length <= 64),
    max_width: required(INTEGER, isInteger),
    max_height: required(INTEGER, isInteger),
    tick_hz: required(NUMBER, isFiniteNumber),
  },
  scenes: {
    type: typeIs('scenes'),
    scenes: required('an array of {id, name, key, description?, hint?}', arrayOf(SCENE_ENTRY_RULES, 'scene')),
  },
  room: {
    type: typeIs('room'),
    room: required('a string', isString),
    scene: required('a string', isString),
    scene_name: required('a string', isString),
    viewers: required('an array of {id, scale, name, colour}', arrayOf(ROOM_VIEWER_RULES, 'viewer')),
    creator: required(INTEGER, isInteger),
    locked: required('a boolean', (value) => typeof value === 'boolean'),
    chosen_by: required(INTEGER, isInteger),
    chosen_by_name: required('a string', isString),
  },
  stats: {
    type: typeIs('stats'),
    position: required('an array of 3 numbers', isPosition),
    yaw_deg: required(NUMBER, isFiniteNumber),
    pitch_deg: required(NUMBER, isFiniteNumber),
    scale: required(NUMBER, isFiniteNumber),
    mode: required('"walk" or "fly"', (value) => isOneOf(value, MODES)),
    shading: required('"lambert" or "phong"', (value) => isOneOf(value, SHADINGS)),
    render_ms: required(NUMBER, isFiniteNumber),
    encode_ms: required(NUMBER, isFiniteNumber),
    frames: required(INTEGER, isInteger),
    viewers: required(INTEGER, isInteger),
    render_scale: required(NUMBER, isFiniteNumber),
    jpeg_quality: required(INTEGER, isInteger),
    link_bytes_per_second: required(NUMBER, isFiniteNumber),
  },
  error: {
    type: typeIs('error'),
    code: required('a known error code', (value) => isOneOf(value, ERROR_CODES)),
    message: required('a string', isString),
  },
};

/** Why a parsed value is not a valid server message, or null when it is one. */
export function serverMessageProblem(value: unknown): string | null {
  if (!isJsonObject(value)) return 'a server message must be a JSON object';
  const type = value['type'];
  if (!isString(type)) return "a server message needs a string 'type'";
  if (!Object.hasOwn(MESSAGE_RULES, type)) return `unknown server message type '${type}'`;
  return checkFields(value, MESSAGE_RULES[type as ServerMessage['type']], type);
}

/** Parses and validates one server text message; throws ProtocolError on anything else. */
export function decodeServerMessage(text: string): ServerMessage {
  let parsed: unknown;
  try {
    parsed = JSON.parse(text);
  } catch {
    throw new ProtocolError('server message is not JSON');
  }
  const problem = serverMessageProblem(parsed);
  if (problem !== null) throw new ProtocolError(problem);
  return parsed as ServerMessage;
}
