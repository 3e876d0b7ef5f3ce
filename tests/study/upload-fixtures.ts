/** Shared by the uploader's tests: a manual clock, a fake results server, a simulated participant. */
import { createRng } from '../../src/engine/index.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import type { TrialRecord } from '../../src/study/session.js';
import { simulateParticipant } from '../../src/study/simulate.js';
import { memoryStorage } from '../../src/study/storage.js';
import { createUploader, type UploaderOptions } from '../../src/study/upload.js';

/** Lets pending promise chains run (several turns of the event loop). */
export async function settle(): Promise<void> {
  for (let i = 0; i < 10; i++) await new Promise((r) => setImmediate(r));
}

/** A manual clock with timers: time moves only in advance(). */
export function fakeClock() {
  let t = 0;
  let id = 0;
  const timers = new Map<number, { at: number; fn: () => void }>();
  return {
    now: () => t,
    setTimeout: (fn: () => void, ms: number): unknown => {
      timers.set(++id, { at: t + ms, fn });
      return id;
    },
    clearTimeout: (h: unknown) => void timers.delete(h as number),
    /** Delays of the timers still set, from now (ms). */
    pending: () => [...timers.values()].map((x) => x.at - t).sort((a, b) => a - b),
    async advance(ms: number): Promise<void> {
      const end = t + ms;
      await settle();
      for (;;) {
        const due = [...timers.entries()]
          .filter(([, x]) => x.at <= end)
          .sort(([, a], [, b]) => a.at - b.at)[0];
        if (!due) break;
        timers.delete(due[0]);
        t = due[1].at;
        due[1].fn();
        await settle();
      }
      t = end;
    },
  };
}

type Fault =
  'offline' | 'lost-ack' | 'hang' | 503 | { status: number; retryAfter?: number; message?: string };

/**
 * An in-memory results server with the real API's semantics (idempotent create by key, idempotent
 * PUT, 409 on a different body) behind a fetch that can fail on purpose: `faults` are consumed one
 * per request, in order.
 */
export function fakeServer() {
  const sessions = new Map<
    string,
    { token: string; key: string; body: string; trials: Map<number, string>; completedAt: string | null }
  >();
  const faults: Fault[] = [];
  const log: string[] = [];
  let n = 0;
  const reply = (status: number, body: unknown, headers: Record<string, string> = {}) =>
    new Response(JSON.stringify(body), {
      status,
      headers: { 'content-type': 'application/json', ...headers },
    });
  function handle(method: string, path: string, headers: Headers, body: string | undefined): Response {
    if (method === 'POST' && path === '/api/sessions') {
      const key = headers.get('idempotency-key') ?? '';
      for (const [id, s] of sessions)
        if (s.key === key)
          return s.body === body ? reply(200, { sessionId: id, token: s.token }) : reply(409, {});
      const id = `s${++n}`;
      sessions.set(id, { token: `t-${id}`, key, body: body!, trials: new Map(), completedAt: null });
      return reply(201, { sessionId: id, token: `t-${id}` });
    }
    const m = /^\/api\/sessions\/([^/]+)(?:\/trials\/(\d+)|\/complete|())$/.exec(path);
    const s = m && sessions.get(m[1]!);
    if (!s) return reply(404, { error: 'not_found', message: 'no session' });
    if (headers.get('authorization') !== `Bearer ${s.token}`)
      return reply(403, { error: 'forbidden', message: 'wrong token' });
    if (m![3] !== undefined && method === 'PUT') {
      const updated = s.body !== body;
      s.body = body!;
      return reply(200, { updated });
    }
    if (m![2] !== undefined) {
      const i = Number(m![2]);
      const prior = s.trials.get(i);
      if (prior !== undefined)
        return prior === body ? reply(200, { stored: false }) : reply(409, { message: `trial ${i} differs` });
      s.trials.set(i, body!);
      return reply(201, { stored: true });
    }
    s.completedAt ??= (JSON.parse(body ?? '{}') as { completedAt: string }).completedAt;
    return reply(200, { completedAt: s.completedAt });
  }
  const fetchImpl = async (url: string | URL | Request, init: RequestInit = {}): Promise<Response> => {
    const path = String(url).replace('https://results.example', '');
    const method = init.method ?? 'GET';
    const fault = faults.shift();
    log.push(
      `${method} ${path}${fault !== undefined ? ` [${typeof fault === 'object' ? fault.status : fault}]` : ''}`,
    );
    if (fault === 'offline') throw new TypeError('Failed to fetch');
    if (fault === 'hang')
      return new Promise((_, reject) =>
        init.signal?.addEventListener('abort', () => reject(new DOMException('aborted', 'AbortError'))),
      );
    if (fault === 503) return reply(503, { error: 'unavailable' });
    if (typeof fault === 'object')
      return reply(
        fault.status,
        { message: fault.message ?? 'no' },
        fault.retryAfter ? { 'Retry-After': String(fault.retryAfter) } : {},
      );
    const res = handle(method, path, new Headers(init.headers), init.body as string | undefined);
    if (fault === 'lost-ack') throw new TypeError('network connection was lost');
    return res;
  };
  return { fetch: fetchImpl as typeof fetch, faults, log, sessions };
}

export const doc = simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: 'upload-1' });
export const body = { ...doc, session: { ...doc.session, completedAt: null }, trials: [] };
export const trials: TrialRecord[] = doc.trials;

export function setup(over: Partial<UploaderOptions> = {}, storage = memoryStorage(), server = fakeServer()) {
  const clock = fakeClock();
  let keys = 0;
  const options: UploaderOptions = {
    baseUrl: 'https://results.example',
    storage,
    fetch: server.fetch,
    now: clock.now,
    random: createRng(42),
    setTimeout: clock.setTimeout,
    clearTimeout: clock.clearTimeout,
    newKey: () => `key-${String(++keys).padStart(16, '0')}`,
    ...over,
  };
  return { up: createUploader(options), clock, server, storage, options };
}
