/**
 * The outbox of an upload queue: every request not yet acknowledged by the results server — the
 * session's creation, each trial, the completion — as one JSON document kept in storage, with the
 * requests refused for good. Pure state transitions; upload-queue.ts persists and sends them.
 */
import { canonicalJson } from './canonical.js';
import type { KeyValueStorage } from './storage.js';

/** What the server returns when a session is created. */
export interface SessionHandle {
  /** The server's session id. */
  readonly sessionId: string;
  /** The secret write token of that session. */
  readonly token: string;
}

/** A request the server refused for good (a 4xx other than 408/425/429). It is not retried. */
export interface Rejection {
  readonly what: 'session' | 'update' | 'trial' | 'complete';
  /** Trial index, for what = "trial". */
  readonly index?: number;
  readonly status: number;
  /** The server's error message (naming the bad field). */
  readonly message: string;
  /** The refused body, kept so nothing is lost (e.g. for a download). */
  readonly body: unknown;
}

/** The outbox as stored (JSON) under the queue's key. */
export interface Outbox {
  v: 1;
  /** The session's creation, until acknowledged: its body and Idempotency-Key. */
  start: { body: unknown; key: string } | null;
  /** The server's handle of the session, once created. */
  session: SessionHandle | null;
  /** The latest session document to replace the created one (participant answers, environment), until acknowledged. */
  update: { body: unknown } | null;
  /** Unsent trials by index. */
  trials: Record<string, unknown>;
  /** Every trial index ever queued, ascending. */
  seen: number[];
  /** The completion, until acknowledged or refused. */
  complete: { completedAt: string } | null;
  /** The server acknowledged the completion. */
  completed: boolean;
  rejected: Rejection[];
}

/** One request of the outbox: the creation, trial `index`, or the completion. */
export interface OutboxItem {
  readonly what: Rejection['what'];
  /** Trial index, for what = "trial". */
  readonly index?: number;
}

const EMPTY: Outbox = {
  v: 1,
  start: null,
  session: null,
  update: null,
  trials: {},
  seen: [],
  complete: null,
  completed: false,
  rejected: [],
};

/** The outbox stored under `key`, or an empty one. Corrupt JSON throws. */
export function loadOutbox(storage: KeyValueStorage, key: string): Outbox {
  const raw = storage.getItem(key);
  return raw === null ? structuredClone(EMPTY) : { ...EMPTY, ...(JSON.parse(raw) as Outbox) };
}

/** Stores the outbox under `key`; a full storage throws. */
export function saveOutbox(storage: KeyValueStorage, key: string, s: Outbox): void {
  storage.setItem(key, JSON.stringify(s));
}

/** Number of requests not yet acknowledged (creation + trials + completion). */
export function pendingCount(s: Outbox): number {
  return (
    (s.start ? 1 : 0) +
    (s.update ? 1 : 0) +
    Object.keys(s.trials).length +
    (s.complete && !s.completed ? 1 : 0)
  );
}

/** Whether the server refused the session's creation (then nothing else can be sent). */
export function creationRefused(s: Outbox): boolean {
  return s.rejected.some((r) => r.what === 'session');
}

/** The next request to send, in order: creation, its update, trials by index, completion; null when none can go. */
export function nextItem(s: Outbox): OutboxItem | null {
  if (s.start) return { what: 'session' };
  if (!s.session) return null;
  if (s.update) return { what: 'update' };
  const indices = Object.keys(s.trials)
    .map(Number)
    .sort((a, b) => a - b);
  if (indices.length > 0) return { what: 'trial', index: indices[0]! };
  if (s.complete && !s.completed) return { what: 'complete' };
  return null;
}

/** The body of a queued request. */
export function itemBody(s: Outbox, item: OutboxItem): unknown {
  return item.what === 'session'
    ? s.start!.body
    : item.what === 'update'
      ? s.update!.body
      : item.what === 'trial'
        ? s.trials[String(item.index)]
        : s.complete;
}

/**
 * The outbox once the server acknowledged `item` with `json`, or null when the answer to a
 * creation lacks the session id and token (then it is retried).
 */
export function acknowledge(s: Outbox, item: OutboxItem, json: unknown): Outbox | null {
  if (item.what === 'session') {
    const h = json as Partial<SessionHandle> | null;
    if (typeof h?.sessionId !== 'string' || typeof h.token !== 'string') return null;
    return { ...s, start: null, session: { sessionId: h.sessionId, token: h.token } };
  }
  if (item.what === 'update') return { ...s, update: null };
  if (item.what === 'trial') return withoutTrial(s, item.index!);
  return { ...s, completed: true };
}

/**
 * The outbox once the server refused `item` for good: the request moves to `rejected` with its body.
 * A refused creation stays queued (nothing else can be sent without a session) but is not retried.
 */
export function refuse(s: Outbox, item: OutboxItem, status: number, message: string): Outbox {
  const r: Rejection = {
    what: item.what,
    ...(item.index !== undefined ? { index: item.index } : {}),
    status,
    message,
    body: itemBody(s, item),
  };
  const rest =
    item.what === 'trial'
      ? withoutTrial(s, item.index!)
      : item.what === 'complete'
        ? { ...s, complete: null }
        : item.what === 'update'
          ? { ...s, update: null }
          : s;
  return { ...rest, rejected: [...rest.rejected, r] };
}

function withoutTrial(s: Outbox, index: number): Outbox {
  const trials = { ...s.trials };
  delete trials[String(index)];
  return { ...s, trials };
}

/** The outbox with the session's creation queued (body and a new Idempotency-Key). */
export function queueCreation(s: Outbox, body: unknown, key: string): Outbox {
  return { ...s, start: { body, key } };
}

/** The outbox with the session document's update queued; a later update replaces a queued one. */
export function queueUpdate(s: Outbox, body: unknown): Outbox {
  if (!s.start && !s.session) throw new Error('updateSession: call startSession first');
  return { ...s, update: { body } };
}

/**
 * The outbox with trial `index` queued, or the same outbox when that very body is queued already.
 * @throws Error when the index is not an integer ≥ 0, no session was started, the session is
 * completed, or the index is queued with a different body.
 */
export function queueTrial(s: Outbox, index: number, trial: unknown): Outbox {
  if (!Number.isInteger(index) || index < 0)
    throw new Error(`enqueueTrial: index ${index} is not an integer ≥ 0`);
  if (!s.start && !s.session) throw new Error('enqueueTrial: call startSession first');
  if (s.completed || s.complete)
    throw new Error(`enqueueTrial: the session is already completed (trial ${index})`);
  const queued = s.trials[String(index)];
  if (queued !== undefined) {
    if (canonicalJson(queued) === canonicalJson(trial)) return s;
    throw new Error(`enqueueTrial: trial ${index} is already queued with a different body`);
  }
  const seen = s.seen.includes(index) ? s.seen : [...s.seen, index].sort((a, b) => a - b);
  return { ...s, trials: { ...s.trials, [String(index)]: trial }, seen };
}

/** The outbox with the completion queued (`completedAt`: ISO time). */
export function queueCompletion(s: Outbox, completedAt: string): Outbox {
  return { ...s, complete: { completedAt } };
}
