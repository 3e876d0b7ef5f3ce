/**
 * How a {@link GroupWriter} drives one database's transactions. `Tx` is what a job gets to write
 * with (a connection, or a per-batch handle around one). Methods may be synchronous (better-sqlite3)
 * or asynchronous (pg).
 */
export interface TxDriver<Tx> {
  /** Opens a transaction (BEGIN and any per-batch set-up) and returns its handle. */
  begin(): Tx | Promise<Tx>;
  /** Runs one statement without results (SAVEPOINT, RELEASE, ROLLBACK TO, COMMIT) in `tx`. */
  exec(tx: Tx, sql: string): unknown;
  /**
   * Whether `tx` is still open after a job failed: false when the failure rolled back the whole
   * transaction (SQLITE_FULL, SQLITE_IOERR), so nothing of the batch can be committed.
   */
  alive(tx: Tx): boolean;
  /**
   * Whether `err`, thrown by a job that ran without a savepoint, left `tx` unable to commit (a
   * database error aborts a PostgreSQL transaction): then the whole batch fails, nothing acknowledged.
   */
  poisoned(tx: Tx, err: unknown): boolean;
  /** Just before COMMIT (per-batch bookkeeping, e.g. the quota counter). */
  beforeCommit?(tx: Tx): unknown;
  /** Ends `tx` after a failure (ROLLBACK where still open, give back a pooled connection); never throws. */
  abort(tx: Tx, err: unknown): void | Promise<void>;
  /** After COMMIT returned (give back a pooled connection). */
  done?(tx: Tx): void;
}

interface Job<Tx> {
  readonly run: (tx: Tx) => unknown;
  readonly savepoint: boolean;
  readonly resolve: (value: unknown) => void;
  readonly reject: (err: unknown) => void;
}

/**
 * Group commit: write operations queued while the previous batch commits (or during one turn of the
 * event loop) run in a single transaction, each inside its own savepoint so one failing operation
 * rolls back only itself, and their promises settle only after that transaction has committed — on
 * SQLite with synchronous=FULL, on PostgreSQL with synchronous_commit on: after the data is on disk.
 * Under load this turns hundreds of fsyncs into one without weakening the guarantee that an
 * acknowledged write is durable. One batch is in flight at a time per writer.
 */
export class GroupWriter<Tx> {
  readonly #driver: TxDriver<Tx>;
  #queue: Job<Tx>[] = [];
  #scheduled = false;
  #running = false;
  /** Largest batch committed so far (diagnostics). */
  maxBatch = 0;

  constructor(driver: TxDriver<Tx>) {
    this.#driver = driver;
  }

  /**
   * Queues `fn` to run inside the next group transaction; resolves with its result after commit.
   * @param savepoint run it in a savepoint of its own (default). `false` saves two round trips on a
   *   client-server database, for a job that changes nothing when it throws (one statement that
   *   writes only when all its checks pass); a database error in it then fails the whole batch.
   */
  run<T>(fn: (tx: Tx) => T | Promise<T>, savepoint = true): Promise<T> {
    return new Promise<T>((resolve, reject) => {
      this.#queue.push({ run: fn, savepoint, resolve: resolve as (v: unknown) => void, reject });
      this.#schedule();
    });
  }

  /** Resolves once every queued write has settled (for a clean close). */
  async idle(): Promise<void> {
    while (this.#running || this.#scheduled || this.#queue.length > 0)
      await new Promise((r) => setTimeout(r, 5));
  }

  #schedule(): void {
    if (this.#scheduled || this.#running || this.#queue.length === 0) return;
    this.#scheduled = true;
    setImmediate(() => {
      this.#scheduled = false;
      this.#running = true;
      void this.#flush().finally(() => {
        this.#running = false;
        this.#schedule();
      });
    });
  }

  async #flush(): Promise<void> {
    const jobs = this.#queue;
    this.#queue = [];
    if (jobs.length > this.maxBatch) this.maxBatch = jobs.length;
    const d = this.#driver;
    const outcomes: { ok: boolean; value: unknown }[] = [];
    let tx: Tx | undefined;
    try {
      tx = await d.begin();
      for (const job of jobs) {
        if (job.savepoint) await d.exec(tx, 'SAVEPOINT job');
        try {
          const value = await job.run(tx);
          if (job.savepoint) await d.exec(tx, 'RELEASE job');
          outcomes.push({ ok: true, value });
        } catch (err) {
          // SQLITE_FULL, SQLITE_IOERR and the like roll back the whole transaction, not just the
          // savepoint: then nothing of this batch is stored, and every job fails with this error.
          if (!d.alive(tx)) throw err;
          if (job.savepoint) {
            await d.exec(tx, 'ROLLBACK TO job');
            await d.exec(tx, 'RELEASE job');
          } else if (d.poisoned(tx, err)) throw err;
          outcomes.push({ ok: false, value: err });
        }
      }
      await d.beforeCommit?.(tx);
      await d.exec(tx, 'COMMIT');
    } catch (err) {
      // The commit itself failed (disk full, I/O error, the connection lost): nothing of this
      // batch is acknowledged.
      if (tx !== undefined) await d.abort(tx, err);
      for (const job of jobs) job.reject(err);
      return;
    }
    d.done?.(tx);
    jobs.forEach((job, i) => {
      const o = outcomes[i]!;
      if (o.ok) job.resolve(o.value);
      else job.reject(o.value);
    });
  }
}
