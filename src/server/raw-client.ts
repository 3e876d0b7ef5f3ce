/**
 * A lean load client for the server's benchmark (bench/server.ts): one keep-alive HTTP/1.1 connection on
 * a raw socket that sends prepared requests one after another and reads only each answer's status line
 * and `Content-Length`. node:http's client costs about as much CPU per request as the server itself;
 * on a machine where the client shares the cores with the server and the database, that would measure
 * the client. Never imported by the server itself.
 */
import { connect, type Socket } from 'node:net';

/** The bytes of one request with a JSON body (or none), ready for {@link RawConnection.request}. */
export function rawRequest(method: string, url: URL, path: string, token: string, body?: unknown): Buffer {
  const text = body === undefined ? '' : JSON.stringify(body);
  const head =
    `${method} ${path} HTTP/1.1\r\nHost: ${url.host}\r\nAuthorization: Bearer ${token}\r\n` +
    (text ? `Content-Type: application/json\r\nContent-Length: ${Buffer.byteLength(text)}\r\n` : '') +
    '\r\n';
  return Buffer.from(head + text, 'utf8');
}

const HEADER_END = Buffer.from('\r\n\r\n');

/** One keep-alive connection; requests go one at a time (a second before the first's answer throws). */
export class RawConnection {
  readonly #socket: Socket;
  #buf: Buffer = Buffer.alloc(0);
  #pending: { resolve: (status: number) => void; reject: (err: Error) => void } | undefined;
  #error: Error | undefined;

  private constructor(socket: Socket) {
    this.#socket = socket;
    socket.setNoDelay(true);
    socket.on('data', (chunk: Buffer) => {
      this.#buf = this.#buf.length === 0 ? chunk : Buffer.concat([this.#buf, chunk]);
      this.#parse();
    });
    const fail = (err: Error) => {
      this.#error ??= err;
      const p = this.#pending;
      this.#pending = undefined;
      p?.reject(this.#error);
    };
    socket.on('error', fail);
    socket.on('close', () => fail(new Error('the server closed the connection')));
  }

  /** Connects to `url`'s host and port. */
  static open(url: URL): Promise<RawConnection> {
    return new Promise((resolve, reject) => {
      const socket = connect({ host: url.hostname, port: Number(url.port) }, () => {
        socket.off('error', reject);
        resolve(new RawConnection(socket));
      });
      socket.once('error', reject);
    });
  }

  /** Sends `bytes` (see {@link rawRequest}); resolves with the answer's status once its body is read. */
  request(bytes: Buffer): Promise<number> {
    if (this.#error) return Promise.reject(this.#error);
    if (this.#pending) return Promise.reject(new Error('one request at a time on a RawConnection'));
    return new Promise((resolve, reject) => {
      this.#pending = { resolve, reject };
      this.#socket.write(bytes);
    });
  }

  /** Closes the connection. */
  close(): void {
    this.#socket.destroy();
  }

  #parse(): void {
    const end = this.#buf.indexOf(HEADER_END);
    if (end < 0 || !this.#pending) return;
    const head = this.#buf.toString('latin1', 0, end);
    const status = Number(head.slice(9, 12));
    const length = /\r\ncontent-length:\s*(\d+)/i.exec(head);
    if (!length || /\r\ntransfer-encoding:/i.test(head)) {
      const err = new Error(`answer without a Content-Length (status ${status}): ${head.split('\r\n')[0]}`);
      this.#error = err;
      const p = this.#pending;
      this.#pending = undefined;
      this.#socket.destroy();
      p.reject(err);
      return;
    }
    const total = end + HEADER_END.length + Number(length[1]);
    if (this.#buf.length < total) return;
    this.#buf = this.#buf.subarray(total);
    const p = this.#pending;
    this.#pending = undefined;
    p.resolve(status);
  }
}
