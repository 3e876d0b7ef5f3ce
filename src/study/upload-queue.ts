/**
 * The upload queue of one participant session; import it from upload.ts, which re-exports it.
 *
 * The study's queue of requests to the results server (src/server, docs/server.md). Browser code without
 * three or the DOM: every unsent request — the session's creation, each trial, the completion — is
 * kept in storage (localStorage) until the server acknowledges it, so a dropped connection, a
 * server restart or a reload loses nothing. Requests go one at a time, in order, and are retried
 * with exponential backoff and jitter; the server makes every one of them idempotent.
 *
 * ```ts
 * const up = createUploader({ baseUrl: '', storage: localStorage });
 * window.addEventListener('online', () => up.retryNow());
 * void up.startSession(doc);                  // no need to await: trials queue behind it
 * up.enqueueTrial(trial.index, trial);        // after saving locally, for every rated trial
 * await up.complete(doc.session.completedAt); // resolves once everything is on the server
 * ```
 */
import { canonicalJson } from '../server/canonical.js';
import type { KeyValueStorage } from './storage.js';

/** Options of {@link createUploader}. Everything with a side effect can be injected for tests. */
export interface UploaderOptions {
  /** Origin (and path prefix) of the results server, e.g. "https://study.example"; "" for the page's own. */
  readonly baseUrl: string;
  /** Where unsent requests are kept (localStorage, or memoryStorage() in tests). */
  readonly storage: KeyValueStorage;
  /** Storage key of this queue. Default "emoface:upload"; use one per participant session. */
  readonly key?: string;
  /** fetch; default globalThis.fetch. */
  readonly fetch?: typeof fetch;
  /** Clock in milliseconds; default Date.now. Used for nextRetryAt and a default completedAt. */
  readonly now?: () => number;
  /** Uniform [0, 1) generator for the backoff jitter; default Math.random (seed it in tests). */
  readonly random?: () => number;
  /** Timer functions; default the global ones. */
  readonly setTimeout?: (fn: () => void, ms: number) => unknown;
  readonly clearTimeout?: (handle: unknown) => void;
  /** A new secret Idempotency-Key for a session's creation; default 128 random bits (crypto.getRandomValues). */
  readonly newKey?: () => string;
  /** Backoff of the first retry in ms (default 1000); it doubles per failure up to {@link maxDelayMs}. */
  readonly baseDelayMs?: number;
  /** Longest wait between retries in ms. Default 30 000. */
  readonly maxDelayMs?: number;
  /** A request without an answer after this many ms is aborted and retried. Default 20 000. */
  readonly requestTimeoutMs?: number;
  /** Resume sending what a previous page left in storage as soon as the uploader is created. Default true. */
  readonly autoStart?: boolean;
}

/** What the server returns when a session is created. */
export interface SessionHandle {
  /** The server's session id. */
  readonly sessionId: string;
  /** The secret write token of that session. */
  readonly token: string;
}

/** A request the server refused for good (a 4xx other than 408/425/429). It is not retried. */
export interface Rejection {
  readonly what: 'session' | 'trial' | 'complete';
  /** Trial index, for what = "trial". */
  readonly index?: number;
  readonly status: number;
  /** The server's error message (naming the bad field). */
  readonly message: string;
  /** The refused body, kept so nothing is lost (e.g. for a download). */
  readonly body: unknown;
}

/** Snapshot passed to {@link Uploader.onStateChange} listeners. */
export interface UploadState {
  /** Requests not yet acknowledged (session creation + trials + completion). */
  readonly pending: number;
  /** A request is on the wire. */
  readonly sending: boolean;
  /** The server's session id, once acknowledged. */
  readonly sessionId: string | null;
  /** Failed attempts in a row (0 after any success). */
  readonly failures: number;
  /** When the next retry is due (the `now` clock, ms), or null. */
  readonly nextRetryAt: number | null;
  /** The last transient error, e.g. "HTTP 503" or "network: Failed to fetch"; null after a success. */
  readonly lastError: string | null;
  /** Requests refused for good. */
  readonly rejected: readonly Rejection[];
  /** The completion is queued or acknowledged: no more trials can be queued. */
  readonly completing: boolean;
  /** The session is created and completed on the server and nothing is pending. */
  readonly done: boolean;
}

/** Thrown by {@link Uploader.flush} and friends when the server refused something for good. */
export class UploadError extends Error {
  constructor(readonly rejected: readonly Rejection[]) {
    super(
      `the results server refused ${rejected.length} request(s): ` +
        rejected
          .map((r) => `${r.what}${r.index !== undefined ? ` ${r.index}` : ''}: ${r.status} ${r.message}`)
          .join('; '),
    );
    this.name = 'UploadError';
  }
}

/** The upload queue of one participant session. */
export interface Uploader {
  /**
   * Queues the session's creation (body: the results document without trials, as in
   * schemas/results.schema.json) and resolves with the server's session id and write token once
   * acknowledged. Persisted: after a reload the same call (or none) resumes the same session and the
   * body given then is ignored. Rejects with {@link UploadError} if the server refuses the body.
   */
  startSession(body: unknown): Promise<SessionHandle>;
  /**
   * Queues trial `index` (a results.schema.json `$defs/trial`) and returns at once; it is in storage
   * when this returns (a full storage throws). Queuing the same trial again is a no-op; a different
   * body for a queued index throws. Needs {@link startSession} first (in this page or an earlier one).
   */
  enqueueTrial(index: number, trial: unknown): void;
  /**
   * Queues the completion (sent after every queued trial) and resolves like {@link flush}.
   * `completedAt` is an ISO time; default now.
   */
  complete(completedAt?: string): Promise<void>;
  /** Resolves when nothing is pending; rejects with {@link UploadError} when something was refused for good. Never times out. */
  flush(): Promise<void>;
  /** Number of requests not yet acknowledged. */
  pending(): number;
  /** Calls `cb` with the new state after every change; returns an unsubscribe function. */
  onStateChange(cb: (state: UploadState) => void): () => void;
  /** The current state. */
  state(): UploadState;
  /** Skips the backoff wait and sends now (call it on the window's "online" event). */
  retryNow(): void;
  /** Whether {@link startSession} was called for this queue (in this page or an earlier one). */
  started(): boolean;
  /** Whether trial `index` was ever queued here (pending or already acknowledged). */
  queued(index: number): boolean;
  /** Stops sending and timers (nothing in storage is touched). */
  dispose(): void;
}

interface Persisted {
  v: 1;
  start: { body: unknown; key: string } | null;
  session: SessionHandle | null;
  trials: Record<string, unknown>;
  /** Every trial index ever queued, ascending. */
  seen: number[];
  complete: { completedAt: string } | null;
  completed: boolean;
  rejected: Rejection[];
}

const EMPTY: Persisted = {
  v: 1,
  start: null,
  session: null,
  trials: {},
  seen: [],
  complete: null,
  completed: false,
  rejected: [],
};

/**
 * Delay before retry number `failures` (1 = first retry): `baseMs · 2^(failures−1)` capped at
 * `maxMs`, with "equal jitter" (uniform in [½, 1] of that), and never shorter than the server's
 * Retry-After.
 */
export function backoffDelay(
  failures: number,
  random: () => number,
  o: { baseMs: number; maxMs: number; retryAfterMs?: number },
): number {
  const d = Math.min(o.maxMs, o.baseMs * 2 ** Math.max(0, failures - 1));
  return Math.max(o.retryAfterMs ?? 0, Math.round(d / 2 + random() * (d / 2)));
}

function defaultKey(): string {
  const bytes = new Uint8Array(16);
  globalThis.crypto.getRandomValues(bytes);
  return Array.from(bytes, (b) => b.toString(16).padStart(2, '0')).join('');
}

type Outcome =
  | { kind: 'ok'; json: unknown }
  | { kind: 'retry'; error: string; retryAfterMs?: number }
  | { kind: 'refused'; status: number; message: string };

/** Creates the upload queue stored under `options.key` and, unless autoStart is false, resumes it. */
export function createUploader(options: UploaderOptions): Uploader {
  const o = {
    key: 'emoface:upload',
    fetch: (...a: Parameters<typeof fetch>) => globalThis.fetch(...a),
    now: () => Date.now(),
    random: Math.random,
    setTimeout: (fn: () => void, ms: number): unknown => globalThis.setTimeout(fn, ms),
    clearTimeout: (h: unknown) => globalThis.clearTimeout(h as ReturnType<typeof setTimeout>),
    newKey: defaultKey,
    baseDelayMs: 1000,
    maxDelayMs: 30_000,
    requestTimeoutMs: 20_000,
    autoStart: true,
    ...options,
  };
  const raw = o.storage.getItem(o.key);
  let s: Persisted = raw === null ? structuredClone(EMPTY) : { ...EMPTY, ...(JSON.parse(raw) as Persisted) };
  let sending = false;
  let failures = 0;
  let lastError: string | null = null;
  let timer: unknown = null;
  let nextRetryAt: number | null = null;
  let disposed = false;
  const listeners = new Set<(st: UploadState) => void>();
  const flushWaiters: { resolve: () => void; reject: (e: unknown) => void }[] = [];
  const sessionWaiters: { resolve: (h: SessionHandle) => void; reject: (e: unknown) => void }[] = [];

  const pending = () =>
    (s.start ? 1 : 0) + Object.keys(s.trials).length + (s.complete && !s.completed ? 1 : 0);
  const state = (): UploadState => ({
    pending: pending(),
    sending,
    sessionId: s.session?.sessionId ?? null,
    failures,
    nextRetryAt,
    lastError,
    rejected: s.rejected,
    completing: s.complete !== null || s.completed,
    done: s.completed && pending() === 0,
  });
  const emit = () => {
    const st = state();
    for (const cb of listeners) cb(st);
  };
  const persist = () => o.storage.setItem(o.key, JSON.stringify(s));
  const persistQuietly = () => {
    try {
      persist();
    } catch (err) {
      lastError = `storage: ${(err as Error).message}`; // resent after a reload; the server ignores duplicates
    }
  };

  async function request(
    method: string,
    path: string,
    body: unknown,
    headers: Record<string, string>,
  ): Promise<Outcome> {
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

  /** The next request to send, in order: creation, trials by index, completion. */
  function next(): { what: Rejection['what']; index?: number } | null {
    if (s.start) return { what: 'session' };
    if (!s.session) return null;
    const indices = Object.keys(s.trials)
      .map(Number)
      .sort((a, b) => a - b);
    if (indices.length > 0) return { what: 'trial', index: indices[0]! };
    if (s.complete && !s.completed) return { what: 'complete' };
    return null;
  }

  async function send(item: { what: Rejection['what']; index?: number }): Promise<Outcome> {
    const auth = { Authorization: `Bearer ${s.session?.token ?? ''}` };
    const sid = encodeURIComponent(s.session?.sessionId ?? '');
    if (item.what === 'session')
      return request('POST', '/api/sessions', s.start!.body, { 'Idempotency-Key': s.start!.key });
    if (item.what === 'trial')
      return request('PUT', `/api/sessions/${sid}/trials/${item.index!}`, s.trials[String(item.index)], auth);
    return request('POST', `/api/sessions/${sid}/complete`, s.complete, auth);
  }

  function acknowledge(item: { what: Rejection['what']; index?: number }, json: unknown): boolean {
    if (item.what === 'session') {
      const h = json as Partial<SessionHandle> | null;
      if (typeof h?.sessionId !== 'string' || typeof h.token !== 'string') return false;
      s = { ...s, start: null, session: { sessionId: h.sessionId, token: h.token } };
    } else if (item.what === 'trial') {
      const trials = { ...s.trials };
      delete trials[String(item.index)];
      s = { ...s, trials };
    } else s = { ...s, completed: true };
    return true;
  }

  function refuse(item: { what: Rejection['what']; index?: number }, status: number, message: string): void {
    const body =
      item.what === 'session'
        ? s.start!.body
        : item.what === 'trial'
          ? s.trials[String(item.index)]
          : s.complete;
    const r: Rejection = {
      what: item.what,
      ...(item.index !== undefined ? { index: item.index } : {}),
      status,
      message,
      body,
    };
    if (item.what === 'trial') {
      const trials = { ...s.trials };
      delete trials[String(item.index)];
      s = { ...s, trials };
    } else if (item.what === 'complete') s = { ...s, complete: null };
    // A refused creation stays queued (nothing else can be sent without a session) but is not retried.
    s = { ...s, rejected: [...s.rejected, r] };
  }

  function settleWaiters(): void {
    if (s.session) for (const w of sessionWaiters.splice(0)) w.resolve(s.session);
    const sessionRefused = s.start !== null && s.rejected.some((r) => r.what === 'session');
    if (sessionRefused) for (const w of sessionWaiters.splice(0)) w.reject(new UploadError(s.rejected));
    // Flushes settle once nothing more can be sent: resolved when all went through, else rejected.
    if (pending() === 0 || sessionRefused) {
      for (const w of flushWaiters.splice(0)) {
        if (s.rejected.length > 0) w.reject(new UploadError(s.rejected));
        else w.resolve();
      }
    }
  }

  async function pump(): Promise<void> {
    if (sending || disposed) return;
    if (timer !== null) {
      o.clearTimeout(timer);
      timer = null;
    }
    nextRetryAt = null;
    sending = true;
    emit();
    try {
      for (let item = next(); item && !disposed; item = next()) {
        if (item.what === 'session' && s.rejected.some((r) => r.what === 'session')) break; // refused for good
        const outcome = await send(item);
        if (disposed) return;
        if (outcome.kind === 'retry' || (outcome.kind === 'ok' && !acknowledge(item, outcome.json))) {
          failures++;
          lastError = outcome.kind === 'retry' ? outcome.error : 'the server sent no session id and token';
          const delay = backoffDelay(failures, o.random, {
            baseMs: o.baseDelayMs,
            maxMs: o.maxDelayMs,
            ...(outcome.kind === 'retry' && outcome.retryAfterMs
              ? { retryAfterMs: outcome.retryAfterMs }
              : {}),
          });
          nextRetryAt = o.now() + delay;
          timer = o.setTimeout(() => {
            timer = null;
            void pump();
          }, delay);
          return;
        }
        if (outcome.kind === 'refused') refuse(item, outcome.status, outcome.message);
        failures = 0;
        lastError = null;
        persistQuietly();
        settleWaiters();
        emit();
      }
      settleWaiters();
    } finally {
      sending = false;
      emit();
    }
  }

  const kick = () => void pump();

  if (o.autoStart && pending() > 0) o.setTimeout(kick, 0);

  function flush(): Promise<void> {
    const p = new Promise<void>((resolve, reject) => flushWaiters.push({ resolve, reject }));
    if (!sending) {
      if (timer === null) kick();
      else settleWaiters();
    }
    return p;
  }

  return {
    startSession(body) {
      if (s.session) return Promise.resolve(s.session);
      if (!s.start) {
        s = { ...s, start: { body, key: o.newKey() } };
        persist();
        emit();
      }
      const p = new Promise<SessionHandle>((resolve, reject) => sessionWaiters.push({ resolve, reject }));
      settleWaiters();
      kick();
      return p;
    },
    enqueueTrial(index, trial) {
      if (!Number.isInteger(index) || index < 0)
        throw new Error(`enqueueTrial: index ${index} is not an integer ≥ 0`);
      if (!s.start && !s.session) throw new Error('enqueueTrial: call startSession first');
      if (s.completed || s.complete)
        throw new Error(`enqueueTrial: the session is already completed (trial ${index})`);
      const queued = s.trials[String(index)];
      if (queued !== undefined) {
        if (canonicalJson(queued) === canonicalJson(trial)) return;
        throw new Error(`enqueueTrial: trial ${index} is already queued with a different body`);
      }
      const seen = s.seen.includes(index) ? s.seen : [...s.seen, index].sort((a, b) => a - b);
      s = { ...s, trials: { ...s.trials, [String(index)]: trial }, seen };
      persist();
      emit();
      kick();
    },
    complete(completedAt) {
      if (!s.start && !s.session) return Promise.reject(new Error('complete: call startSession first'));
      if (!s.complete && !s.completed) {
        s = { ...s, complete: { completedAt: completedAt ?? new Date(o.now()).toISOString() } };
        persist();
        emit();
      }
      return flush();
    },
    flush,
    pending,
    started: () => s.start !== null || s.session !== null,
    queued: (index) => s.seen.includes(index),
    onStateChange(cb) {
      listeners.add(cb);
      return () => listeners.delete(cb);
    },
    state,
    retryNow() {
      if (!sending) kick();
    },
    dispose() {
      disposed = true;
      if (timer !== null) o.clearTimeout(timer);
      timer = null;
      listeners.clear();
    },
  };
}
