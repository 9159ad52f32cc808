// The protocol's test vectors (protocol/vectors/*.json, shared with the C++ tests) against the
// TypeScript encoders, validator and decoders; and the hand-written validators against the JSON
// Schemas themselves (via Ajv), on the vectors and on many mutations of them.

import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { Ajv2020 } from 'ajv/dist/2020';
import { describe, expect, it } from 'vitest';
import {
  ProtocolError,
  decodeFrame,
  decodeFrameHeader,
  decodeServerMessage,
  encodeAck,
  encodeClientMessage,
  encodeFrameHeader,
  encodeHello,
  encodeInput,
  encodeJoin,
  encodeLock,
  encodePlace,
  encodeReset,
  encodeSelectScene,
  encodeSettings,
  encodeShading,
  encodeView,
  validateClientText,
  type ClientMessage,
  type FrameHeader,
} from '../src/protocol';

const protocolDir = fileURLToPath(new URL('../../protocol/', import.meta.url));
const readJson = <T>(relative: string): T => JSON.parse(readFileSync(protocolDir + relative, 'utf8')) as T;

interface ClientVectors {
  valid: { name: string; message: ClientMessage }[];
  invalid: { name: string; text: string; error: string }[];
}
interface ServerVectors {
  valid: { name: string; message: Record<string, unknown> }[];
}
interface FrameVectors {
  size: number;
  valid: { name: string; fields: FrameHeader; hex: string }[];
  invalid: { name: string; hex: string; reason: string }[];
}

const clientVectors = readJson<ClientVectors>('vectors/client_messages.json');
const serverVectors = readJson<ServerVectors>('vectors/server_messages.json');
const frameVectors = readJson<FrameVectors>('vectors/frame_headers.json');

const ajv = new Ajv2020({ strict: false, allErrors: false });
const clientSchemaAccepts = ajv.compile(readJson<object>('schema/client.json'));
const serverSchemaAccepts = ajv.compile(readJson<object>('schema/server.json'));

function serverDecoderAccepts(text: string): boolean {
  try {
    decodeServerMessage(text);
    return true;
  } catch (error) {
    if (error instanceof ProtocolError) return false;
    throw error;
  }
}

const fromHex = (hex: string): ArrayBuffer => {
  const bytes = new Uint8Array(hex.length / 2);
  for (let i = 0; i < bytes.length; i++) bytes[i] = parseInt(hex.slice(2 * i, 2 * i + 2), 16);
  return bytes.buffer;
};
const toHex = (buffer: ArrayBuffer): string =>
  [...new Uint8Array(buffer)].map((byte) => byte.toString(16).padStart(2, '0')).join('');

/** The typed encoder for a message, so each encoder is exercised with the vector's fields. */
function encodeWithTypedEncoder(message: ClientMessage): string {
  switch (message.type) {
    case 'hello':
      return encodeHello(message.client);
    case 'join':
      return encodeJoin(message.room, message.scene, message.name, message.locked);
    case 'lock':
      return encodeLock(message.locked);
    case 'place':
      return encodePlace({ position: message.position, yawDeg: message.yaw_deg, pitchDeg: message.pitch_deg });
    case 'view':
      return encodeView(message.width, message.height, message.dpr);
    case 'input':
      return encodeInput(message.seq, message.events);
    case 'shading':
      return encodeShading(message.shading);
    case 'reset':
      return encodeReset();
    case 'select_scene':
      return encodeSelectScene(message.scene);
    case 'ack':
      return encodeAck(message.frame);
    case 'settings':
      return encodeSettings(message);
  }
}

describe('client message vectors', () => {
  it('has vectors to check', () => {
    expect(clientVectors.valid.length).toBeGreaterThan(0);
    expect(clientVectors.invalid.length).toBeGreaterThan(0);
  });

  for (const vector of clientVectors.valid) {
    it(`accepts and encodes "${vector.name}"`, () => {
      const text = JSON.stringify(vector.message);
      expect(validateClientText(text)).toEqual({ ok: true, message: vector.message });
      expect(JSON.parse(encodeClientMessage(vector.message))).toEqual(vector.message);
      expect(JSON.parse(encodeWithTypedEncoder(vector.message))).toEqual(vector.message);
      expect(clientSchemaAccepts(vector.message)).toBe(true);
    });
  }

  for (const vector of clientVectors.invalid) {
    it(`rejects "${vector.name}" with ${vector.error}`, () => {
      const result = validateClientText(vector.text);
      expect(result.ok).toBe(false);
      if (!result.ok) expect(result.code).toBe(vector.error);
      if (vector.error !== 'not_json') expect(clientSchemaAccepts(JSON.parse(vector.text))).toBe(false);
    });
  }
});

describe('client message rules beyond the vectors', () => {
  it('rejects unknown fields and missing required fields of every valid vector', () => {
    for (const { message } of clientVectors.valid) {
      expect(validateClientText(JSON.stringify({ ...message, extra: 1 })).ok).toBe(false);
      for (const field of Object.keys(message)) {
        const { [field]: _removed, ...rest } = message as unknown as Record<string, unknown>;
        const optionalFields: Partial<Record<ClientMessage['type'], string[]>> = {
          hello: ['client'],
          join: ['scene', 'name', 'locked'],
          view: ['dpr'],
          settings: ['fov_deg', 'jpeg_quality', 'quality'],
        };
        const expected = optionalFields[message.type]?.includes(field) ?? false;
        expect(validateClientText(JSON.stringify(rest)).ok, `${message.type} without ${field}`).toBe(expected);
      }
    }
  });

  it('rejects text over 64 KiB as too_large', () => {
    const text = JSON.stringify({ type: 'hello', protocol: 1, client: 'x'.repeat(70000) });
    expect(validateClientText(text)).toMatchObject({ ok: false, code: 'too_large' });
  });

  it('counts the client name in code points, as JSON Schema does', () => {
    expect(validateClientText(JSON.stringify({ type: 'hello', protocol: 1, client: '😀'.repeat(128) })).ok).toBe(true);
    expect(validateClientText(JSON.stringify({ type: 'hello', protocol: 1, client: '😀'.repeat(129) })).ok).toBe(false);
  });

  it('refuses to encode what the server would reject', () => {
    expect(() => encodeView(0, 600)).toThrow(ProtocolError);
    expect(() => encodeView(800, 600, 5)).toThrow(ProtocolError);
    expect(() => encodeJoin('../etc')).toThrow(ProtocolError);
    expect(() => encodeInput(1, [])).toThrow(ProtocolError);
    expect(() => encodeInput(1, [{ kind: 'mouse', dx: Number.NaN, dy: 0 }])).toThrow(ProtocolError);
    expect(() => encodeAck(-1)).toThrow(ProtocolError);
    expect(() => encodeSelectScene('')).toThrow(ProtocolError);
  });
});

describe('server message vectors', () => {
  it('has vectors to check', () => expect(serverVectors.valid.length).toBeGreaterThan(0));

  for (const vector of serverVectors.valid) {
    it(`decodes "${vector.name}"`, () => {
      expect(decodeServerMessage(JSON.stringify(vector.message))).toEqual(vector.message);
      expect(serverSchemaAccepts(vector.message)).toBe(true);
    });
  }

  it('rejects unknown fields, missing fields, unknown types and non-JSON', () => {
    for (const { message } of serverVectors.valid) {
      expect(() => decodeServerMessage(JSON.stringify({ ...message, extra: 1 }))).toThrow(ProtocolError);
      for (const field of Object.keys(message)) {
        const { [field]: _removed, ...rest } = message;
        expect(() => decodeServerMessage(JSON.stringify(rest)), `${String(message['type'])} without ${field}`).toThrow(
          ProtocolError,
        );
      }
    }
    expect(() => decodeServerMessage('{"type": "teleport"}')).toThrow(ProtocolError);
    expect(() => decodeServerMessage('{"type": "welcome",')).toThrow(ProtocolError);
    expect(() => decodeServerMessage('[]')).toThrow(ProtocolError);
    expect(() => decodeServerMessage('{"type":"error","code":"oops","message":"x"}')).toThrow(ProtocolError);
    const stats = serverVectors.valid.find((vector) => vector.message['type'] === 'stats')?.message;
    expect(stats).toBeDefined();
    expect(() => decodeServerMessage(JSON.stringify({ ...stats, position: [0, 0] }))).toThrow(ProtocolError);
    expect(() => decodeServerMessage(JSON.stringify({ ...stats, position: [0, 0, 'x'] }))).toThrow(ProtocolError);
  });
});

describe('frame header vectors', () => {
  it('is 32 bytes', () => expect(frameVectors.size).toBe(32));

  for (const vector of frameVectors.valid) {
    it(`encodes and decodes "${vector.name}"`, () => {
      expect(toHex(encodeFrameHeader(vector.fields))).toBe(vector.hex);
      expect(decodeFrameHeader(fromHex(vector.hex))).toEqual(vector.fields);
    });

    it(`carries the JPEG after "${vector.name}"`, () => {
      const jpeg = new Uint8Array([0xff, 0xd8, 0xff, 0xd9]);
      const frame = decodeFrame(encodeFrameHeader(vector.fields, jpeg));
      expect(frame.header).toEqual(vector.fields);
      expect([...frame.jpeg]).toEqual([...jpeg]);
    });

    it(`rejects "${vector.name}" with a flipped magic byte, another version, or cut short`, () => {
      for (let i = 0; i < 4; i++) {
        const bytes = new Uint8Array(fromHex(vector.hex));
        bytes[i] = (bytes[i] ?? 0) ^ 0x01;
        expect(() => decodeFrameHeader(bytes.buffer)).toThrow(/magic/);
      }
      const versioned = new Uint8Array(fromHex(vector.hex));
      versioned[4] = 2;
      expect(() => decodeFrameHeader(versioned.buffer)).toThrow(/version/);
      expect(() => decodeFrameHeader(fromHex(vector.hex).slice(0, 31))).toThrow(/short/);
    });
  }

  const reasonPatterns: Record<string, RegExp> = {
    'too short': /short/,
    'bad magic': /magic/,
    'unsupported version': /version/,
  };
  for (const vector of frameVectors.invalid) {
    it(`rejects "${vector.name}" (${vector.reason})`, () => {
      expect(() => decodeFrameHeader(fromHex(vector.hex))).toThrow(ProtocolError);
      expect(() => decodeFrameHeader(fromHex(vector.hex))).toThrow(reasonPatterns[vector.reason] ?? /./);
    });
  }

  it('refuses to encode fields that do not fit', () => {
    const base = frameVectors.valid[0]!.fields;
    expect(() => encodeFrameHeader({ ...base, width: 65536 })).toThrow(RangeError);
    expect(() => encodeFrameHeader({ ...base, frame_id: -1 })).toThrow(RangeError);
    expect(() => encodeFrameHeader({ ...base, samples: 1.5 })).toThrow(RangeError);
  });
});

// ---- the validators against the schemas, on mutations of the vectors ----

/** A small deterministic generator (mulberry32), so a failure reproduces. */
function randomGenerator(seed: number): () => number {
  let state = seed >>> 0;
  return () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// Values chosen to sit on and around every limit in the schemas.
const INTERESTING_VALUES: unknown[] = [
  0, 1, -1, 0.5, 0.4, 1.5, 4, 4.5, 9, 10, 64, 65, 16384, 16385, 10000, -10000, 10000.5, -10001,
  4294967295, 4294967296, 1e300, -1e300, '', 'a', 'lobby', '1-3d-portal', '../etc', 'a'.repeat(64),
  'a'.repeat(65), 'w', 'x', 'fly', 'walk', 'phong', 'toon', 'key', 'mouse', 'mode', 'hello', 'bad_message',
  true, false, null, [], [1, 2, 3], [0, 0, 0], {}, { kind: 'key', key: 'w', down: true },
  { kind: 'mouse', dx: 1, dy: 1 }, { id: 'x', name: 'y', key: 1 }, { id: 1, scale: 1 },
];

function mutate(value: unknown, random: () => number, depth = 0): unknown {
  const pick = <T>(items: readonly T[]): T => items[Math.floor(random() * items.length)] as T;
  if (Array.isArray(value)) {
    const copy = [...value];
    const action = random();
    if (action < 0.2 || copy.length === 0) copy.push(pick(INTERESTING_VALUES));
    else if (action < 0.4) copy.splice(Math.floor(random() * copy.length), 1);
    else {
      const i = Math.floor(random() * copy.length);
      copy[i] = depth < 3 && random() < 0.7 ? mutate(copy[i], random, depth + 1) : pick(INTERESTING_VALUES);
    }
    return copy;
  }
  if (typeof value === 'object' && value !== null) {
    const copy: Record<string, unknown> = { ...(value as Record<string, unknown>) };
    const keys = Object.keys(copy);
    const action = random();
    if (action < 0.15) copy[pick(['extra', 'client', 'scene', 'dpr', 'kind', 'type'])] = pick(INTERESTING_VALUES);
    else if (action < 0.3 && keys.length > 0) delete copy[pick(keys)];
    else if (keys.length > 0) {
      const key = pick(keys);
      copy[key] = depth < 3 && random() < 0.5 ? mutate(copy[key], random, depth + 1) : pick(INTERESTING_VALUES);
    }
    return copy;
  }
  return pick(INTERESTING_VALUES);
}

describe('validators agree with the JSON Schemas', () => {
  it('on 20000 mutated client messages', () => {
    const random = randomGenerator(1);
    let accepted = 0;
    for (let i = 0; i < 20000; i++) {
      const original = clientVectors.valid[i % clientVectors.valid.length]!.message;
      const candidate = mutate(original, random);
      const expected = clientSchemaAccepts(candidate);
      const result = validateClientText(JSON.stringify(candidate));
      if (result.ok !== expected) throw new Error(`disagree (schema: ${expected}) on ${JSON.stringify(candidate)}`);
      if (!result.ok) expect(result.code).toBe('bad_message');
      if (expected) accepted++;
    }
    // Both outcomes must be common, or the comparison proves little.
    expect(accepted).toBeGreaterThan(1000);
    expect(accepted).toBeLessThan(19000);
  });

  it('on 20000 mutated server messages', () => {
    const random = randomGenerator(2);
    let accepted = 0;
    for (let i = 0; i < 20000; i++) {
      const original = serverVectors.valid[i % serverVectors.valid.length]!.message;
      const candidate = mutate(original, random);
      const expected = serverSchemaAccepts(candidate);
      if (serverDecoderAccepts(JSON.stringify(candidate)) !== expected) {
        throw new Error(`disagree (schema: ${expected}) on ${JSON.stringify(candidate)}`);
      }
      if (expected) accepted++;
    }
    expect(accepted).toBeGreaterThan(1000);
    expect(accepted).toBeLessThan(19000);
  });
});
