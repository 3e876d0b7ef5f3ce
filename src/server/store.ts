import { createHash, randomUUID } from 'node:crypto';
import type { ResultsDocument, SessionCreateBody, TrialRecord } from '../generated/schema-types.js';
import { canonicalJson } from '../study/canonical.js';
import { checkSessionUpdate, checkTrial, plannedTrials, type SessionDoc } from './consistency.js';
import { HttpError } from './http.js';
import { QuotaExceededError, type SessionRow, type StoreBackend, type WriteTx } from './store-backend.js';

/**
 * A session-create body: a results document (schemas/results.schema.json) without trials; its
 * schema is derived from the results schema (src/server/schemas.ts). Validated before it gets here.
 */
export type { SessionCreateBody } from '../generated/schema-types.js';

/** A trial body: results.schema.json `$defs/trial`, validated before it gets here. */
export type TrialBody = TrialRecord;

/** A row of the admin session list. */
export interface SessionSummary {
  readonly sessionId: string;
  readonly protocolId: string;
  readonly participantId: string;
  /** The results document's own session id (chosen by the study client). */
  readonly clientSessionId: string;
  readonly createdAt: string;
  readonly completedAt: string | null;
  readonly trials: number;
  readonly plannedTrials: number;
}

export type { ExportSnapshot, SessionRow, StoreBackend, StoreTrialResult, WriteTx } from './store-backend.js';

/** One session of an export: its document without trials, and its trials (read lazily, in pages). */
export interface ExportSession {
  readonly sessionId: string;
  readonly head: Omit<ResultsDocument, 'trials'>;
  trials(): AsyncGenerator<TrialRecord>;
}

/** Parsed session documents kept for the trial checks (about 6 KB each: 12 MB; a study's active sessions). */
const DOC_CACHE = 2048;

/** A write's share of its batch's quota reservation (ResultsStore's #write). */
interface Reservation {
  /** Counts `bytes` more, or throws 507 when they would pass the quota. */
  take(bytes: number): void;
  /** Counts `bytes` more when they fit; whether they did. */
  hold(bytes: number): boolean;
  /** Takes back `bytes` this write counted. */
  give(bytes: number): void;
}

const sha256 = (s: string) => createHash('sha256').update(s, 'utf8').digest('hex');

/**
 * The results store: sessions and their trials, with every rule of the API (idempotent resends,
 * 409s, the consistency checks, completion, the data quota), on either {@link StoreBackend}.
 */
export class ResultsStore {
  readonly #b: StoreBackend;
  readonly #now: () => Date;
  /**
   * Parsed documents for the trial checks. They read only what a session update cannot change
   * (protocol, orders), so a document cached here stays right when another process updates it.
   */
  readonly #docs = new Map<string, SessionDoc>();
  readonly #maxBytes: number;

  /**
   * @param now server clock (default the system's)
   * @param maxBytes data quota in bytes: a write that would take the stored JSON past it is refused
   *   with 507 (default Infinity: none)
   */
  constructor(backend: StoreBackend, now: () => Date = () => new Date(), maxBytes = Infinity) {
    this.#b = backend;
    this.#now = now;
    this.#maxBytes = maxBytes;
  }

  /** The database underneath. */
  get backend(): StoreBackend {
    return this.#b;
  }

  /** Bytes of JSON stored (session documents and trials), as the data quota counts them. */
  async storedBytes(): Promise<number> {
    return this.#b.storedBytes();
  }

  /** Largest group commit so far (diagnostics for the load test). */
  get maxBatch(): number {
    return this.#b.maxBatch;
  }

  /**
   * Runs a write in a group transaction; a refused write takes its quota reservation back. `fn`
   * reserves through the {@link Reservation} it is given (jobs without a savepoint may run at once
   * in one batch, so each takes back only its own). The check here refuses the one write that does
   * not fit; where the backend checks the quota again at commit (PostgreSQL, against what every
   * process stored), a batch it refuses answers each of its writes 507, nothing of it stored.
   */
  #write<T>(fn: (tx: WriteTx, reserve: Reservation) => Promise<T>, savepoint = true): Promise<T> {
    return this.#b
      .write(async (tx) => {
        let mine = 0;
        const reserve: Reservation = {
          take: (bytes) => {
            this.#reserve(tx, bytes);
            mine += bytes;
          },
          hold: (bytes) => {
            if (!this.#fits(tx, bytes)) return false;
            tx.reservedBytes += bytes;
            mine += bytes;
            return true;
          },
          give: (bytes) => {
            tx.reservedBytes -= bytes;
            mine -= bytes;
          },
        };
        try {
          return await fn(tx, reserve);
        } catch (err) {
          tx.reservedBytes -= mine; // this write's savepoint rolls back: so does its reservation
          throw err;
        }
      }, savepoint)
      .catch((err: unknown) => {
        // The database's own count refused the batch at commit: nothing of it is stored.
        if (err instanceof QuotaExceededError) throw this.#full();
        if (!(err instanceof HttpError)) {
          // e.g. the commit failed (disk full): nothing of the batch is stored
          this.#b.afterFailure();
          this.#docs.clear();
        }
        throw err;
      });
  }

  /** Whether `bytes` more fit in the data quota. */
  #fits(tx: WriteTx, bytes: number): boolean {
    return tx.usedBytes + tx.reservedBytes + bytes <= this.#maxBytes;
  }

  /** Throws 507 when `bytes` more would pass the data quota; otherwise counts them. */
  #reserve(tx: WriteTx, bytes: number): void {
    if (!this.#fits(tx, bytes)) throw this.#full();
    tx.reservedBytes += bytes;
  }

  #full(): HttpError {
    return new HttpError(
      507,
      'quota_exceeded',
      `the server's data quota (${Math.round(this.#maxBytes / 1048576)} MiB, EMOFACE_MAX_DATA_MB) is reached; nothing of this request was stored, and data already acknowledged is kept`,
    );
  }

  /**
   * Creates a session. With an idempotency key, a replay of the same body returns the session
   * created the first time (`created: false`); the same key with a different body is a 409.
   */
  createSession(
    body: SessionCreateBody,
    idempotencyKey?: string,
  ): Promise<{ sessionId: string; created: boolean }> {
    const canonical = canonicalJson(body);
    const keyHash = idempotencyKey === undefined ? null : sha256(idempotencyKey);
    const replay = (prior: SessionRow) => {
      if (prior.create_body !== canonical)
        throw new HttpError(409, 'conflict', 'this Idempotency-Key was used with a different body', [
          { field: 'Idempotency-Key', message: 'was already used with a different body' },
        ]);
      return { sessionId: prior.id, created: false };
    };
    return this.#write(async (tx, reserve) => {
      if (keyHash !== null) {
        const prior = await tx.sessionByKey(keyHash);
        if (prior) return replay(prior);
      }
      const doc: Record<string, unknown> = { ...body };
      delete doc.trials;
      const docText = JSON.stringify(doc);
      const bytes = Buffer.byteLength(canonical) + Buffer.byteLength(docText);
      reserve.take(bytes);
      const id = randomUUID();
      const inserted = await tx.insertSession({
        id,
        idem_key_hash: keyHash,
        create_body: canonical,
        doc: docText,
        protocol_id: body.protocol.id,
        participant_id: body.participant.id,
        planned_trials: plannedTrials(body),
        created_at: this.#now().toISOString(),
        completed_at: null,
      });
      if (!inserted) {
        // another process stored this key meanwhile: the database's unique key decided
        reserve.give(bytes);
        return replay((await tx.sessionByKey(keyHash!))!);
      }
      return { sessionId: id, created: true };
    });
  }

  /** The stored session document (without trials), parsed once per session while it is recent. */
  #doc(row: SessionRow): SessionDoc {
    let doc = this.#docs.get(row.id);
    if (doc === undefined) {
      doc = JSON.parse(row.doc) as SessionDoc;
      if (this.#docs.size >= DOC_CACHE) this.#docs.delete(this.#docs.keys().next().value!);
      this.#docs.set(row.id, doc);
    }
    return doc;
  }

  async #session(tx: WriteTx, sessionId: string, lock: 'share' | 'update'): Promise<SessionRow> {
    const row = await tx.session(sessionId, lock);
    if (!row) throw new HttpError(404, 'not_found', `no session ${sessionId}`);
    return row;
  }

  /**
   * Replaces a session's document (without trials) by `body`, which may only fill in the
   * participant's answers and the session's environment ({@link checkSessionUpdate}); only before
   * the session is completed. Idempotent: the stored document again is `updated: false`.
   */
  updateSession(sessionId: string, body: SessionCreateBody): Promise<{ updated: boolean }> {
    const doc: Record<string, unknown> = { ...body };
    delete doc.trials;
    const text = JSON.stringify(doc);
    return this.#write(async (tx, reserve) => {
      const row = await this.#session(tx, sessionId, 'update');
      const stored = JSON.parse(row.doc) as SessionDoc; // fresh: another process may have updated it
      checkSessionUpdate(stored, body);
      if (canonicalJson(stored) === canonicalJson(doc)) return { updated: false };
      if (row.completed_at !== null)
        throw new HttpError(
          409,
          'session_completed',
          `session ${sessionId} is completed; its document is final`,
        );
      reserve.take(Math.max(0, Buffer.byteLength(text) - Buffer.byteLength(row.doc)));
      await tx.updateDoc(sessionId, text, body.participant.id);
      this.#docs.set(sessionId, doc as SessionDoc);
      return { updated: true };
    });
  }

  /**
   * Stores trial `index` of a session. Idempotent: the same trial again is a no-op (`created:
   * false`); a different body for a stored index is a 409, and so is a new trial after completion.
   */
  putTrial(sessionId: string, index: number, trial: TrialBody): Promise<{ created: boolean }> {
    const text = JSON.stringify(trial);
    const same = (stored: string) => {
      if (stored === text || canonicalJson(JSON.parse(stored)) === canonicalJson(trial))
        return { created: false };
      throw new HttpError(409, 'conflict', `trial ${index} is already stored with a different body`, [
        { field: '/index', message: 'is already stored with a different body' },
      ]);
    };
    return this.#write(async (tx, reserve) => {
      // A cached document means the session exists (sessions are never deleted); else read it (404).
      const doc = this.#docs.get(sessionId) ?? this.#doc(await this.#session(tx, sessionId, 'share'));
      checkTrial(doc, trial);
      const bytes = Buffer.byteLength(text);
      // Held while the statement runs (other trials of the batch may be checked meanwhile), and
      // given back unless it inserted: the quota is never passed, not even by trials sent together.
      const fits = reserve.hold(bytes);
      const r = await tx.storeTrial(sessionId, index, text, this.#now().toISOString(), fits);
      if (fits && !r.inserted) reserve.give(bytes);
      if (!r.found) throw new HttpError(404, 'not_found', `no session ${sessionId}`);
      if (r.stored !== undefined) return same(r.stored);
      if (r.completedAt !== null)
        throw new HttpError(
          409,
          'session_completed',
          `session ${sessionId} is completed; it takes no new trials`,
        );
      if (!fits) throw this.#full();
      // another process stored this index meanwhile: the database's unique key decided
      if (!r.inserted) return same((await tx.trial(sessionId, index))!);
      return { created: true };
      // No savepoint: the one write (storeTrial's insert) happens only when every check passed, and
      // nothing after it throws, so a refused trial has changed nothing.
    }, false);
  }

  /** Marks a session completed at `completedAt` (ISO). Idempotent: a completed session keeps its first time. */
  completeSession(
    sessionId: string,
    completedAt: string | undefined,
  ): Promise<{ completedAt: string; trials: number }> {
    return this.#write(async (tx) => {
      await this.#session(tx, sessionId, 'update');
      await tx.complete(sessionId, completedAt ?? this.#now().toISOString());
      const row = await this.#session(tx, sessionId, 'update');
      return { completedAt: row.completed_at!, trials: await tx.countTrials(sessionId) };
    });
  }

  /**
   * One page of the admin session list, oldest first: up to `limit` sessions after the session
   * `after` (a session id from a previous page; default the start). `next` is the id to pass for the
   * following page, or null on the last page.
   * @throws HttpError 400 when `after` is not a stored session.
   */
  async listSessions(
    limit: number,
    after?: string,
  ): Promise<{ sessions: SessionSummary[]; next: string | null; total: number }> {
    if (after !== undefined && !(await this.#b.sessionById(after)))
      throw new HttpError(400, 'validation', `after: no session ${after} to continue from`, [
        { field: 'after', message: 'must be a session id from a previous page' },
      ]);
    const rows = await this.#b.listPage(limit + 1, after);
    const more = rows.length > limit;
    const page = rows.slice(0, limit);
    return {
      sessions: page.map((r) => ({
        sessionId: r.id,
        protocolId: r.protocol_id,
        participantId: r.participant_id,
        clientSessionId: (JSON.parse(r.doc) as { session: { id: string } }).session.id,
        createdAt: r.created_at,
        completedAt: r.completed_at,
        trials: r.n,
        plannedTrials: r.planned_trials,
      })),
      next: more ? page[page.length - 1]!.id : null,
      total: await this.#b.countSessions(),
    };
  }

  /**
   * Every session for an export, oldest first, read from one snapshot (a read transaction on a
   * connection of its own, so writes go on meanwhile and do not show up half-way): each session's
   * document without trials, and its trials in index order, both in pages, so memory stays bounded
   * whatever the study's size. Closing the generator (return, or a for-await left early) ends the snapshot.
   * @param pageSize sessions per query and trials per query (default 100).
   */
  async *exportSessions(pageSize = 100): AsyncGenerator<ExportSession> {
    const snap = await this.#b.exportSnapshot();
    try {
      for (let page = await snap.sessionsAfter(pageSize); page.length > 0;) {
        for (const r of page) {
          const created = JSON.parse(r.doc) as Omit<SessionCreateBody, 'trials'>;
          const head = { ...created, session: { ...created.session, completedAt: r.completed_at } };
          yield {
            sessionId: r.id,
            head,
            async *trials() {
              for (let last = -1; ;) {
                const rows = await snap.trialsAfter(r.id, last, pageSize);
                if (rows.length === 0) return;
                for (const t of rows) yield JSON.parse(t.body) as TrialRecord;
                last = rows[rows.length - 1]!.idx;
              }
            },
          };
        }
        page = await snap.sessionsAfter(pageSize, page[page.length - 1]!);
      }
    } finally {
      // The snapshot ends however the export ends (finished, or the client went away).
      await snap.close();
    }
  }

  /** Waits for queued writes and closes the database. */
  close(): Promise<void> {
    return this.#b.close();
  }
}
