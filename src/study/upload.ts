/**
 * Uploading study results to the results server (src/server, docs/server.md): the upload queue
 * ({@link createUploader}, in upload-queue.ts and the upload-*.ts modules it is built from) and the study runner's results sink on top of it
 * ({@link createResultsSink}). Browser code without three or the DOM.
 */
import { createUploader, type Uploader, type UploaderOptions } from './upload-queue.js';
import type { ResultsDocument, TrialRecord } from './session.js';

export { backoffDelay } from './upload-backoff.js';
export type { Rejection, SessionHandle } from './upload-outbox.js';
export {
  createUploader,
  UploadError,
  type Uploader,
  type UploaderOptions,
  type UploadState,
} from './upload-queue.js';

/** Options of {@link createResultsSink}: those of the uploader, less the storage key (one per participant session). */
export type ResultsSinkOptions = Omit<UploaderOptions, 'key'> & {
  /** Where to listen for the "online" event, to retry at once when the connection returns; default globalThis when it is an EventTarget (the window), null for none. */
  readonly events?: Pick<EventTarget, 'addEventListener'> | null;
};

/**
 * The study runner's results sink (src/study/app.ts `ResultsSink`) on top of uploaders: one queue per
 * protocol and participant, stored under "emoface:upload:<protocol id>:<participant id>". Nothing
 * waits on the network: every call queues (persisted) and returns; `complete` and `flush` resolve
 * once the server has everything. The session is created on the server at {@link startSession}
 * (the runner calls it at consent, so a participant who quits early is counted); what the runner
 * learns later — the participant's answers, `session.webglRenderer` — follows as an update.
 */
export function createResultsSink(options: ResultsSinkOptions) {
  const uploaders = new Map<string, Uploader>();
  const g = globalThis as Partial<Pick<EventTarget, 'addEventListener'>>;
  const events =
    options.events !== undefined
      ? options.events
      : typeof g.addEventListener === 'function'
        ? (g as EventTarget)
        : null;
  events?.addEventListener('online', () => uploaders.forEach((u) => u.retryNow()));
  const of = (doc: ResultsDocument): Uploader => {
    const key = `emoface:upload:${doc.protocol.id}:${doc.participant.id}`;
    let up = uploaders.get(key);
    if (!up) uploaders.set(key, (up = createUploader({ ...options, key })));
    return up;
  };
  let last: Uploader | null = null;
  /**
   * The document's uploader with everything of the document queued: the session (also when storage
   * lost it) and every trial not queued before — e.g. rated on a page that had no sink because the
   * server did not answer when it loaded.
   */
  const body = (doc: ResultsDocument) => ({
    ...doc,
    session: { ...doc.session, completedAt: null },
    trials: [],
  });
  const ensure = (doc: ResultsDocument): Uploader => {
    const up = of(doc);
    last = up;
    if (!up.started()) up.startSession(body(doc)).catch(() => undefined);
    if (up.state().completing) return up;
    for (const t of doc.trials) if (!up.queued(t.index)) up.enqueueTrial(t.index, t);
    return up;
  };
  return {
    /** The uploader of a document's session (e.g. to show its state). */
    uploaderFor: of,
    /** Queues the session's creation now (it is in storage when this returns). */
    startSession(doc: ResultsDocument): void {
      ensure(doc);
    },
    /** Queues the document's new version: the participant's answers, the environment (see above). */
    updateSession(doc: ResultsDocument): void {
      const up = ensure(doc);
      if (!up.state().completing) up.updateSession(body(doc));
    },
    /** Queues a rated trial (it is in storage when this returns). */
    enqueueTrial(doc: ResultsDocument, trial: TrialRecord): void {
      ensure(doc).enqueueTrial(trial.index, trial);
    },
    /** Queues the completion; resolves once the server has everything. */
    async complete(doc: ResultsDocument): Promise<void> {
      await ensure(doc).complete(doc.session.completedAt ?? undefined);
    },
    /** Reports a document's upload progress (pending requests, last transient error) until unsubscribed. */
    watch(doc: ResultsDocument, cb: (pending: number, lastError: string | null) => void): () => void {
      const up = of(doc);
      return up.onStateChange((st) => cb(st.pending, st.lastError));
    },
    /** Resolves once the last-used session's queue is empty. */
    flush(): Promise<void> {
      return last ? last.flush() : Promise.resolve();
    },
  };
}
