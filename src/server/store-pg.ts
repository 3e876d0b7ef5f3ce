import pg from 'pg';
import { randomToken } from './auth.js';
import { SCHEMA_VERSION } from './db.js';
import { HttpError } from './http.js';
import type { ExportSnapshot, SessionRow, StoreBackend, WriteTx } from './store-backend.js';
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

/** Connections per process: one for the group writer, the rest for reads and exports. */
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

/** Errors after which a write may simply be sent again (deadlock, serialization failure). */
const RETRYABLE = new Set(['40P01', '40001']);

/**
 * The PostgreSQL store (EMOFACE_DATABASE_URL): a pool of {@link PG_POOL_SIZE} connections, writes
 * through a {@link GroupWriter} on one of them (each batch one transaction, committed with
 * synchronous_commit on before any of its writes is acknowledged), the schema migrated under an
 * advisory lock so processes starting together do not race. Every rule that must hold across
 * processes lives in the database: unique keys for idempotency and 409s, row locks between a trial
 * and its session's completion, the shared secrets, and the stored-bytes row of the data quota.
 */
export class PgBackend implements StoreBackend {
  readonly pool: pg.Pool;
  readonly #writer: GroupWriter<PgTx>;
  readonly #quota: boolean;
  readonly #where: string;

  private constructor(pool: pg.Pool, where: string, quota: boolean) {
    this.pool = pool;
    this.#where = where;
    this.#quota = quota;
    this.#writer = new GroupWriter<PgTx>({
      begin: async () => {
        const client = await pool.connect();
        try {
          // With a quota, batches of all processes take the usage row in turn: the check is exact.
          // BEGIN and the lock in one round trip (the simple query protocol takes both).
          let used = 0;
          if (this.#quota) {
            const r = (await client.query(
              'BEGIN; SELECT bytes FROM emoface_usage WHERE id = 1 FOR UPDATE',
            )) as unknown as pg.QueryResult[];
            used = Number(r[1]!.rows[0].bytes);
          } else await client.query('BEGIN');
          return tx(client, used);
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
        if (!Number.isSafeInteger(add)) throw new Error(`reserved bytes ${add} is not an integer`);
        // The usage row and the commit in one round trip; were the UPDATE to fail, COMMIT is not run.
        await t.client.query(
          add === 0 ? 'COMMIT' : `UPDATE emoface_usage SET bytes = bytes + ${add} WHERE id = 1; COMMIT`,
        );
      },
      abort: async (t) => {
        await t.client.query('ROLLBACK').catch(() => undefined);
        t.client.release(true); // a connection that failed mid-batch is not reused
      },
      done: (t) => t.client.release(),
    });
  }

  /**
   * Connects to `url` (postgres://user:password@host:port/db), checks the schema — refusing a
   * database that holds other tables but no emoface schema, another application's, or a newer
   * schema, before writing anything — and migrates it to the current version.
   * @param quota whether a data quota is in force (then batches lock the usage row).
   */
  static async open(url: string, quota = false): Promise<PgBackend> {
    const where = redactUrl(url);
    const pool = new pg.Pool({ connectionString: url, max: PG_POOL_SIZE, connectionTimeoutMillis: 10_000 });
    pool.on('error', () => undefined); // an idle connection that dies is dropped; the next query reconnects
    pool.on('connect', (c) => void c.query('SET synchronous_commit TO on').catch(() => undefined));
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
    return new PgBackend(pool, where, quota);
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
