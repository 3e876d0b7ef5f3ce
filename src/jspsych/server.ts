/**
 * Sending `emoface-trial` data to the emoface results server (src/server, docs/server.md) with the
 * study runner's own upload path: the session is the runner's results document (`createResults`,
 * same protocol, participant and seed as the timeline), each trial's jsPsych data becomes the
 * runner's trial record (`trialRecord`), and the study's results sink (`createResultsSink`: a
 * persisted outbox, one request at a time, backoff and retry, "online" retries) uploads them.
 */
import type { ResultsSinkOptions } from '../study/upload.js';
import { createResultsSink } from '../study/upload.js';
import {
  createResults,
  planTrials,
  trialRecord,
  type ResultsDocument,
  type ShowRecord,
  type TrialPlan,
  type TrialRecord,
} from '../study/session.js';
import type { Heads } from '../study/head-sample.js';
import type { Protocol } from '../study/protocol.js';
import type { KeyValueStorage } from '../study/storage.js';

/** Where and how to upload: the `server` option of `protocolTimeline`. */
export interface EmofaceServerOptions {
  /** Origin (and path prefix) of the results server, e.g. "https://study.example"; "" for the page's own. */
  readonly url: string;
  /** Where unsent requests are kept until acknowledged; default window.localStorage. */
  readonly storage?: KeyValueStorage;
  /** fetch; default globalThis.fetch. */
  readonly fetch?: typeof fetch;
  /** Whether the session is a pilot (the server refuses pilots: nothing is sent). Default false. */
  readonly pilot?: boolean;
}

/** The fields of an `emoface-trial` row that the upload reads (the plugin's data plus the timeline's `emoface_index`). */
export interface EmofaceTrialRow {
  readonly emoface_index: number;
  readonly ratings: Readonly<Record<string, number>>;
  readonly naturalness: number;
  readonly shows: readonly ShowRecord[];
  readonly response_time_ms: number;
  readonly expression: string;
  readonly condition_id: number | null;
  readonly practice: boolean;
}

/** The upload of one jsPsych run: what `protocolTimeline({ server })` returns as `server`. */
export interface EmofaceServerBridge {
  /** The session's results document as uploaded (trials so far included). */
  readonly document: () => ResultsDocument;
  /** Queues the session's creation (call it at consent, so dropouts count); later calls do nothing. */
  start(): void;
  /**
   * Queues a finished `emoface-trial`'s data as the runner's trial record; returns that record. Throws
   * if the row is not the planned trial at its index; a queueing failure is kept for `complete()`.
   */
  record(row: EmofaceTrialRow): TrialRecord;
  /**
   * Queues the completion; resolves once the server has acknowledged everything. Rejects with the
   * server's `UploadError` if it refused a request for good, or with an error naming what could not be
   * queued (e.g. this participant's earlier session in the same browser is already completed).
   */
  complete(): Promise<void>;
  /** Reports pending requests and the last transient error until unsubscribed. */
  watch(cb: (pending: number, lastError: string | null) => void): () => void;
}

/** Options of {@link createServerBridge}. */
export interface ServerBridgeOptions extends EmofaceServerOptions {
  readonly protocol: Protocol;
  readonly participantId: string;
  readonly seed?: number;
  /** The head catalogue, when a protocol head samples it (see `protocolTimeline`'s `catalogue`). */
  readonly catalogue?: Heads;
  /** The catalogue's URL, which its head files are relative to. Default heads/heads.json. */
  readonly catalogueUrl?: string;
  /** The session id (default crypto.randomUUID()) and the clock (default Date.now), for tests. */
  readonly sessionId?: string;
  readonly now?: () => number;
}

/**
 * The study runner's session and upload queue for a jsPsych run. Trials may arrive in any order
 * and be a subset of the plan (e.g. the first six); each is checked against the plan at its
 * `emoface_index`, and a row that does not match throws, naming the index and what differs.
 */
export function createServerBridge(o: ServerBridgeOptions): EmofaceServerBridge {
  const now = o.now ?? Date.now;
  const iso = () => new Date(now()).toISOString();
  const env =
    typeof window === 'undefined' || typeof window.innerWidth !== 'number'
      ? {}
      : {
          environment: {
            userAgent: navigator.userAgent,
            viewport: { width: window.innerWidth, height: window.innerHeight },
            devicePixelRatio: window.devicePixelRatio,
          },
        };
  let doc = createResults({
    protocol: o.protocol,
    participant: { id: o.participantId },
    sessionId: o.sessionId ?? crypto.randomUUID(),
    startedAt: iso(),
    ...(o.seed !== undefined ? { seed: o.seed } : {}),
    ...(o.catalogue ? { catalogue: o.catalogue } : {}),
    ...(o.catalogueUrl ? { catalogueUrl: o.catalogueUrl } : {}),
    ...(o.pilot ? { pilot: true } : {}),
    ...env,
  });
  const plans: TrialPlan[] = planTrials(doc);
  const sinkOptions: ResultsSinkOptions = {
    baseUrl: o.url,
    storage: o.storage ?? window.localStorage,
    ...(o.fetch ? { fetch: o.fetch } : {}),
  };
  const sink = o.pilot ? null : createResultsSink(sinkOptions);
  let started = false;
  /** Queueing errors (e.g. this participant's earlier session in storage is already completed): kept, never thrown into jsPsych. */
  const failed: string[] = [];
  const guard = (what: string, fn: () => void) => {
    try {
      fn();
    } catch (e) {
      failed.push(`${what}: ${(e as Error).message}`);
    }
  };
  const start = () => {
    if (started) return;
    started = true;
    guard('session', () => sink?.startSession(doc));
  };
  return {
    document: () => doc,
    start,
    record(row) {
      const i = row.emoface_index;
      const plan = plans[i];
      if (!plan)
        throw new Error(
          `emoface server: emoface_index is ${JSON.stringify(i)}; allowed: 0…${plans.length - 1} (the protocol's planned trials)`,
        );
      if (
        plan.expression !== row.expression ||
        plan.conditionId !== row.condition_id ||
        plan.practice !== row.practice
      )
        throw new Error(
          `emoface server: trial ${i} is ${row.condition_id}/${row.expression}${row.practice ? ' (practice)' : ''}; the plan has ${plan.conditionId}/${plan.expression}${plan.practice ? ' (practice)' : ''}`,
        );
      const record = trialRecord(
        doc,
        plan,
        {
          values: { ...row.ratings, naturalness: row.naturalness },
          shows: row.shows,
          responseTimeMs: row.response_time_ms,
        },
        iso(),
      );
      const existing = doc.trials.find((t) => t.index === i);
      if (existing) throw new Error(`emoface server: trial ${i} is already recorded`);
      start();
      doc = { ...doc, trials: [...doc.trials, record] };
      guard(`trial ${i}`, () => sink?.enqueueTrial(doc, record));
      return record;
    },
    async complete() {
      start();
      doc = { ...doc, session: { ...doc.session, completedAt: iso() } };
      if (!sink) return;
      await sink.complete(doc);
      await sink.flush();
      if (failed.length)
        throw new Error(
          `emoface server: ${failed.length} request(s) could not be queued: ${failed.join('; ')}`,
        );
    },
    watch(cb) {
      return sink ? sink.watch(doc, cb) : () => undefined;
    },
  };
}
