/**
 * How the upload queue talks to the results server (docs/server.md): one request per outbox item, with
 * a timeout, and its answer sorted into acknowledged, to retry (network errors, 408, 425, 429, 5xx)
 * or refused for good (any other status).
 */
import { itemBody, type Outbox, type OutboxItem } from './upload-outbox.js';

/** The answer to one request. */
export type SendOutcome =
  | { kind: 'ok'; json: unknown }
  | { kind: 'retry'; error: string; retryAfterMs?: number }
  | { kind: 'refused'; status: number; message: string };

/** Options of {@link createTransport}: those of the uploader, with defaults filled in. */
export interface TransportOptions {
  /** Origin (and path prefix) of the results server; "" for the page's own. */
  readonly baseUrl: string;
  readonly fetch: typeof fetch;
  readonly setTimeout: (fn: () => void, ms: number) => unknown;
  readonly clearTimeout: (handle: unknown) => void;
  /** A request without an answer after this many ms is aborted (and retried). */
  readonly requestTimeoutMs: number;
}

/** Sends outbox items: POST /api/sessions, PUT /api/sessions/:id, PUT /api/sessions/:id/trials/:index, POST /api/sessions/:id/complete. */
export function createTransport(o: TransportOptions): (s: Outbox, item: OutboxItem) => Promise<SendOutcome> {
  async function request(
    method: string,
    path: string,
    body: unknown,
    headers: Record<string, string>,
  ): Promise<SendOutcome> {
    const controller = new AbortController();
    const t = o.setTimeout(() => controller.abort(), o.requestTimeoutMs);
    try {
      const text = body === undefined ? undefined : JSON.stringify(body);
      const res = await o.fetch(o.baseUrl + path, {
        method,
        headers: { ...(text !== undefined ? { 'Content-Type': 'application/json' } : {}), ...headers },
        signal: controller.signal,
        keepalive: text === undefined || text.length < 32_000,
        ...(text !== undefined ? { body: text } : {}),
      });
      let json: unknown = null;
      try {
        json = await res.json();
      } catch {
        /* not JSON */
      }
      if (res.ok) return { kind: 'ok', json };
      const message = (json as { message?: unknown } | null)?.message;
      if (res.status === 408 || res.status === 425 || res.status === 429 || res.status >= 500) {
        const ra = Number(res.headers.get('Retry-After'));
        return { kind: 'retry', error: `HTTP ${res.status}`, ...(ra > 0 ? { retryAfterMs: ra * 1000 } : {}) };
      }
      return {
        kind: 'refused',
        status: res.status,
        message: typeof message === 'string' ? message : `HTTP ${res.status}`,
      };
    } catch (err) {
      return { kind: 'retry', error: `network: ${(err as Error).message}` };
    } finally {
      o.clearTimeout(t);
    }
  }

  return (s, item) => {
    const auth = { Authorization: `Bearer ${s.session?.token ?? ''}` };
    const sid = encodeURIComponent(s.session?.sessionId ?? '');
    if (item.what === 'session')
      return request('POST', '/api/sessions', itemBody(s, item), { 'Idempotency-Key': s.start!.key });
    if (item.what === 'update') return request('PUT', `/api/sessions/${sid}`, itemBody(s, item), auth);
    if (item.what === 'trial')
      return request('PUT', `/api/sessions/${sid}/trials/${item.index!}`, itemBody(s, item), auth);
    return request('POST', `/api/sessions/${sid}/complete`, itemBody(s, item), auth);
  };
}
