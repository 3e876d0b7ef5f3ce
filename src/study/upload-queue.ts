/**
 * The upload queue of one participant session; import it from upload.ts, which re-exports it.
 *
 * The study's queue of requests to the results server (src/server, docs/server.md). Browser code without
 * three or the DOM: every unsent request — the session's creation, each trial, the completion — is
 * kept in storage (localStorage) until the server acknowledges it, so a dropped connection, a
 * server restart or a reload loses nothing. Requests go one at a time, in order, and are retried
 * with exponential backoff and jitter; the server makes every one of them idempotent.
 *
 * This file is the queue itself (ordering, retries, waiters, listeners); what is queued is the outbox
 * (upload-outbox.ts), how a request is sent and its answer read is upload-transport.ts, and when a
 * failed one is retried is upload-backoff.ts.
 *
 * ```ts
 * const up = createUploader({ baseUrl: '', storage: localStorage });
 * window.addEventListener('online', () => up.retryNow());
 * void up.startSession(doc);                  // no need to await: trials queue behind it
 * up.enqueueTrial(trial.index, trial);        // after saving locally, for every rated trial
 * await up.complete(doc.session.completedAt); // resolves once everything is on the server
 * ```
 */
import type { KeyValueStorage } from './storage.js';
import { backoffDelay } from './upload-backoff.js';
import {
  acknowledge,
  creationRefused,
  loadOutbox,
  nextItem,
  pendingCount,
  queueCompletion,
  queueCreation,
  queueTrial,
  queueUpdate,
  refuse,
  saveOutbox,
  type Outbox,
  type Rejection,
  type SessionHandle,
} from './upload-outbox.js';
import { createTransport } from './upload-transport.js';

export type { Rejection, SessionHandle } from './upload-outbox.js';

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

/** Snapshot passed to {@link Uploader.onStateChange} listeners. */
export interface UploadState {
  /** Requests not yet acknowledged (session creation, its update, trials, completion). */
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
   * Queues a new version of the session document (without trials) that fills in what was learnt
   * after the start (participant answers, environment); sent after the creation, before the trials.
   * A later call replaces a queued one. Needs {@link startSession} first.
   */
  updateSession(body: unknown): void;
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

function defaultKey(): string {
  const bytes = new Uint8Array(16);
  globalThis.crypto.getRandomValues(bytes);
  return Array.from(bytes, (b) => b.toString(16).padStart(2, '0')).join('');
}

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
  const send = createTransport(o);
  let s: Outbox = loadOutbox(o.storage, o.key);
  let sending = false;
  let failures = 0;
  let lastError: string | null = null;
  let timer: unknown = null;
  let nextRetryAt: number | null = null;
  let disposed = false;
  const listeners = new Set<(st: UploadState) => void>();
  const flushWaiters: { resolve: () => void; reject: (e: unknown) => void }[] = [];
  const sessionWaiters: { resolve: (h: SessionHandle) => void; reject: (e: unknown) => void }[] = [];

  const pending = () => pendingCount(s);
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
  const persist = () => saveOutbox(o.storage, o.key, s);
  const persistQuietly = () => {
    try {
      persist();
    } catch (err) {
      lastError = `storage: ${(err as Error).message}`; // resent after a reload; the server ignores duplicates
    }
  };

  function settleWaiters(): void {
    if (s.session) for (const w of sessionWaiters.splice(0)) w.resolve(s.session);
    const sessionRefused = s.start !== null && creationRefused(s);
    if (sessionRefused) for (const w of sessionWaiters.splice(0)) w.reject(new UploadError(s.rejected));
    // Flushes settle once nothing more can be sent: resolved when all went through, else rejected.
    if (pending() === 0 || sessionRefused) {
      for (const w of flushWaiters.splice(0)) {
        if (s.rejected.length > 0) w.reject(new UploadError(s.rejected));
        else w.resolve();
      }
    }
  }

  /** Waits out the backoff after a failed attempt, then sends again. */
  function scheduleRetry(retryAfterMs: number | undefined): void {
    const delay = backoffDelay(failures, o.random, {
      baseMs: o.baseDelayMs,
      maxMs: o.maxDelayMs,
      ...(retryAfterMs ? { retryAfterMs } : {}),
    });
    nextRetryAt = o.now() + delay;
    timer = o.setTimeout(() => {
      timer = null;
      void pump();
    }, delay);
  }

  /** Sends the outbox in order, one request at a time, until it is empty or a request fails. */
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
      for (let item = nextItem(s); item && !disposed; item = nextItem(s)) {
        if (item.what === 'session' && creationRefused(s)) break; // refused for good
        const outcome = await send(s, item);
        if (disposed) return;
        const after =
          outcome.kind === 'ok'
            ? acknowledge(s, item, outcome.json)
            : outcome.kind === 'refused'
              ? refuse(s, item, outcome.status, outcome.message)
              : null;
        if (!after) {
          failures++;
          lastError = outcome.kind === 'retry' ? outcome.error : 'the server sent no session id and token';
          scheduleRetry(outcome.kind === 'retry' ? outcome.retryAfterMs : undefined);
          return;
        }
        s = after;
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
        s = queueCreation(s, body, o.newKey());
        persist();
        emit();
      }
      const p = new Promise<SessionHandle>((resolve, reject) => sessionWaiters.push({ resolve, reject }));
      settleWaiters();
      kick();
      return p;
    },
    updateSession(body) {
      s = queueUpdate(s, body);
      persist();
      emit();
      kick();
    },
    enqueueTrial(index, trial) {
      const next = queueTrial(s, index, trial);
      if (next === s) return; // this very trial is queued already
      s = next;
      persist();
      emit();
      kick();
    },
    complete(completedAt) {
      if (!s.start && !s.session) return Promise.reject(new Error('complete: call startSession first'));
      if (!s.complete && !s.completed) {
        s = queueCompletion(s, completedAt ?? new Date(o.now()).toISOString());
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
