// The WebSocket to ws(s)://<host>/ws?room=NAME: opens it, hands decoded text messages and binary frames
// on, and after an unexpected close opens a new one with growing delays, unless the close says
// that retrying cannot help.

import { Backoff } from './backoff';
import { describeClose, type CloseMeaning } from './close-reasons';
import { decodeServerMessage, ProtocolError, type ServerMessage } from './protocol';

export interface ConnectionHandlers {
  opened(): void;
  text(message: ServerMessage): void;
  frame(data: ArrayBuffer): void;
  /** A server message the protocol does not allow (a server bug, or a mismatched build). */
  invalidMessage(problem: string): void;
  /** The socket closed; `retryInMs` is null when no new attempt will be made. */
  closed(code: number, meaning: CloseMeaning, retryInMs: number | null): void;
}

/**
 * The room goes in the URL as well as in `join`: a proxy in front of several servers routes on
 * it, so that everyone in a room reaches the same one (and a reconnect finds it again).
 */
export function webSocketUrl(location: Pick<Location, 'protocol' | 'host'>, room: string): string {
  const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
  return `${scheme}//${location.host}/ws?room=${encodeURIComponent(room)}`;
}

export class Connection {
  /** How many sockets were opened (1 + reconnect attempts). */
  attempts = 0;
  /** When the next attempt is due (performance.now() time), null while none is waiting. */
  retryAt: number | null = null;
  private socket: WebSocket | null = null;
  private retryTimer: ReturnType<typeof setTimeout> | null = null;
  private stopped = false;
  private readonly backoff = new Backoff(250, 5000);

  constructor(
    private readonly url: string,
    private readonly handlers: ConnectionHandlers,
  ) {}

  start(): void {
    this.stopped = false;
    this.open();
  }

  /** Closes for good: no reconnecting (used when the server speaks another protocol). */
  stop(): void {
    this.stopped = true;
    this.cancelRetry();
    this.socket?.close(1000);
  }

  /** The user would rather not wait: the waiting attempt, now. */
  retryNow(): void {
    if (this.stopped || this.retryTimer === null) return;
    this.cancelRetry();
    this.open();
  }

  private cancelRetry(): void {
    if (this.retryTimer !== null) clearTimeout(this.retryTimer);
    this.retryTimer = null;
    this.retryAt = null;
  }

  /** The server accepted this client: the next lost connection starts again from short delays. */
  confirmHealthy(): void {
    this.backoff.reset();
  }

  send(text: string): boolean {
    if (this.socket === null || this.socket.readyState !== WebSocket.OPEN) return false;
    this.socket.send(text);
    return true;
  }

  private open(): void {
    this.retryTimer = null;
    this.retryAt = null;
    this.attempts++;
    const socket = new WebSocket(this.url);
    socket.binaryType = 'arraybuffer';
    this.socket = socket;
    socket.addEventListener('open', () => this.handlers.opened());
    socket.addEventListener('message', (event: MessageEvent<unknown>) => this.dispatch(event.data));
    // A failed attempt fires 'error' then 'close'; the close handler alone decides what follows.
    socket.addEventListener('close', (event) => this.onClose(socket, event.code));
  }

  private dispatch(data: unknown): void {
    if (data instanceof ArrayBuffer) {
      this.handlers.frame(data);
      return;
    }
    if (typeof data !== 'string') return;
    try {
      this.handlers.text(decodeServerMessage(data));
    } catch (error) {
      if (!(error instanceof ProtocolError)) throw error;
      this.handlers.invalidMessage(error.message);
    }
  }

  private onClose(socket: WebSocket, code: number): void {
    if (socket !== this.socket) return;
    this.socket = null;
    const meaning = describeClose(code);
    let retryInMs: number | null = null;
    if (!this.stopped && meaning.reconnect !== 'never') {
      if (meaning.reconnect === 'slow') this.backoff.skipToMaximum();
      retryInMs = this.backoff.nextDelay();
      this.retryTimer = setTimeout(() => this.open(), retryInMs);
      this.retryAt = performance.now() + retryInMs;
    }
    this.handlers.closed(code, meaning, retryInMs);
  }
}
