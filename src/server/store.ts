import type Database from 'better-sqlite3';
import { createHash, randomUUID } from 'node:crypto';
import type { ResultsDocument, SessionCreateBody, TrialRecord } from '../generated/schema-types.js';
import { canonicalJson } from '../study/canonical.js';
import { checkTrial, plannedTrials, type SessionDoc } from './consistency.js';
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

  constructor(db: Database.Database, now: () => Date = () => new Date()) {
    this.#db = db;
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
      list: db.prepare<[], SessionRow & { n: number }>(
        `SELECT s.*, (SELECT count(*) FROM trials t WHERE t.session_id = s.id) AS n FROM sessions s ORDER BY s.created_at, s.id`,
      ),
      trialsOf: db.prepare<[string], { body: string }>(
        'SELECT body FROM trials WHERE session_id = ? ORDER BY idx',
      ),
    };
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
    return this.#writer.run(() => {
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
      const id = randomUUID();
      this.#q.insertSession.run({
        id,
        idem_key_hash: keyHash,
        create_body: canonical,
        doc: JSON.stringify(doc),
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
   * Stores trial `index` of a session. Idempotent: the same trial again is a no-op (`created:
   * false`); a different body for a stored index is a 409, and so is a new trial after completion.
   */
  putTrial(sessionId: string, index: number, trial: TrialBody): Promise<{ created: boolean }> {
    const text = JSON.stringify(trial);
    return this.#writer.run(() => {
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
      this.#q.insertTrial.run(sessionId, index, text, this.#now().toISOString());
      return { created: true };
    });
  }

  /** Marks a session completed at `completedAt` (ISO). Idempotent: a completed session keeps its first time. */
  completeSession(
    sessionId: string,
    completedAt: string | undefined,
  ): Promise<{ completedAt: string; trials: number }> {
    return this.#writer.run(() => {
      this.#session(sessionId);
      this.#q.complete.run(completedAt ?? this.#now().toISOString(), sessionId);
      const row = this.#session(sessionId);
      const n = this.#db.prepare('SELECT count(*) AS n FROM trials WHERE session_id = ?').get(sessionId) as {
        n: number;
      };
      return { completedAt: row.completed_at!, trials: n.n };
    });
  }

  /** Every session, oldest first. */
  listSessions(): SessionSummary[] {
    return this.#q.list.all().map((r) => ({
      sessionId: r.id,
      protocolId: r.protocol_id,
      participantId: r.participant_id,
      clientSessionId: (JSON.parse(r.doc) as { session: { id: string } }).session.id,
      createdAt: r.created_at,
      completedAt: r.completed_at,
      trials: r.n,
      plannedTrials: r.planned_trials,
    }));
  }

  /**
   * Every session as a results document (schemas/results.schema.json), oldest first: the document
   * sent at creation, `session.completedAt` as completed (or null), and the stored trials in index order.
   */
  *documents(): Generator<{ sessionId: string; doc: ResultsDocument }> {
    for (const r of this.#q.list.all()) {
      const created = JSON.parse(r.doc) as Omit<SessionCreateBody, 'trials'>;
      const doc: ResultsDocument = {
        ...created,
        session: { ...created.session, completedAt: r.completed_at },
        trials: this.#q.trialsOf.all(r.id).map((t) => JSON.parse(t.body) as TrialRecord),
      };
      yield { sessionId: r.id, doc };
    }
  }
}
