import Database from 'better-sqlite3';
import { mkdirSync } from 'node:fs';
import { open, type FileHandle } from 'node:fs/promises';
import { join } from 'node:path';
import { readOrCreateSecret } from './auth.js';
import { openDatabase } from './db.js';
import type { ExportSnapshot, SessionRow, StoreBackend, WriteTx } from './store-backend.js';
import { GroupWriter } from './writer.js';

/** A batch on the one SQLite connection: the prepared statements and the batch's quota bookkeeping. */
interface SqliteTx extends WriteTx {
  usedBytes: number;
}

/**
 * Flushes a file's data to disk (fdatasync(2), on libuv's thread pool): what SQLite itself calls with
 * synchronous=FULL. {@link SqliteBackend}'s test seam.
 */
export type DataSync = (file: FileHandle) => Promise<void>;

/**
 * Bytes of JSON stored since the last checkpoint past which a batch checkpoints: 4 MiB, about SQLite's
 * default of 1,000 WAL pages.
 */
export const CHECKPOINT_BYTES = 4 * 1048576;

/**
 * The default store: one SQLite file in the data directory (db.ts: WAL, the schema and its
 * migrations), one connection written through a {@link GroupWriter}, the secrets as files beside it.
 * The stored bytes are counted in memory: one process owns the file.
 *
 * **Durability without blocking the event loop.** SQLite's synchronous=FULL would fsync the WAL inside
 * every COMMIT, and better-sqlite3 runs that on the event loop: every request waits for the disk. So the
 * writing connection runs with synchronous=OFF and automatic checkpoints off, and after each batch's
 * COMMIT the store itself flushes the WAL with fdatasync on the thread pool — the sync
 * synchronous=FULL would have made — and answers the batch's writes only after it returned; the next
 * batch may run its statements meanwhile (GroupWriter's `durable`). A batch whose flush fails is
 * failed (nothing of it acknowledged). Checkpoints run after a batch's COMMIT, once
 * {@link CHECKPOINT_BYTES} have been stored since the last one: PASSIVE on this connection, then the
 * database file is flushed the same way before the next batch begins, so SQLite never restarts the WAL
 * over frames whose pages are not yet on disk. On close the connection returns to synchronous=FULL
 * and checkpoints with its own syncs.
 */
export class SqliteBackend implements StoreBackend {
  readonly db: Database.Database;
  readonly #dataDir: string;
  readonly #writer: GroupWriter<SqliteTx>;
  readonly #q;
  readonly #sync: DataSync;
  #bytes = 0;
  /** The WAL and database files, opened for flushing at the first need. */
  #wal: Promise<FileHandle> | undefined;
  #file: Promise<FileHandle> | undefined;
  /** Bytes stored since the last checkpoint. */
  #sinceCheckpoint = 0;

  /**
   * Opens (creating or migrating) `<dataDir>/emoface.sqlite`; see {@link openDatabase}.
   * @param sync how a file is flushed to disk (default fdatasync); tests pass one they control
   */
  constructor(dataDir: string, sync: DataSync = (f) => f.datasync()) {
    this.#dataDir = dataDir;
    this.#sync = sync;
    const db = openDatabase(dataDir);
    this.db = db;
    db.pragma('synchronous = OFF');
    db.pragma('wal_autocheckpoint = 0');
    const q = {
      sessionById: db.prepare<[string], SessionRow>('SELECT * FROM sessions WHERE id = ?'),
      sessionByKey: db.prepare<[string], SessionRow>('SELECT * FROM sessions WHERE idem_key_hash = ?'),
      // a trial needs only this of its session (not the ~12 KB of its documents)
      completedAt: db.prepare<[string], { completed_at: string | null }>(
        'SELECT completed_at FROM sessions WHERE id = ?',
      ),
      insertSession: db.prepare(
        `INSERT INTO sessions (id, idem_key_hash, create_body, doc, protocol_id, participant_id, planned_trials, created_at)
         VALUES (@id, @idem_key_hash, @create_body, @doc, @protocol_id, @participant_id, @planned_trials, @created_at)
         ON CONFLICT DO NOTHING`,
      ),
      trial: db.prepare<[string, number], { body: string }>(
        'SELECT body FROM trials WHERE session_id = ? AND idx = ?',
      ),
      insertTrial: db.prepare(
        'INSERT INTO trials (session_id, idx, body, received_at) VALUES (?, ?, ?, ?) ON CONFLICT DO NOTHING',
      ),
      complete: db.prepare('UPDATE sessions SET completed_at = ? WHERE id = ? AND completed_at IS NULL'),
      countTrials: db.prepare<[string], { n: number }>(
        'SELECT count(*) AS n FROM trials WHERE session_id = ?',
      ),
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
    this.#q = q;
    const tx: Omit<SqliteTx, 'usedBytes' | 'reservedBytes'> = {
      session: (id) => q.sessionById.get(id),
      sessionByKey: (h) => q.sessionByKey.get(h),
      insertSession: (row) => q.insertSession.run(row).changes === 1,
      trial: (id, i) => q.trial.get(id, i)?.body,
      storeTrial: (id, i, body, at, mayInsert) => {
        const session = q.completedAt.get(id);
        const stored = q.trial.get(id, i)?.body;
        const completedAt = session?.completed_at ?? null;
        const inserted =
          session !== undefined &&
          completedAt === null &&
          stored === undefined &&
          mayInsert &&
          q.insertTrial.run(id, i, body, at).changes === 1;
        return { found: session !== undefined, completedAt, stored, inserted };
      },
      complete: (id, at) => void q.complete.run(at, id),
      countTrials: (id) => q.countTrials.get(id)!.n,
      updateDoc: (id, doc, participant) => void q.updateDoc.run(doc, participant, id),
    };
    this.#writer = new GroupWriter<SqliteTx>({
      begin: () => {
        db.exec('BEGIN');
        return { ...tx, usedBytes: this.#bytes, reservedBytes: 0 };
      },
      exec: (_t, sql) => db.exec(sql),
      alive: () => db.inTransaction,
      poisoned: () => !db.inTransaction,
      commit: (t) => this.#commit(t.reservedBytes),
      durable: () => this.#flushWal(),
      abort: () => {
        if (db.inTransaction) db.exec('ROLLBACK');
      },
      done: (t) => (this.#bytes += t.reservedBytes),
    });
    this.#recount();
  }

  /**
   * A batch's COMMIT (not yet durable: synchronous=OFF) and, past {@link CHECKPOINT_BYTES} stored since
   * the last checkpoint, a PASSIVE checkpoint with the WAL and then the database file flushed before
   * the next batch may begin (it could otherwise restart the WAL over frames whose pages are not yet on
   * disk). Rare: about every 4 MiB of data.
   */
  async #commit(bytes: number): Promise<void> {
    this.db.exec('COMMIT');
    this.#sinceCheckpoint += bytes;
    if (this.#sinceCheckpoint < CHECKPOINT_BYTES) return;
    this.#sinceCheckpoint = 0;
    await this.#flushWal();
    this.db.pragma('wal_checkpoint(PASSIVE)');
    this.#file ??= open(this.db.name, 'r').catch((err: unknown) => {
      this.#file = undefined;
      throw err;
    });
    await this.#sync(await this.#file);
  }

  /** The WAL flushed to disk: what makes every batch committed before this call durable. */
  async #flushWal(): Promise<void> {
    this.#wal ??= open(`${this.db.name}-wal`, 'r').catch((err: unknown) => {
      this.#wal = undefined;
      throw err;
    });
    await this.#sync(await this.#wal);
  }

  /** Counts the stored bytes afresh (at start, and after a write whose commit failed). */
  #recount(): void {
    const used = this.db
      .prepare(
        `SELECT (SELECT coalesce(sum(length(CAST(create_body AS BLOB)) + length(CAST(doc AS BLOB))), 0) FROM sessions)
              + (SELECT coalesce(sum(length(CAST(body AS BLOB))), 0) FROM trials) AS n`,
      )
      .get() as { n: number };
    this.#bytes = used.n;
  }

  write<T>(fn: (tx: WriteTx) => T | Promise<T>, savepoint = true): Promise<T> {
    return this.#writer.run(fn, savepoint);
  }

  afterFailure(): void {
    this.#recount();
  }

  get maxBatch(): number {
    return this.#writer.maxBatch;
  }

  storedBytes(): number {
    return this.#bytes;
  }

  sessionById(id: string): SessionRow | undefined {
    return this.#q.sessionById.get(id);
  }

  listPage(limit: number, after?: string): (SessionRow & { n: number })[] {
    return after === undefined ? this.#q.listFirst.all(limit) : this.#q.listAfter.all(after, limit);
  }

  countSessions(): number {
    return this.#q.count.get()!.n;
  }

  /** A read-only connection of its own inside one read transaction (a WAL snapshot). */
  exportSnapshot(): ExportSnapshot {
    const reader = new Database(this.db.name, { readonly: true, fileMustExist: true });
    try {
      reader.pragma('busy_timeout = 5000');
      reader.exec('BEGIN');
      const first = reader.prepare<[number], SessionRow>(
        'SELECT * FROM sessions ORDER BY created_at, id LIMIT ?',
      );
      const next = reader.prepare<[string, string, number], SessionRow>(
        'SELECT * FROM sessions WHERE (created_at, id) > (?, ?) ORDER BY created_at, id LIMIT ?',
      );
      const trials = reader.prepare<[string, number, number], { idx: number; body: string }>(
        'SELECT idx, body FROM trials WHERE session_id = ? AND idx > ? ORDER BY idx LIMIT ?',
      );
      return {
        sessionsAfter: (limit, after) =>
          after === undefined ? first.all(limit) : next.all(after.created_at, after.id, limit),
        trialsAfter: (sessionId, after, limit) => trials.all(sessionId, after, limit),
        close: () => {
          if (reader.inTransaction) reader.exec('COMMIT');
          reader.close();
        },
      };
    } catch (err) {
      reader.close();
      throw err;
    }
  }

  secret(name: 'server-secret' | 'admin-token'): { value: string; created: boolean; where: string } {
    mkdirSync(this.#dataDir, { recursive: true, mode: 0o700 });
    const path = join(this.#dataDir, name);
    return { ...readOrCreateSecret(path), where: path };
  }

  async close(): Promise<void> {
    await this.#writer.idle();
    if (!this.db.open) return; // closed already
    // The closing checkpoint, and the WAL's removal after it, with SQLite's own syncs.
    this.db.pragma('synchronous = FULL');
    this.db.close();
    for (const f of [this.#wal, this.#file]) await (await f?.catch(() => undefined))?.close();
  }
}
