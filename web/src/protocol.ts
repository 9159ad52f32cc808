// The one import point for the wire protocol (protocol/README.md, version 1): message types,
// typed encoders and a validator for client messages, a validating decoder for server messages,
// and the binary frame header.

export * from './protocol-types';
export {
  encodeAck,
  encodeClientMessage,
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
  modeEvent,
  validateClientText,
  type ClientRejectionCode,
  type ClientValidation,
} from './client-messages';
export { decodeServerMessage, serverMessageProblem } from './server-messages';
export { decodeFrame, decodeFrameHeader, encodeFrameHeader } from './frame-header';
