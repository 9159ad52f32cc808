// Client-to-server messages: a validator that mirrors the server's rules (protocol/README.md,
// schema/client.json) and encoders that refuse to produce anything the server would reject.

import {
  checkFields,
  checkItems,
  codePointLength,
  isBoolean,
  isIntegerIn,
  isInteger,
  isJsonObject,
  isNumberIn,
  isOneOf,
  isString,
  optional,
  required,
  type FieldRules,
} from './json-checks';
import {
  FOV_DEG_LIMITS,
  JPEG_QUALITY_LIMITS,
  MAX_CLIENT_NAME_LENGTH,
  MAX_PITCH_DEG,
  MAX_PLACE_COORDINATE,
  MAX_VIEWER_NAME_BYTES,
  MAX_DPR,
  MAX_INPUT_EVENTS,
  MAX_MESSAGE_BYTES,
  MAX_MOUSE_DELTA,
  MAX_UINT32,
  MAX_VIEW_SIZE,
  MIN_DPR,
  MODES,
  MOVE_KEYS,
  NAME_PATTERN,
  PROTOCOL_VERSION,
  ProtocolError,
  QUALITY_MODES,
  SHADINGS,
  type ClientMessage,
  type InputEvent,
  type JoinMessage,
  type Pose,
  type Mode,
  type SettingsMessage,
  type Shading,
} from './protocol-types';

/** The error codes the server answers invalid client text with. */
export type ClientRejectionCode = 'not_json' | 'bad_message' | 'too_large';

export type ClientValidation =
  | { ok: true; message: ClientMessage }
  | { ok: false; code: ClientRejectionCode; reason: string };

const isName = (value: unknown): boolean => isString(value) && NAME_PATTERN.test(value);
const isUint32 = (value: unknown): boolean => isIntegerIn(value, 0, MAX_UINT32);
const isViewSize = (value: unknown): boolean => isIntegerIn(value, 1, MAX_VIEW_SIZE);
const isMouseDelta = (value: unknown): boolean => isNumberIn(value, -MAX_MOUSE_DELTA, MAX_MOUSE_DELTA);
const CONTROL_CHARACTER = /[\u0000-\u001f\u007f]/;
/** What the server takes as a viewer's name (`join`). */
export const isViewerName = (value: unknown): value is string =>
  isString(value) && value.length > 0 && new TextEncoder().encode(value).length <= MAX_VIEWER_NAME_BYTES && !CONTROL_CHARACTER.test(value);
const isPlacePosition = (value: unknown): boolean =>
  Array.isArray(value) && value.length === 3 && value.every((x) => isNumberIn(x, -MAX_PLACE_COORDINATE, MAX_PLACE_COORDINATE));
const typeIs = (type: string) => required(`"${type}"`, (value) => value === type);

const NAME = '1-64 characters of A-Za-z0-9_-';

const EVENT_RULES: Readonly<Record<InputEvent['kind'], FieldRules>> = {
  key: {
    kind: required('"key"', (value) => value === 'key'),
    key: required('one of "w", "a", "s", "d"', (value) => isOneOf(value, MOVE_KEYS)),
    down: required('a boolean', isBoolean),
  },
  mouse: {
    kind: required('"mouse"', (value) => value === 'mouse'),
    dx: required(`a number within +-${MAX_MOUSE_DELTA}`, isMouseDelta),
    dy: required(`a number within +-${MAX_MOUSE_DELTA}`, isMouseDelta),
  },
  mode: {
    kind: required('"mode"', (value) => value === 'mode'),
    mode: required('"walk" or "fly"', (value) => isOneOf(value, MODES)),
  },
};

function checkInputEvent(event: unknown, context: string): string | null {
  if (!isJsonObject(event)) return `${context}: an event must be an object`;
  const kind = event['kind'];
  if (!isString(kind) || !Object.hasOwn(EVENT_RULES, kind)) {
    return `${context}: 'kind' must be "key", "mouse" or "mode"`;
  }
  return checkFields(event, EVENT_RULES[kind as InputEvent['kind']], context);
}

function isInputEventList(value: unknown): boolean {
  return (
    Array.isArray(value) &&
    value.length >= 1 &&
    value.length <= MAX_INPUT_EVENTS &&
    checkItems(value, checkInputEvent, 'events') === null
  );
}

const MESSAGE_RULES: Readonly<Record<ClientMessage['type'], FieldRules>> = {
  hello: {
    type: typeIs('hello'),
    protocol: required('an integer', isInteger),
    client: optional(`a string of at most ${MAX_CLIENT_NAME_LENGTH} characters`, (value) =>
      isString(value) && codePointLength(value) <= MAX_CLIENT_NAME_LENGTH,
    ),
  },
  join: {
    type: typeIs('join'),
    room: required(NAME, isName),
    scene: optional(`a scene id (${NAME})`, isName),
    name: optional(`1 to ${MAX_VIEWER_NAME_BYTES} bytes of UTF-8 without control characters`, isViewerName),
    locked: optional('a boolean', isBoolean),
  },
  place: {
    type: typeIs('place'),
    position: required(`an array of 3 numbers within +-${MAX_PLACE_COORDINATE}`, isPlacePosition),
    yaw_deg: required('a number from -360 to 360', (value) => isNumberIn(value, -360, 360)),
    pitch_deg: required(`a number from -${MAX_PITCH_DEG} to ${MAX_PITCH_DEG}`, (value) => isNumberIn(value, -MAX_PITCH_DEG, MAX_PITCH_DEG)),
  },
  lock: {
    type: typeIs('lock'),
    locked: required('a boolean', isBoolean),
  },
  view: {
    type: typeIs('view'),
    width: required(`an integer from 1 to ${MAX_VIEW_SIZE}`, isViewSize),
    height: required(`an integer from 1 to ${MAX_VIEW_SIZE}`, isViewSize),
    dpr: optional(`a number from ${MIN_DPR} to ${MAX_DPR}`, (value) => isNumberIn(value, MIN_DPR, MAX_DPR)),
  },
  input: {
    type: typeIs('input'),
    seq: required(`an integer from 0 to ${MAX_UINT32}`, isUint32),
    events: required(`an array of 1 to ${MAX_INPUT_EVENTS} input events`, isInputEventList),
  },
  shading: {
    type: typeIs('shading'),
    shading: required('"lambert" or "phong"', (value) => isOneOf(value, SHADINGS)),
  },
  reset: {
    type: typeIs('reset'),
  },
  select_scene: {
    type: typeIs('select_scene'),
    scene: required(`a scene id (${NAME})`, isName),
  },
  ack: {
    type: typeIs('ack'),
    frame: required(`an integer from 0 to ${MAX_UINT32}`, isUint32),
  },
  settings: {
    type: typeIs('settings'),
    fov_deg: optional(`a number from ${FOV_DEG_LIMITS.min} to ${FOV_DEG_LIMITS.max}`, (value) =>
      isNumberIn(value, FOV_DEG_LIMITS.min, FOV_DEG_LIMITS.max),
    ),
    jpeg_quality: optional(`an integer from ${JPEG_QUALITY_LIMITS.min} to ${JPEG_QUALITY_LIMITS.max}`, (value) =>
      isIntegerIn(value, JPEG_QUALITY_LIMITS.min, JPEG_QUALITY_LIMITS.max),
    ),
    quality: optional('"fixed" or "auto"', (value) => isOneOf(value, QUALITY_MODES)),
  },
};

/** Why a parsed value is not a valid client message, or null when it is one. */
function clientMessageProblem(value: unknown): string | null {
  if (!isJsonObject(value)) return 'a message must be a JSON object';
  const type = value['type'];
  if (!isString(type)) return "a message needs a string 'type'";
  if (!Object.hasOwn(MESSAGE_RULES, type)) return `unknown message type '${type}'`;
  const problem = checkFields(value, MESSAGE_RULES[type as ClientMessage['type']], type);
  if (problem === null || type !== 'input' || !Array.isArray(value['events'])) return problem;
  // Name the offending event rather than only saying the list is wrong.
  return checkItems(value['events'], checkInputEvent, 'input: events') ?? problem;
}

const utf8 = new TextEncoder();

/** Validates client text as the server does: size, then JSON, then the message's fields. */
export function validateClientText(text: string): ClientValidation {
  if (utf8.encode(text).length > MAX_MESSAGE_BYTES) {
    return { ok: false, code: 'too_large', reason: `messages are limited to ${MAX_MESSAGE_BYTES} bytes` };
  }
  let parsed: unknown;
  try {
    parsed = JSON.parse(text);
  } catch {
    return { ok: false, code: 'not_json', reason: 'the message is not JSON' };
  }
  const problem = clientMessageProblem(parsed);
  if (problem !== null) return { ok: false, code: 'bad_message', reason: problem };
  return { ok: true, message: parsed as ClientMessage };
}

/** Serialises a client message, throwing ProtocolError if the server would reject it. */
export function encodeClientMessage(message: ClientMessage): string {
  const problem = clientMessageProblem(message);
  if (problem !== null) throw new ProtocolError(problem);
  return JSON.stringify(message);
}

// Typed encoders, one per message; optional fields are left out rather than sent as null.

export function encodeHello(client?: string): string {
  return encodeClientMessage(
    client === undefined ? { type: 'hello', protocol: PROTOCOL_VERSION } : { type: 'hello', protocol: PROTOCOL_VERSION, client },
  );
}

export function encodeJoin(room: string, scene?: string, name?: string, locked?: boolean): string {
  const message: JoinMessage = { type: 'join', room };
  if (scene !== undefined) message.scene = scene;
  if (name !== undefined) message.name = name;
  if (locked !== undefined) message.locked = locked;
  return encodeClientMessage(message);
}

export function encodePlace(pose: Pose): string {
  return encodeClientMessage({ type: 'place', position: pose.position, yaw_deg: pose.yawDeg, pitch_deg: pose.pitchDeg });
}

export function encodeLock(locked: boolean): string {
  return encodeClientMessage({ type: 'lock', locked });
}

export function encodeView(width: number, height: number, dpr?: number): string {
  return encodeClientMessage(dpr === undefined ? { type: 'view', width, height } : { type: 'view', width, height, dpr });
}

export function encodeInput(seq: number, events: InputEvent[]): string {
  return encodeClientMessage({ type: 'input', seq, events });
}

export function encodeShading(shading: Shading): string {
  return encodeClientMessage({ type: 'shading', shading });
}

export function encodeReset(): string {
  return encodeClientMessage({ type: 'reset' });
}

export function encodeSelectScene(scene: string): string {
  return encodeClientMessage({ type: 'select_scene', scene });
}

export function encodeAck(frame: number): string {
  return encodeClientMessage({ type: 'ack', frame });
}

/** The stream settings; fields left undefined are left out (the server's defaults). */
export function encodeSettings(settings: Omit<SettingsMessage, 'type'>): string {
  const message: SettingsMessage = { type: 'settings' };
  if (settings.fov_deg !== undefined) message.fov_deg = settings.fov_deg;
  if (settings.jpeg_quality !== undefined) message.jpeg_quality = settings.jpeg_quality;
  if (settings.quality !== undefined) message.quality = settings.quality;
  return encodeClientMessage(message);
}

/** The mode switch travels as an input event (it is applied in sequence with the keys). */
export function modeEvent(mode: Mode): InputEvent {
  return { kind: 'mode', mode };
}
