import { describe, expect, it } from 'vitest';
import { createRng } from '../../src/engine/index.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import { createResults, type TrialRecord } from '../../src/study/session.js';
import { simulateParticipant } from '../../src/study/simulate.js';
import { memoryStorage } from '../../src/study/storage.js';
import {
  backoffDelay,
  createResultsSink,
  createUploader,
  UploadError,
  type UploaderOptions,
} from '../../src/study/upload.js';

/** Lets pending promise chains run (several turns of the event loop). */
async function settle(): Promise<void> {
  for (let i = 0; i < 10; i++) await new Promise((r) => setImmediate(r));
}

/** A manual clock with timers: time moves only in advance(). */
function fakeClock() {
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
function fakeServer() {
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
    const m = /^\/api\/sessions\/([^/]+)\/(?:trials\/(\d+)|complete)$/.exec(path);
    const s = m && sessions.get(m[1]!);
    if (!s) return reply(404, { error: 'not_found', message: 'no session' });
    if (headers.get('authorization') !== `Bearer ${s.token}`)
      return reply(403, { error: 'forbidden', message: 'wrong token' });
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

const doc = simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: 'upload-1' });
const body = { ...doc, session: { ...doc.session, completedAt: null }, trials: [] };
const trials: TrialRecord[] = doc.trials;

function setup(over: Partial<UploaderOptions> = {}, storage = memoryStorage(), server = fakeServer()) {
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

describe('backoffDelay', () => {
  it('doubles from the base up to the cap, with equal jitter, and honours Retry-After', () => {
    const o = { baseMs: 1000, maxMs: 30_000 };
    expect([1, 2, 3, 4, 5, 6, 7].map((f) => backoffDelay(f, () => 0, o))).toEqual([
      500, 1000, 2000, 4000, 8000, 15000, 15000,
    ]);
    expect([1, 2, 3, 6].map((f) => backoffDelay(f, () => 0.999999, o))).toEqual([1000, 2000, 4000, 30000]);
    expect(backoffDelay(1, () => 0.5, { ...o, retryAfterMs: 10_000 })).toBe(10_000);
  });
});

describe('uploader', () => {
  it('sends the session, the trials in order and the completion; nothing is left pending', async () => {
    const { up, server, storage } = setup();
    const states: number[] = [];
    up.onStateChange((s) => states.push(s.pending));
    const handle = await up.startSession(body);
    expect(handle).toEqual({ sessionId: 's1', token: 't-s1' });
    for (const t of trials.slice(0, 3)) up.enqueueTrial(t.index, t);
    await up.complete('2026-01-01T01:00:00.000Z');
    expect(up.pending()).toBe(0);
    expect(up.state()).toMatchObject({ done: true, sessionId: 's1', rejected: [], failures: 0 });
    expect(server.log).toEqual([
      'POST /api/sessions',
      'PUT /api/sessions/s1/trials/0',
      'PUT /api/sessions/s1/trials/1',
      'PUT /api/sessions/s1/trials/2',
      'POST /api/sessions/s1/complete',
    ]);
    const s = server.sessions.get('s1')!;
    expect([...s.trials.keys()]).toEqual([0, 1, 2]);
    expect(JSON.parse(s.trials.get(1)!)).toEqual(trials[1]);
    expect(s.completedAt).toBe('2026-01-01T01:00:00.000Z');
    expect(states.at(-1)).toBe(0);
    expect(Math.max(...states)).toBeGreaterThan(0);
    expect(JSON.parse(storage.getItem('emoface:upload')!)).toMatchObject({
      trials: {},
      completed: true,
      start: null,
    });
  });

  it('keeps trials while offline and retries with exponential backoff and seeded jitter', async () => {
    const { up, server, clock } = setup();
    server.faults.push('offline', 'offline', 'offline', 'offline');
    void up.startSession(body);
    up.enqueueTrial(0, trials[0]);
    up.enqueueTrial(1, trials[1]);
    await clock.advance(0);
    expect(up.pending()).toBe(3);
    expect(up.state().lastError).toBe('network: Failed to fetch');
    const waits: number[] = [];
    for (let i = 0; i < 4; i++) {
      waits.push(clock.pending().at(-1)!);
      await clock.advance(clock.pending().at(-1)!);
    }
    // Retry delays of failures 1…4: base 1 s doubling, each in [½, 1] of its step (seed 42).
    expect(waits[0]).toBeGreaterThanOrEqual(500);
    expect(waits[0]).toBeLessThanOrEqual(1000);
    expect(waits[1]).toBeGreaterThanOrEqual(1000);
    expect(waits[1]).toBeLessThanOrEqual(2000);
    expect(waits[2]).toBeGreaterThanOrEqual(2000);
    expect(waits[2]).toBeLessThanOrEqual(4000);
    const rng = createRng(42);
    expect(waits.slice(0, 3)).toEqual(
      [1, 2, 3].map((f) => backoffDelay(f, rng, { baseMs: 1000, maxMs: 30_000 })),
    );
    expect(up.pending()).toBe(0);
    expect(server.sessions.get('s1')!.trials.size).toBe(2);
  });

  it('retries 5xx and 429, waiting at least Retry-After', async () => {
    const { up, server, clock } = setup();
    server.faults.push(503, { status: 429, retryAfter: 20 });
    const p = up.startSession(body);
    await clock.advance(0);
    expect(up.state().lastError).toBe('HTTP 503');
    await clock.advance(clock.pending()[0]!);
    expect(up.state().lastError).toBe('HTTP 429');
    expect(up.state().nextRetryAt).toBeGreaterThanOrEqual(clock.now() + 20_000);
    await clock.advance(19_999);
    expect(up.pending()).toBe(1);
    await clock.advance(1);
    await expect(p).resolves.toEqual({ sessionId: 's1', token: 't-s1' });
  });

  it('a lost acknowledgement of the creation reuses the same session (Idempotency-Key)', async () => {
    const { up, server, clock } = setup();
    server.faults.push('lost-ack');
    const p = up.startSession(body);
    await clock.advance(0);
    expect(server.sessions.size).toBe(1); // created, but the answer was lost
    await clock.advance(clock.pending()[0]!);
    await expect(p).resolves.toEqual({ sessionId: 's1', token: 't-s1' });
    expect(server.sessions.size).toBe(1);
  });

  it('a lost acknowledgement of a trial is resent and stored once', async () => {
    const { up, server, clock } = setup();
    await up.startSession(body);
    server.faults.push('lost-ack');
    up.enqueueTrial(0, trials[0]);
    await clock.advance(0);
    expect(up.pending()).toBe(1);
    await clock.advance(clock.pending()[0]!);
    expect(up.pending()).toBe(0);
    expect(server.log.filter((l) => l.includes('trials/0'))).toHaveLength(2);
    expect(server.sessions.get('s1')!.trials.size).toBe(1);
  });

  it('a request that hangs is aborted after requestTimeoutMs and retried', async () => {
    const { up, server, clock } = setup({ requestTimeoutMs: 5000 });
    server.faults.push('hang');
    const p = up.startSession(body);
    await clock.advance(4999);
    expect(up.state().sending).toBe(true);
    await clock.advance(1);
    expect(up.state().lastError).toMatch(/^network: /);
    await clock.advance(clock.pending()[0]!);
    await expect(p).resolves.toMatchObject({ sessionId: 's1' });
  });

  it('a reload (a new uploader on the same storage) resumes the same session and sends what was left', async () => {
    const storage = memoryStorage();
    const server = fakeServer();
    const first = setup({}, storage, server);
    await first.up.startSession(body);
    server.faults.push('offline', 'offline', 'offline');
    for (const t of trials.slice(0, 3)) first.up.enqueueTrial(t.index, t);
    await first.clock.advance(0);
    expect(first.up.pending()).toBe(3);
    first.up.dispose(); // the tab is closed
    server.faults.length = 0; // back online

    const second = setup({}, storage, server);
    expect(second.up.pending()).toBe(3);
    await second.clock.advance(0); // autoStart
    expect(second.up.pending()).toBe(0);
    await expect(second.up.startSession({ other: 'body' })).resolves.toEqual({
      sessionId: 's1',
      token: 't-s1',
    });
    expect(server.sessions.size).toBe(1);
    expect([...server.sessions.get('s1')!.trials.keys()]).toEqual([0, 1, 2]);
  });

  it('a reload before the creation was acknowledged resends it with the same key and body', async () => {
    const storage = memoryStorage();
    const server = fakeServer();
    server.faults.push('lost-ack');
    const first = setup({}, storage, server);
    void first.up.startSession(body);
    first.up.enqueueTrial(0, trials[0]);
    await first.clock.advance(0);
    first.up.dispose();
    const second = setup({}, storage, server);
    await expect(second.up.startSession({ ignored: true })).resolves.toEqual({
      sessionId: 's1',
      token: 't-s1',
    });
    await second.up.flush();
    expect(server.sessions.size).toBe(1);
    expect(server.sessions.get('s1')!.trials.size).toBe(1);
  });

  it('a refused trial is kept aside, the rest still goes through, and flush rejects naming it', async () => {
    const { up, server, clock } = setup();
    await up.startSession(body);
    server.faults.push({ status: 400, message: 'trial: /naturalness must be integer' });
    for (const t of trials.slice(0, 3)) up.enqueueTrial(t.index, t);
    const flushed = expect(up.flush()).rejects.toThrow(UploadError);
    await clock.advance(0);
    await flushed;
    await expect(up.flush()).rejects.toThrow(/trial 0: 400 trial: \/naturalness must be integer/);
    expect(up.state().rejected).toEqual([
      {
        what: 'trial',
        index: 0,
        status: 400,
        message: 'trial: /naturalness must be integer',
        body: trials[0],
      },
    ]);
    expect([...server.sessions.get('s1')!.trials.keys()]).toEqual([1, 2]);
    expect(up.pending()).toBe(0);
  });

  it('a refused creation rejects startSession and flush and is not retried', async () => {
    const { up, server, clock } = setup();
    server.faults.push({ status: 400, message: 'session: /protocol is required' });
    const p = up.startSession({});
    up.enqueueTrial(0, trials[0]);
    await expect(p).rejects.toThrow(/session: 400 session: \/protocol is required/);
    await expect(up.flush()).rejects.toThrow(UploadError);
    await clock.advance(120_000);
    expect(server.log).toEqual(['POST /api/sessions [400]']);
    expect(up.pending()).toBe(2); // still in storage, nothing lost
  });

  it('checks what it is given', async () => {
    const { up } = setup();
    expect(() => up.enqueueTrial(0, trials[0])).toThrow(/startSession first/);
    void up.startSession(body);
    up.enqueueTrial(0, trials[0]);
    up.enqueueTrial(0, JSON.parse(JSON.stringify(trials[0])) as TrialRecord);
    expect(() => up.enqueueTrial(0, { ...trials[0]!, naturalness: 99 })).toThrow(
      /already queued with a different body/,
    );
    expect(() => up.enqueueTrial(-1, trials[0])).toThrow(/not an integer/);
    expect(up.pending()).toBe(2);
  });

  it('throws when storage refuses the trial (e.g. quota), so the study can tell the participant', async () => {
    const storage = memoryStorage();
    const { up } = setup({}, storage);
    void up.startSession(body);
    storage.setItem = () => {
      throw new Error('QuotaExceededError');
    };
    expect(() => up.enqueueTrial(0, trials[0])).toThrow('QuotaExceededError');
  });

  it('retryNow skips the backoff wait', async () => {
    const { up, server, clock } = setup();
    server.faults.push('offline');
    const p = up.startSession(body);
    await clock.advance(0);
    expect(up.state().nextRetryAt).not.toBeNull();
    up.retryNow();
    await expect(p).resolves.toMatchObject({ sessionId: 's1' });
    expect(clock.now()).toBe(0);
  });
});

describe('createResultsSink (the study runner’s ResultsSink)', () => {
  it('queues per participant, never blocks on the network, and completes', async () => {
    const server = fakeServer();
    const storage = memoryStorage();
    const clock = fakeClock();
    const sink = createResultsSink({
      baseUrl: 'https://results.example',
      storage,
      fetch: server.fetch,
      now: clock.now,
      random: createRng(1),
      setTimeout: clock.setTimeout,
      clearTimeout: clock.clearTimeout,
    });
    let d = createResults({
      protocol: DEFAULT_PROTOCOL,
      participant: { id: 'sink-1' },
      sessionId: 'c-1',
      startedAt: '2026-01-01T00:00:00.000Z',
    });
    server.faults.push('offline');
    sink.startSession(d);
    for (const t of trials.slice(0, 2)) {
      d = { ...d, trials: [...d.trials, t] };
      sink.enqueueTrial(d, t);
    }
    expect(storage.getItem('emoface:upload:broekens2010:sink-1')).not.toBeNull();
    await clock.advance(60_000);
    d = { ...d, session: { ...d.session, completedAt: '2026-01-01T00:10:00.000Z' } };
    await sink.complete(d);
    await sink.flush();
    const s = server.sessions.get('s1')!;
    expect(JSON.parse(s.body)).toMatchObject({
      participant: { id: 'sink-1' },
      trials: [],
      session: { completedAt: null },
    });
    expect(s.trials.size).toBe(2);
    expect(s.completedAt).toBe('2026-01-01T00:10:00.000Z');
  });

  it('recovers a session whose queue was lost from storage: creates it and sends every trial so far', async () => {
    const server = fakeServer();
    const sink = createResultsSink({
      baseUrl: 'https://results.example',
      storage: memoryStorage(),
      fetch: server.fetch,
    });
    const partial = { ...doc, session: { ...doc.session, completedAt: null }, trials: trials.slice(0, 5) };
    sink.enqueueTrial(partial, trials[4]!);
    await sink.flush();
    expect(server.sessions.get('s1')!.trials.size).toBe(5);
  });

  it('retries at once when the window reports it is online again', async () => {
    const server = fakeServer();
    const clock = fakeClock();
    const events = new EventTarget();
    const sink = createResultsSink({
      baseUrl: 'https://results.example',
      storage: memoryStorage(),
      fetch: server.fetch,
      now: clock.now,
      random: createRng(5),
      setTimeout: clock.setTimeout,
      clearTimeout: clock.clearTimeout,
      events,
    });
    server.faults.push('offline');
    const d = { ...doc, session: { ...doc.session, completedAt: null }, trials: trials.slice(0, 1) };
    sink.startSession(d);
    sink.enqueueTrial(d, trials[0]!);
    await clock.advance(0);
    expect(server.sessions.size).toBe(0);
    events.dispatchEvent(new Event('online'));
    await settle();
    expect(server.sessions.size).toBe(1);
    expect(clock.now()).toBe(0);
  });

  it('queues trials rated on a page that had no sink (the server did not answer when it loaded)', async () => {
    const server = fakeServer();
    const storage = memoryStorage();
    const options = { baseUrl: 'https://results.example', storage, fetch: server.fetch, events: null };
    let d = { ...doc, session: { ...doc.session, completedAt: null }, trials: trials.slice(0, 1) };
    createResultsSink(options).startSession({ ...d, trials: [] });
    const first = createResultsSink(options);
    first.enqueueTrial(d, trials[0]!);
    await first.flush();
    // Trials 1 and 2 were rated on a page without a sink; the next page's sink sends them with trial 3.
    d = { ...d, trials: trials.slice(0, 4) };
    const next = createResultsSink(options);
    next.enqueueTrial(d, trials[3]!);
    await next.flush();
    expect([...server.sessions.get('s1')!.trials.keys()].sort()).toEqual([0, 1, 2, 3]);
    expect(server.log.filter((l) => l.includes('/trials/0'))).toHaveLength(1);
    await next.complete({ ...d, session: { ...d.session, completedAt: '2026-01-01T00:20:00.000Z' } });
    expect(next.uploaderFor(d).state()).toMatchObject({ done: true, completing: true, pending: 0 });
  });
});
