import pg from 'pg';
import { randomToken } from './auth.js';
import { SCHEMA_VERSION } from './db.js';
import { HttpError } from './http.js';
import {
  QuotaExceededError,
  type ExportSnapshot,
  type SessionRow,
  type StoreBackend,
  type WriteTx,
} from './store-backend.js';
import { tx, type PgTx } from './store-pg-tx.js';
import { GroupWriter } from './writer.js';

/**
 * The PostgreSQL schema, by version: the same tables, columns and index as the SQLite schema of the
 * same version (db.ts), plus `emoface_meta` (schema version, application, the shared secrets) and
 * `emoface_usage` (the stored bytes the data quota counts, one row every process updates).
 * Text keys sort bytewise (COLLATE "C"), as in SQLite, whatever the database's locale.
 */
const MIGRATIONS: Record<number, string> = {
  1: `
CREATE TABLE emoface_meta (key text PRIMARY KEY, value text NOT NULL);
CREATE TABLE sessions (
  id             text COLLATE "C" PRIMARY KEY,
  idem_key_hash  text UNIQUE,
  create_body    text NOT NULL,
  doc            text NOT NULL,
  protocol_id    text NOT NULL,
  participant_id text NOT NULL,
  planned_trials integer NOT NULL,
  created_at     text COLLATE "C" NOT NULL,
  completed_at   text
);
CREATE TABLE trials (
  session_id  text COLLATE "C" NOT NULL REFERENCES sessions(id),
  idx         integer NOT NULL,
  body        text NOT NULL,
  received_at text NOT NULL,
  PRIMARY KEY (session_id, idx)
);
CREATE TABLE emoface_usage (id integer PRIMARY KEY CHECK (id = 1), bytes bigint NOT NULL);
INSERT INTO emoface_usage VALUES (1, 0);
INSERT INTO emoface_meta VALUES ('application', 'emoface');`,
  2: `CREATE INDEX sessions_by_time ON sessions (created_at, id);`,
};

/** Key of the advisory lock under which a process checks and migrates the schema ("EMOF"). */
const MIGRATION_LOCK = 0x454d4f46;

/** Connections per process: one for each of the group writer's batches in flight ({@link PG_IN_FLIGHT}), the rest for reads and exports. */
export const PG_POOL_SIZE = 8;

/** The URL without its password, for messages. */
export function redactUrl(url: string): string {
  try {
    const u = new URL(url);
    if (u.password) u.password = '***';
    return u.toString();
  } catch {
    return '(an unparsable URL)';
  }
}

/**
 * Each pooled connection's settings, sent before its first statement:
 * - `synchronous_commit on`: a COMMIT returns once the batch is on disk (whatever the database's default);
 * - `plan_cache_mode force_custom_plan`: the store's prepared statements are planned at each run for
 *   the tables as they are then. By default PostgreSQL settles, after five runs, on a generic plan
 *   and keeps it until the tables are next analyzed; one settled on while `trials` was small read
 *   the whole table in every batch (a sequential scan where the primary key finds each trial), so a
 *   fresh server's throughput fell run by run as its tables grew (4,449 → 3,814 → 2,667 PUT/s in
 *   the benchmark). Planning a batch's statement anew costs about 0.3–0.75 ms, against a batch of tens of trials.
 */
const CONNECTION_SETTINGS = 'SET synchronous_commit TO on; SET plan_cache_mode TO force_custom_plan';

/** Errors after which a write may simply be sent again (deadlock, serialization failure). */
const RETRYABLE = new Set(['40P01', '40001']);

/**
 * Batches a process keeps in flight ({@link GroupWriter}'s maxInFlight): while one waits for the
 * database (its statements, its commit's fsync), the next is gathered and sent on another pooled
 * connection, so the server's event loop is not idle waiting on one round trip at a time.
 */
export const PG_IN_FLIGHT = 2;

/** SQLSTATE of the commit-time quota refusal (raised by {@link bookAndCommit}'s statement). */
const QUOTA_SQLSTATE = 'EM507';

/**
 * The commit of a batch that adds `add` bytes, in one round trip (the simple query protocol runs the
 * statements in turn and skips the rest after an error): the usage row updated — and, under a quota
 * of `maxBytes`, only when the new total stays within it, else an error with {@link QUOTA_SQLSTATE}
 * aborts the transaction before COMMIT. The row is locked from this UPDATE to the COMMIT only, so
 * batches of all processes overlap until they book their bytes one after another; the check reads
 * the row as the batch before it committed it (READ COMMITTED re-reads a row it waited for), so it
 * is exact across processes.
 */
function bookAndCommit(add: number, maxBytes: number): string {
  if (add === 0) return 'COMMIT';
  if (!Number.isSafeInteger(add)) throw new Error(`reserved bytes ${add} is not an integer`);
  if (maxBytes === Infinity) return `UPDATE emoface_usage SET bytes = bytes + ${add} WHERE id = 1; COMMIT`;
  return `DO $$BEGIN
  UPDATE emoface_usage SET bytes = bytes + ${add} WHERE id = 1 AND bytes + ${add} <= ${maxBytes};
  IF NOT FOUND THEN
    RAISE EXCEPTION 'emoface: % more bytes would pass the data quota of % bytes', ${add}, ${maxBytes}
      USING ERRCODE = '${QUOTA_SQLSTATE}';
  END IF;
END$$; COMMIT`;
}

/**
 * The PostgreSQL store (EMOFACE_DATABASE_URL): a pool of {@link PG_POOL_SIZE} connections, writes
 * through a {@link GroupWriter} with {@link PG_IN_FLIGHT} batches in flight (each batch one
 * transaction on a pooled connection of its own, committed with synchronous_commit on before any of
 * its writes is acknowledged), the schema migrated under an advisory lock so processes starting
 * together do not race. Every rule that must hold across processes lives in the database: unique
 * keys for idempotency and 409s, row locks between a trial and its session's completion, the shared
 * secrets, and the stored-bytes row of the data quota, checked at each batch's commit. The batches
 * of one process meet in the database exactly as those of two processes do.
 */
export class PgBackend implements StoreBackend {
  readonly pool: pg.Pool;
  readonly #writer: GroupWriter<PgTx>;
  readonly #where: string;
  /** Bytes this process's batches have committed (a running total: the quota base's correction). */
  #committed = 0;

  private constructor(pool: pg.Pool, where: string, maxBytes: number) {
    this.pool = pool;
    this.#where = where;
    const quota = maxBytes !== Infinity;
    /** This process's open batches: each counts the others' reservations in its quota base. */
    const open = new Set<PgTx>();
    this.#writer = new GroupWriter<PgTx>(
      {
        begin: async () => {
          const client = await pool.connect();
          try {
            // The quota's base: the stored bytes at BEGIN (read, not locked: the commit checks again),
            // plus what this process commits after this point, plus its other batches' reservations.
            // Taken before the read, `since` may count a batch twice (never not at all): only ever
            // refusing a write early, never letting one pass. BEGIN and the read share a round trip.
            const since = this.#committed;
            let base = 0;
            if (quota) {
              const r = (await client.query(
                'BEGIN; SELECT bytes FROM emoface_usage WHERE id = 1',
              )) as unknown as pg.QueryResult[];
              base = Number(r[1]!.rows[0].bytes);
            } else await client.query('BEGIN');
            const t: PgTx = tx(client, () => {
              let n = base + this.#committed - since;
              for (const o of open) if (o !== t) n += o.reservedBytes;
              return n;
            });
            open.add(t);
            return t;
          } catch (err) {
            client.release(true);
            throw err;
          }
        },
        exec: (t, sql) => t.client.query(sql),
        alive: () => true,
        // A database error (it carries a SQLSTATE) aborts the transaction; a refusal thrown in
        // JavaScript (HttpError) leaves it as it was.
        poisoned: (t) => t.aborted,
        // A batch's trials go to the database together (tx().storeTrial gathers them into one statement).
        concurrent: true,
        commit: async (t) => {
          // (PostgreSQL would answer COMMIT of an aborted transaction with a silent ROLLBACK.)
          if (t.aborted) throw new Error('the batch transaction was aborted by a database error');
          const add = t.reservedBytes;
          try {
            await t.client.query(bookAndCommit(add, maxBytes));
          } catch (err) {
            if ((err as { code?: string }).code === QUOTA_SQLSTATE)
              throw new QuotaExceededError(add, maxBytes);
            throw err;
          }
          // in one step: the other batches' bases move these bytes from reserved to committed
          open.delete(t);
          this.#committed += add;
        },
        abort: async (t, err) => {
          open.delete(t);
          await t.client.query('ROLLBACK').catch(() => undefined);
          // a connection that failed mid-batch is not reused; one the quota refused is fine
          t.client.release(!(err instanceof QuotaExceededError));
        },
        done: (t) => t.client.release(),
      },
      { maxInFlight: PG_IN_FLIGHT },
    );
  }

  /**
   * Connects to `url` (postgres://user:password@host:port/db), checks the schema — refusing a
   * database that holds other tables but no emoface schema, another application's, or a newer
   * schema, before writing anything — and migrates it to the current version.
   * @param maxBytes the data quota in bytes, the same as the results store's (store.ts; default Infinity:
   *   none), checked at each batch's commit against the bytes every process stored
   */
  static async open(url: string, maxBytes = Infinity): Promise<PgBackend> {
    if (maxBytes !== Infinity && !(Number.isSafeInteger(maxBytes) && maxBytes >= 0))
      throw new Error(
        `PgBackend.open maxBytes: ${maxBytes} is not allowed; it must be a whole number of bytes ≥ 0, or Infinity for no quota`,
      );
    const where = redactUrl(url);
    const pool = new pg.Pool({ connectionString: url, max: PG_POOL_SIZE, connectionTimeoutMillis: 10_000 });
    pool.on('error', () => undefined); // an idle connection that dies is dropped; the next query reconnects
    pool.on('connect', (c) => void c.query(CONNECTION_SETTINGS).catch(() => undefined));
    let client: pg.PoolClient;
    try {
      client = await pool.connect();
    } catch (err) {
      await pool.end().catch(() => undefined);
      throw new Error(
        `could not connect to PostgreSQL at ${where} (EMOFACE_DATABASE_URL): ${(err as Error).message}`,
      );
    }
    try {
      await client.query('BEGIN');
      await client.query('SELECT pg_advisory_xact_lock($1)', [MIGRATION_LOCK]);
      const tables = (
        await client.query<{ tablename: string }>(
          'SELECT tablename FROM pg_tables WHERE schemaname = current_schema() ORDER BY tablename',
        )
      ).rows.map((r) => r.tablename);
      let version = 0;
      if (tables.includes('emoface_meta')) {
        const meta = new Map(
          (
            await client.query<{ key: string; value: string }>('SELECT key, value FROM emoface_meta')
          ).rows.map((r) => [r.key, r.value]),
        );
        if (meta.get('application') !== 'emoface')
          throw new Error(
            `${where} belongs to another application (emoface_meta.application is ${JSON.stringify(meta.get('application') ?? null)}). The server did not change it.`,
          );
        version = Number(meta.get('schema_version') ?? 0);
      } else if (tables.length > 0)
        throw new Error(
          `${where} holds tables (${tables.slice(0, 5).join(', ')}) but no emoface schema version. The server did not change it; point EMOFACE_DATABASE_URL at an empty database.`,
        );
      if (version > SCHEMA_VERSION)
        throw new Error(`${where} has schema version ${version}; this server knows up to ${SCHEMA_VERSION}`);
      for (let v = version + 1; v <= SCHEMA_VERSION; v++) await client.query(MIGRATIONS[v]!);
      if (version < SCHEMA_VERSION)
        await client.query(
          `INSERT INTO emoface_meta VALUES ('schema_version', $1)
           ON CONFLICT (key) DO UPDATE SET value = EXCLUDED.value`,
          [String(SCHEMA_VERSION)],
        );
      await client.query('COMMIT');
      client.release();
    } catch (err) {
      await client.query('ROLLBACK').catch(() => undefined);
      client.release(true);
      await pool.end().catch(() => undefined);
      throw err;
    }
    return new PgBackend(pool, where, maxBytes);
  }

  write<T>(fn: (tx: WriteTx) => T | Promise<T>, savepoint = true): Promise<T> {
    return this.#writer.run(async (t) => {
      try {
        return await fn(t);
      } catch (err) {
        if (!savepoint && err instanceof pg.DatabaseError) t.aborted = true;
        if (RETRYABLE.has((err as { code?: string }).code ?? ''))
          throw new HttpError(
            503,
            'busy',
            'this write met a concurrent one on the same data (a deadlock the database broke); nothing of it was stored: send it again',
            [],
            { 'Retry-After': '1' },
          );
        throw err;
      }
    }, savepoint);
  }

  afterFailure(): void {
    // Nothing is counted in this process: the usage row rolled back with the batch.
  }

  get maxBatch(): number {
    return this.#writer.maxBatch;
  }

  async storedBytes(): Promise<number> {
    return Number((await this.pool.query('SELECT bytes FROM emoface_usage WHERE id = 1')).rows[0].bytes);
  }

  async sessionById(id: string): Promise<SessionRow | undefined> {
    return (await this.pool.query<SessionRow>('SELECT * FROM sessions WHERE id = $1', [id])).rows[0];
  }

  async listPage(limit: number, after?: string): Promise<(SessionRow & { n: number })[]> {
    const count = '(SELECT count(*)::integer FROM trials t WHERE t.session_id = s.id) AS n';
    const r =
      after === undefined
        ? await this.pool.query<SessionRow & { n: number }>(
            `SELECT s.*, ${count} FROM sessions s ORDER BY s.created_at, s.id LIMIT $1`,
            [limit],
          )
        : await this.pool.query<SessionRow & { n: number }>(
            `SELECT s.*, ${count} FROM sessions s
             WHERE (s.created_at, s.id) > (SELECT created_at, id FROM sessions WHERE id = $1)
             ORDER BY s.created_at, s.id LIMIT $2`,
            [after, limit],
          );
    return r.rows;
  }

  async countSessions(): Promise<number> {
    return (await this.pool.query<{ n: number }>('SELECT count(*)::integer AS n FROM sessions')).rows[0]!.n;
  }

  /** A connection of its own inside one REPEATABLE READ, READ ONLY transaction. */
  async exportSnapshot(): Promise<ExportSnapshot> {
    const client = await this.pool.connect();
    try {
      await client.query('BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY');
    } catch (err) {
      client.release(true);
      throw err;
    }
    return {
      sessionsAfter: async (limit, after) =>
        (after === undefined
          ? await client.query<SessionRow>('SELECT * FROM sessions ORDER BY created_at, id LIMIT $1', [limit])
          : await client.query<SessionRow>(
              'SELECT * FROM sessions WHERE (created_at, id) > ($1, $2) ORDER BY created_at, id LIMIT $3',
              [after.created_at, after.id, limit],
            )
        ).rows,
      trialsAfter: async (sessionId, after, limit) =>
        (
          await client.query<{ idx: number; body: string }>(
            'SELECT idx, body FROM trials WHERE session_id = $1 AND idx > $2 ORDER BY idx LIMIT $3',
            [sessionId, after, limit],
          )
        ).rows,
      close: () =>
        client.query('COMMIT').then(
          () => client.release(),
          () => client.release(true),
        ),
    };
  }

  async secret(
    name: 'server-secret' | 'admin-token',
  ): Promise<{ value: string; created: boolean; where: string }> {
    const where = `table emoface_meta of ${this.#where}`;
    const fresh = randomToken();
    const ins = await this.pool.query<{ value: string }>(
      'INSERT INTO emoface_meta VALUES ($1, $2) ON CONFLICT (key) DO NOTHING RETURNING value',
      [name, fresh],
    );
    if (ins.rows.length === 1) return { value: fresh, created: true, where };
    const row = await this.pool.query<{ value: string }>('SELECT value FROM emoface_meta WHERE key = $1', [
      name,
    ]);
    return { value: row.rows[0]!.value, created: false, where };
  }

  #closed: Promise<void> | undefined;

  /** Waits for queued writes and ends the pool (once, however often it is called). */
  close(): Promise<void> {
    this.#closed ??= this.#writer.idle().then(() => this.pool.end());
    return this.#closed;
  }
}
