/**
 * What a database under the results store provides (src/server/store.ts): its rows, the statements
 * of a group transaction, export snapshots. Implemented by store-sqlite.ts and store-pg.ts.
 */
/** A row of the sessions table (the same columns in both stores). */
export interface SessionRow {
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

/** A value, or a promise of it: the SQLite store answers synchronously, the PostgreSQL one not. */
export type Maybe<T> = T | Promise<T>;

/**
 * The statements a write runs inside its group transaction. Uniqueness (one session per
 * idempotency key, one trial per session and index) is the database's: an insert that meets a
 * stored key returns false instead of writing.
 */
export interface WriteTx {
  /** A session; `lock` 'share' holds it against completion until commit, 'update' against any change. */
  session(id: string, lock: 'share' | 'update'): Maybe<SessionRow | undefined>;
  sessionByKey(keyHash: string): Maybe<SessionRow | undefined>;
  /** Inserts a session; false when its idempotency key is already stored. */
  insertSession(row: SessionRow): Maybe<boolean>;
  trial(sessionId: string, index: number): Maybe<string | undefined>;
  /**
   * In one step (one statement on PostgreSQL, holding the session row against a concurrent
   * completion): reads the session's completion and the trial stored at `index`, and inserts `body`
   * (the trial's JSON text, stored as given) there when the session exists, is not completed, has no trial at `index`, and `mayInsert`.
   * `inserted` false with nothing `stored` and `mayInsert`: another transaction stored that index
   * meanwhile (the unique key decided).
   */
  storeTrial(
    sessionId: string,
    index: number,
    body: string,
    receivedAt: string,
    mayInsert: boolean,
  ): Maybe<StoreTrialResult>;
  /** Sets completed_at unless already set. */
  complete(sessionId: string, completedAt: string): Maybe<void>;
  countTrials(sessionId: string): Maybe<number>;
  updateDoc(sessionId: string, doc: string, participantId: string): Maybe<void>;
  /**
   * The quota's base for this batch: the bytes stored when it began (see
   * {@link StoreBackend.storedBytes}), plus what this process's other batches have committed since or
   * hold reserved now, where several batches are in flight (PostgreSQL). Read at each check.
   */
  readonly usedBytes: number;
  /** Bytes this batch adds so far (the store moves it; the backend books it at commit). */
  reservedBytes: number;
}

/**
 * Thrown by a backend's commit when the batch's {@link WriteTx.reservedBytes} would take the stored
 * bytes past the data quota, counted in the database at commit (PostgreSQL: another process, or a
 * concurrent batch, stored them meanwhile). Nothing of the batch is stored; the store answers each
 * of its writes 507 quota_exceeded.
 */
export class QuotaExceededError extends Error {
  constructor(
    /** Bytes the batch would have added. */
    readonly bytes: number,
    /** The quota (bytes). */
    readonly maxBytes: number,
  ) {
    super(`the batch's ${bytes} bytes would pass the data quota of ${maxBytes} bytes`);
    this.name = 'QuotaExceededError';
  }
}

/** What {@link WriteTx.storeTrial} found and did. */
export interface StoreTrialResult {
  readonly found: boolean;
  readonly completedAt: string | null;
  /** The body stored at the index before this statement, if any. */
  readonly stored: string | undefined;
  readonly inserted: boolean;
}

/** One snapshot of the store (see {@link StoreBackend.exportSnapshot}). */
export interface ExportSnapshot {
  /** Up to `limit` sessions after `after` (default the start) in (created_at, id) order. */
  sessionsAfter(limit: number, after?: Pick<SessionRow, 'created_at' | 'id'>): Maybe<readonly SessionRow[]>;
  /** Up to `limit` trials of a session with an index above `after`, in index order. */
  trialsAfter(
    sessionId: string,
    after: number,
    limit: number,
  ): Maybe<readonly { idx: number; body: string }[]>;
  /** Ends the snapshot and gives back its connection. */
  close(): Maybe<void>;
}

/**
 * A database the results store runs on: SQLite (store-sqlite.ts, the default) or PostgreSQL
 * (store-pg.ts, EMOFACE_DATABASE_URL). It owns the connections, the schema and its migrations, the
 * group writer and the stored-bytes count; the store above it owns every rule.
 */
export interface StoreBackend {
  /**
   * Runs `fn` in the next group transaction; resolves after its commit (src/server/writer.ts).
   * `savepoint` false: `fn` changes nothing when it throws (see GroupWriter.run).
   */
  write<T>(fn: (tx: WriteTx) => Maybe<T>, savepoint?: boolean): Promise<T>;
  /** Called when a write failed other than by a refusal (the commit failed): forget cached state. */
  afterFailure(): void;
  sessionById(id: string): Maybe<SessionRow | undefined>;
  /** Up to `limit` sessions after session `after` (default the start) in (created_at, id) order, with trial counts. */
  listPage(limit: number, after?: string): Maybe<(SessionRow & { n: number })[]>;
  countSessions(): Maybe<number>;
  /**
   * A read snapshot of the whole store for an export, on a connection of its own, so writes go on
   * meanwhile and do not show up half-way. ResultsStore.exportSessions (store.ts) walks it in pages.
   */
  exportSnapshot(): Maybe<ExportSnapshot>;
  /** Bytes of JSON stored (session documents and trials), as the data quota counts them. */
  storedBytes(): Maybe<number>;
  /** Largest group commit so far (diagnostics). */
  readonly maxBatch: number;
  /**
   * A secret shared by every process on this database (`server-secret`, `admin-token`): read, or
   * created on first use. `where` names where it is kept, for the start-up banner.
   */
  secret(name: 'server-secret' | 'admin-token'): Maybe<{ value: string; created: boolean; where: string }>;
  /** Waits for queued writes, closes the connections. */
  close(): Promise<void>;
}
