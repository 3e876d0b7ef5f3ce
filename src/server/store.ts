import Database from 'better-sqlite3';
import { createHash, randomUUID } from 'node:crypto';
import type { ResultsDocument, SessionCreateBody, TrialRecord } from '../generated/schema-types.js';
import { canonicalJson } from '../study/canonical.js';
import { checkSessionUpdate, checkTrial, plannedTrials, type SessionDoc } from './consistency.js';
import { HttpError } from './http.js';
import { GroupWriter } from './writer.js';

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

interface SessionRow {
  id: string;
  idem_key_hash: string | null;
  create_body: string;
  doc: string;
  protocol_id: string;
  participant_id: string;
  planned_trials: number;
  created_at: string;
  completed_at: string | null;
}

/** Parsed session documents kept for the trial checks (about 6 KB each). */
const DOC_CACHE = 256;

const sha256 = (s: string) => createHash('sha256').update(s, 'utf8').digest('hex');

/** The results database: sessions and their trials, written through a {@link GroupWriter}. */
export class ResultsStore {
  readonly #db: Database.Database;
  readonly #writer: GroupWriter;
  readonly #now: () => Date;
  readonly #q;
  readonly #docs = new Map<string, SessionDoc>();
  readonly #maxBytes: number;
  #bytes = 0;

  /**
   * @param now server clock (default the system's)
   * @param maxBytes data quota in bytes: a write that would take the stored JSON past it is refused
   *   with 507 (default Infinity: none)
   */
  constructor(db: Database.Database, now: () => Date = () => new Date(), maxBytes = Infinity) {
    this.#db = db;
    this.#maxBytes = maxBytes;
    this.#writer = new GroupWriter(db);
    this.#now = now;
    this.#q = {
      sessionById: db.prepare<[string], SessionRow>('SELECT * FROM sessions WHERE id = ?'),
      sessionByKey: db.prepare<[string], SessionRow>('SELECT * FROM sessions WHERE idem_key_hash = ?'),
      insertSession: db.prepare(
        `INSERT INTO sessions (id, idem_key_hash, create_body, doc, protocol_id, participant_id, planned_trials, created_at)
         VALUES (@id, @idem_key_hash, @create_body, @doc, @protocol_id, @participant_id, @planned_trials, @created_at)`,
      ),
      trial: db.prepare<[string, number], { body: string }>(
        'SELECT body FROM trials WHERE session_id = ? AND idx = ?',
      ),
      insertTrial: db.prepare('INSERT INTO trials (session_id, idx, body, received_at) VALUES (?, ?, ?, ?)'),
      complete: db.prepare('UPDATE sessions SET completed_at = ? WHERE id = ? AND completed_at IS NULL'),
      listFirst: db.prepare<[number], SessionRow & { n: number }>(
        `SELECT s.*, (SELECT count(*) FROM trials t WHERE t.session_id = s.id) AS n FROM sessions s
         ORDER BY s.created_at, s.id LIMIT ?`,
      ),
      listAfter: db.prepare<[string, number], SessionRow & { n: number }>(
        `SELECT s.*, (SELECT count(*) FROM trials t WHERE t.session_id = s.id) AS n FROM sessions s
         WHERE (s.created_at, s.id) > (SELECT created_at, id FROM sessions WHERE id = ?)
         ORDER BY s.created_at, s.id LIMIT ?`,
      ),
      count: db.prepare<[], { n: number }>('SELECT count(*) AS n FROM sessions'),
      updateDoc: db.prepare('UPDATE sessions SET doc = ?, participant_id = ? WHERE id = ?'),
    };
    this.#recount();
  }

  /** Bytes of JSON stored (session documents and trials), as the data quota counts them. */
  get storedBytes(): number {
    return this.#bytes;
  }

  /** Counts the stored bytes afresh (at start, and after a write whose commit failed). */
  #recount(): void {
    const used = this.#db
      .prepare(
        `SELECT (SELECT coalesce(sum(length(CAST(create_body AS BLOB)) + length(CAST(doc AS BLOB))), 0) FROM sessions)
              + (SELECT coalesce(sum(length(CAST(body AS BLOB))), 0) FROM trials) AS n`,
      )
      .get() as { n: number };
    this.#bytes = used.n;
  }

  /** Runs a write through the group writer; a failure other than a refusal recounts the quota. */
  #write<T>(fn: () => T): Promise<T> {
    return this.#writer
      .run(() => {
        const at = this.#bytes;
        try {
          return fn();
        } catch (err) {
          this.#bytes = at; // this write's savepoint rolls back: so does its reservation
          throw err;
        }
      })
      .catch((err: unknown) => {
        if (!(err instanceof HttpError)) {
          // e.g. the commit failed (disk full): nothing of the batch is stored; recount, forget cached documents
          this.#recount();
          this.#docs.clear();
        }
        throw err;
      });
  }

  /** Throws 507 when `bytes` more would pass the data quota; otherwise counts them. */
  #reserve(bytes: number): void {
    if (this.#bytes + bytes > this.#maxBytes)
      throw new HttpError(
        507,
        'quota_exceeded',
        `the server's data quota (${Math.round(this.#maxBytes / 1048576)} MiB, EMOFACE_MAX_DATA_MB) is reached; nothing of this request was stored, and data already acknowledged is kept`,
      );
    this.#bytes += bytes;
  }

  /** Largest group commit so far (diagnostics for the load test). */
  get maxBatch(): number {
    return this.#writer.maxBatch;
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
    return this.#write(() => {
      if (keyHash !== null) {
        const prior = this.#q.sessionByKey.get(keyHash);
        if (prior) {
          if (prior.create_body !== canonical)
            throw new HttpError(409, 'conflict', 'this Idempotency-Key was used with a different body', [
              { field: 'Idempotency-Key', message: 'was already used with a different body' },
            ]);
          return { sessionId: prior.id, created: false };
        }
      }
      const doc: Record<string, unknown> = { ...body };
      delete doc.trials;
      const docText = JSON.stringify(doc);
      this.#reserve(Buffer.byteLength(canonical) + Buffer.byteLength(docText));
      const id = randomUUID();
      this.#q.insertSession.run({
        id,
        idem_key_hash: keyHash,
        create_body: canonical,
        doc: docText,
        protocol_id: body.protocol.id,
        participant_id: body.participant.id,
        planned_trials: plannedTrials(body),
        created_at: this.#now().toISOString(),
      });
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

  #session(sessionId: string): SessionRow {
    const row = this.#q.sessionById.get(sessionId);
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
    return this.#write(() => {
      const row = this.#session(sessionId);
      const stored = this.#doc(row);
      checkSessionUpdate(stored, body);
      if (canonicalJson(stored) === canonicalJson(doc)) return { updated: false };
      if (row.completed_at !== null)
        throw new HttpError(
          409,
          'session_completed',
          `session ${sessionId} is completed; its document is final`,
        );
      this.#reserve(Math.max(0, Buffer.byteLength(text) - Buffer.byteLength(row.doc)));
      this.#q.updateDoc.run(text, body.participant.id, sessionId);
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
    return this.#write(() => {
      const session = this.#session(sessionId);
      checkTrial(this.#doc(session), trial);
      const stored = this.#q.trial.get(sessionId, index);
      if (stored) {
        if (stored.body === text || canonicalJson(JSON.parse(stored.body)) === canonicalJson(trial))
          return { created: false };
        throw new HttpError(409, 'conflict', `trial ${index} is already stored with a different body`, [
          { field: '/index', message: 'is already stored with a different body' },
        ]);
      }
      if (session.completed_at !== null)
        throw new HttpError(
          409,
          'session_completed',
          `session ${sessionId} is completed; it takes no new trials`,
        );
      this.#reserve(Buffer.byteLength(text));
      this.#q.insertTrial.run(sessionId, index, text, this.#now().toISOString());
      return { created: true };
    });
  }

  /** Marks a session completed at `completedAt` (ISO). Idempotent: a completed session keeps its first time. */
  completeSession(
    sessionId: string,
    completedAt: string | undefined,
  ): Promise<{ completedAt: string; trials: number }> {
    return this.#write(() => {
      this.#session(sessionId);
      this.#q.complete.run(completedAt ?? this.#now().toISOString(), sessionId);
      const row = this.#session(sessionId);
      const n = this.#db.prepare('SELECT count(*) AS n FROM trials WHERE session_id = ?').get(sessionId) as {
        n: number;
      };
      return { completedAt: row.completed_at!, trials: n.n };
    });
  }

  /**
   * One page of the admin session list, oldest first: up to `limit` sessions after the session
   * `after` (a session id from a previous page; default the start). `next` is the id to pass for the
   * following page, or null on the last page.
   * @throws HttpError 400 when `after` is not a stored session.
   */
  listSessions(
    limit: number,
    after?: string,
  ): { sessions: SessionSummary[]; next: string | null; total: number } {
    let rows: (SessionRow & { n: number })[];
    if (after === undefined) rows = this.#q.listFirst.all(limit + 1);
    else {
      if (!this.#q.sessionById.get(after))
        throw new HttpError(400, 'validation', `after: no session ${after} to continue from`, [
          { field: 'after', message: 'must be a session id from a previous page' },
        ]);
      rows = this.#q.listAfter.all(after, limit + 1);
    }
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
      total: this.#q.count.get()!.n,
    };
  }

  /**
   * Every session for an export, oldest first, read from one snapshot (a read transaction on a
   * connection of its own, so writes go on meanwhile and do not show up half-way): each session's
   * document without trials, and its trials in index order, both in pages, so memory stays bounded
   * whatever the study's size. Closing the generator (return, or a for-of left early) ends the snapshot.
   * @param pageSize sessions per query and trials per query (default 100).
   */
  *exportSessions(pageSize = 100): Generator<ExportSession> {
    const file = this.#db.name;
    const reader = new Database(file, { readonly: true, fileMustExist: true });
    try {
      reader.pragma('busy_timeout = 5000');
      reader.exec('BEGIN');
      const first = reader.prepare<[number], SessionRow>(
        'SELECT * FROM sessions ORDER BY created_at, id LIMIT ?',
      );
      const after = reader.prepare<[string, string, number], SessionRow>(
        'SELECT * FROM sessions WHERE (created_at, id) > (?, ?) ORDER BY created_at, id LIMIT ?',
      );
      const trials = reader.prepare<[string, number, number], { idx: number; body: string }>(
        'SELECT idx, body FROM trials WHERE session_id = ? AND idx > ? ORDER BY idx LIMIT ?',
      );
      let page = first.all(pageSize);
      while (page.length > 0) {
        for (const r of page) {
          const created = JSON.parse(r.doc) as Omit<SessionCreateBody, 'trials'>;
          const head = { ...created, session: { ...created.session, completedAt: r.completed_at } };
          yield {
            sessionId: r.id,
            head,
            *trials() {
              let last = -1;
              for (;;) {
                const rows = trials.all(r.id, last, pageSize);
                if (rows.length === 0) return;
                for (const t of rows) yield JSON.parse(t.body) as TrialRecord;
                last = rows[rows.length - 1]!.idx;
              }
            },
          };
        }
        const tail = page[page.length - 1]!;
        page = after.all(tail.created_at, tail.id, pageSize);
      }
    } finally {
      if (reader.inTransaction) reader.exec('COMMIT');
      reader.close();
    }
  }
}

/** One session of an export: its document without trials, and its trials (read lazily, in pages). */
export interface ExportSession {
  readonly sessionId: string;
  readonly head: Omit<ResultsDocument, 'trials'>;
  trials(): Generator<TrialRecord>;
}
