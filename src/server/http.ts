import type { IncomingMessage, ServerResponse } from 'node:http';

/** One problem with a request, naming the field by JSON Pointer (e.g. "/ratings/joy"). */
export interface FieldError {
  readonly field: string;
  readonly message: string;
}

/**
 * An error that becomes a JSON response `{ error, message, field?, details? }`. Only these reach a
 * client with their message; anything else is logged and answered with a bare 500.
 */
export class HttpError extends Error {
  constructor(
    readonly status: number,
    /** Stable machine-readable code, e.g. "validation", "conflict". */
    readonly code: string,
    message: string,
    readonly details: readonly FieldError[] = [],
    readonly headers: Readonly<Record<string, string>> = {},
  ) {
    super(message);
  }
}

/** Headers on every response. The CSP allows only this origin (blob: for three.js' decoded textures). */
export const SECURITY_HEADERS: Readonly<Record<string, string>> = Object.freeze({
  'Content-Security-Policy': [
    "default-src 'self'",
    // 'wasm-unsafe-eval' compiles WebAssembly only (no eval): the meshopt and Draco decoders of compressed avatars.
    "script-src 'self' 'wasm-unsafe-eval'",
    "style-src 'self'",
    "img-src 'self' blob: data:",
    "connect-src 'self' blob: data:",
    "worker-src 'self' blob:",
    "font-src 'self'",
    "object-src 'none'",
    "base-uri 'self'",
    "form-action 'self'",
    "frame-ancestors 'none'",
  ].join('; '),
  'X-Content-Type-Options': 'nosniff',
  'X-Frame-Options': 'DENY',
  'Referrer-Policy': 'no-referrer',
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Resource-Policy': 'same-origin',
  'Permissions-Policy': 'camera=(), microphone=(), geolocation=(), payment=(), usb=()',
});

/**
 * The KTX2 transcoder's worker script (`src/render/ktx2-worker.ts`, built to
 * `/assets/ktx2-worker-<hash>.js`). A worker loaded from a URL runs under the policy of its own
 * response, not the page's: this one gets {@link TRANSCODER_WORKER_CSP} instead of the pages' policy.
 */
export const TRANSCODER_WORKER_PATH = /^\/assets\/ktx2-worker-[\w-]+\.js$/;

/**
 * The transcoder worker's policy: it may compile code ('unsafe-eval': three's Basis transcoder, built
 * with emscripten's embind, makes its bindings with `new Function`) and WebAssembly, and may load and
 * fetch nothing (its wasm is posted to it by the page). The pages keep {@link SECURITY_HEADERS}' policy.
 */
export const TRANSCODER_WORKER_CSP = "default-src 'none'; script-src 'unsafe-eval' 'wasm-unsafe-eval'";

/** Sends `body` as JSON with `status`. API responses are never cached. */
export function sendJson(
  res: ServerResponse,
  status: number,
  body: unknown,
  headers: Readonly<Record<string, string>> = {},
): void {
  const text = JSON.stringify(body);
  res.writeHead(status, {
    'Content-Type': 'application/json; charset=utf-8',
    'Content-Length': Buffer.byteLength(text),
    'Cache-Control': 'no-store',
    ...headers,
  });
  res.end(text);
}

/** Sends an {@link HttpError} as `{ error, message, field?, details? }`. */
export function sendError(res: ServerResponse, err: HttpError): void {
  const body: Record<string, unknown> = { error: err.code, message: err.message };
  if (err.details.length > 0) {
    body.field = err.details[0]!.field;
    body.details = err.details;
  }
  sendJson(res, err.status, body, err.headers);
}

/** Past this many bytes an oversized body is not even drained: the connection is cut. */
export const DRAIN_LIMIT = 8 * 1024 * 1024;

/**
 * Reads and parses a JSON request body of at most `limit` bytes. Rejects with 415 unless the
 * Content-Type is application/json, with 413 past the limit, and with 400 on malformed JSON. An
 * empty body parses as undefined. An oversized body is drained (so the client reads the 413) up to
 * {@link DRAIN_LIMIT}; beyond that the 413 closes the connection.
 */
export function readJson(req: IncomingMessage, limit: number): Promise<unknown> {
  return new Promise((resolve, reject) => {
    const declared = req.headers['content-length'];
    const hasBody =
      declared !== undefined ? declared !== '0' : req.headers['transfer-encoding'] !== undefined;
    if (!hasBody) {
      resolve(undefined);
      return;
    }
    const type = (req.headers['content-type'] ?? '').split(';')[0]!.trim().toLowerCase();
    const tooLarge = (close: boolean) =>
      new HttpError(
        413,
        'payload_too_large',
        `the body is larger than this route's limit of ${limit} bytes`,
        [],
        close ? { Connection: 'close' } : {},
      );
    if (declared !== undefined && Number(declared) > DRAIN_LIMIT) {
      reject(tooLarge(true));
      return;
    }
    const chunks: Buffer[] = [];
    let size = 0;
    let over = false;
    let settled = false;
    const settle = (f: () => void) => {
      if (!settled) {
        settled = true;
        f();
      }
    };
    req.on('data', (chunk: Buffer) => {
      size += chunk.length;
      if (size > DRAIN_LIMIT) {
        settle(() => reject(tooLarge(true)));
        req.pause();
        return;
      }
      if (size > limit) over = true;
      if (!over) chunks.push(chunk);
    });
    req.on('end', () => {
      if (over) return settle(() => reject(tooLarge(false)));
      if (type !== 'application/json')
        return settle(() =>
          reject(new HttpError(415, 'unsupported_media_type', 'the body must be sent as application/json')),
        );
      const text = Buffer.concat(chunks).toString('utf8');
      try {
        const value: unknown = text === '' ? undefined : JSON.parse(text);
        settle(() => resolve(value));
      } catch (err) {
        settle(() =>
          reject(new HttpError(400, 'invalid_json', `the body is not valid JSON: ${(err as Error).message}`)),
        );
      }
    });
    req.on('error', (err) => settle(() => reject(err)));
  });
}
