// What a closed socket means for the person looking at the page, and whether to try again.

export type ReconnectPolicy =
  /** Never: the page itself is wrong (protocol mismatch) and only a reload can fix it. */
  | 'never'
  /** Soon, with the usual doubling delays: the connection was lost. */
  | 'backoff'
  /** Only after the longest delay: the server closed us deliberately; hammering it would not help. */
  | 'slow';

export interface CloseMeaning {
  /** What to show; persistent when the client will not reconnect by itself. */
  notice: string;
  reconnect: ReconnectPolicy;
}

export const OUT_OF_DATE_NOTICE = 'This page is out of date with the server (protocol mismatch) — reload';

export const CLOSE_PROTOCOL_MISMATCH = 4000;
export const CLOSE_TOO_MANY_BAD_MESSAGES = 4001;
export const CLOSE_FLOODING = 4002;
export const CLOSE_FULL = 4003;
export const CLOSE_MESSAGE_TOO_LARGE = 1009;

export function describeClose(code: number): CloseMeaning {
  switch (code) {
    case CLOSE_PROTOCOL_MISMATCH:
      return { notice: OUT_OF_DATE_NOTICE, reconnect: 'never' };
    case CLOSE_TOO_MANY_BAD_MESSAGES:
      return { notice: 'Disconnected by the server: too many bad messages from this page. Reconnecting…', reconnect: 'slow' };
    case CLOSE_FLOODING:
      return { notice: 'Disconnected by the server: this page sent messages too fast. Reconnecting…', reconnect: 'slow' };
    case CLOSE_FULL:
      return { notice: 'The room or the server is full. Retrying…', reconnect: 'slow' };
    case CLOSE_MESSAGE_TOO_LARGE:
      return { notice: 'Disconnected: a message was too large. Reconnecting…', reconnect: 'backoff' };
    default:
      return { notice: 'Reconnecting…', reconnect: 'backoff' };
  }
}
