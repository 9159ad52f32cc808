// The binary frame message: a fixed 32-byte little-endian header, then the JPEG bytes.
//
// offset size field            offset size field
//  0      4   magic "BLYF"      16     2   width
//  4      2   version (1)       18     2   height
//  6      2   flags             20     4   render time, us
//  8      4   frame id          24     4   encode time, us
// 12      4   last input seq    28     4   samples per pixel

import {
  FRAME_HEADER_SIZE,
  FRAME_HEADER_VERSION,
  MAX_UINT32,
  ProtocolError,
  type FrameHeader,
} from './protocol-types';

const MAGIC = [0x42, 0x4c, 0x59, 0x46] as const; // "BLYF"
const LITTLE_ENDIAN = true;
const MAX_UINT16 = 0xffff;

/** Reads the header at the start of a binary frame message. */
export function decodeFrameHeader(buffer: ArrayBuffer): FrameHeader {
  if (buffer.byteLength < FRAME_HEADER_SIZE) {
    throw new ProtocolError(`frame too short: ${buffer.byteLength} bytes, the header alone is ${FRAME_HEADER_SIZE}`);
  }
  const data = new DataView(buffer, 0, FRAME_HEADER_SIZE);
  if (MAGIC.some((byte, i) => data.getUint8(i) !== byte)) throw new ProtocolError('frame has a bad magic (not "BLYF")');
  const version = data.getUint16(4, LITTLE_ENDIAN);
  if (version !== FRAME_HEADER_VERSION) throw new ProtocolError(`unsupported frame header version ${version}`);
  return {
    flags: data.getUint16(6, LITTLE_ENDIAN),
    frame_id: data.getUint32(8, LITTLE_ENDIAN),
    last_input_seq: data.getUint32(12, LITTLE_ENDIAN),
    width: data.getUint16(16, LITTLE_ENDIAN),
    height: data.getUint16(18, LITTLE_ENDIAN),
    render_us: data.getUint32(20, LITTLE_ENDIAN),
    encode_us: data.getUint32(24, LITTLE_ENDIAN),
    samples: data.getUint32(28, LITTLE_ENDIAN),
  };
}

/** Splits a binary frame message into its header and (a view of) its JPEG bytes. */
export function decodeFrame(buffer: ArrayBuffer): { header: FrameHeader; jpeg: Uint8Array<ArrayBuffer> } {
  const header = decodeFrameHeader(buffer);
  return { header, jpeg: new Uint8Array(buffer, FRAME_HEADER_SIZE) };
}

function checkField(name: keyof FrameHeader, value: number, max: number): void {
  if (!Number.isInteger(value) || value < 0 || value > max) {
    throw new RangeError(`frame header ${name} must be an integer from 0 to ${max}, got ${value}`);
  }
}

/** Builds a frame message: the header, followed by `payload` (the JPEG) when given. */
export function encodeFrameHeader(header: FrameHeader, payload: Uint8Array = new Uint8Array(0)): ArrayBuffer {
  checkField('flags', header.flags, MAX_UINT16);
  checkField('width', header.width, MAX_UINT16);
  checkField('height', header.height, MAX_UINT16);
  for (const name of ['frame_id', 'last_input_seq', 'render_us', 'encode_us', 'samples'] as const) {
    checkField(name, header[name], MAX_UINT32);
  }
  const buffer = new ArrayBuffer(FRAME_HEADER_SIZE + payload.byteLength);
  const data = new DataView(buffer);
  MAGIC.forEach((byte, i) => data.setUint8(i, byte));
  data.setUint16(4, FRAME_HEADER_VERSION, LITTLE_ENDIAN);
  data.setUint16(6, header.flags, LITTLE_ENDIAN);
  data.setUint32(8, header.frame_id, LITTLE_ENDIAN);
  data.setUint32(12, header.last_input_seq, LITTLE_ENDIAN);
  data.setUint16(16, header.width, LITTLE_ENDIAN);
  data.setUint16(18, header.height, LITTLE_ENDIAN);
  data.setUint32(20, header.render_us, LITTLE_ENDIAN);
  data.setUint32(24, header.encode_us, LITTLE_ENDIAN);
  data.setUint32(28, header.samples, LITTLE_ENDIAN);
  new Uint8Array(buffer, FRAME_HEADER_SIZE).set(payload);
  return buffer;
}
