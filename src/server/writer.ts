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
  /**
   * Commits `tx`, with any per-batch bookkeeping (the quota counter) in the same round trip.
   * Default: `exec(tx, 'COMMIT')`.
   */
  commit?(tx: Tx): unknown;
  /**
   * After {@link commit}, with the writer already free for the next batch: makes the committed batch
   * durable (the SQLite store flushes its WAL here, off the event loop), or throws, and then nothing of
   * the batch is acknowledged. Default: nothing (the commit was durable).
   */
  durable?(tx: Tx): Promise<void>;
  /** Ends `tx` after a failure (ROLLBACK where still open, give back a pooled connection); never throws. */
  abort(tx: Tx, err: unknown): void | Promise<void>;
  /** After COMMIT returned (give back a pooled connection). */
  done?(tx: Tx): void;
  /**
   * Run a batch's jobs without a savepoint all at once (after those with one, in order), so that
   * their statements can travel together (the PostgreSQL store sends a batch's trials as one
   * statement). Default false: every job in queue order, one after another (SQLite, where a statement
   * costs no round trip).
   */
  readonly concurrent?: boolean;
}

/** How a {@link GroupWriter} schedules its batches. */
export interface GroupWriterOptions {
  /**
   * Batches open at once (default 1: the next batch starts when the previous one has committed).
   * More than one needs a driver whose {@link TxDriver.begin} opens a transaction of its own each
   * time (a pooled connection per batch, PostgreSQL), and jobs that hold across concurrent
   * transactions, as they must between processes anyway: the database decides between batches.
   */
  readonly maxInFlight?: number;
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
 * rolls back only itself (or, for a job that writes in one statement only when all its checks pass,
 * without one: see {@link GroupWriter.run}), and their promises settle only after that transaction has committed — on
 * SQLite once its WAL is flushed (TxDriver.durable), on PostgreSQL with synchronous_commit on: after the data is on disk.
 * Under load this turns hundreds of fsyncs into one without weakening the guarantee that an
 * acknowledged write is durable. Up to {@link GroupWriterOptions.maxInFlight} batches are in flight
 * at a time per writer (default one); with more, a batch starts as soon as one is free, on a
 * transaction of its own, and the batches commit in whatever order the database finishes them. With
 * {@link TxDriver.durable}, a batch leaves the flight at its COMMIT and is answered once durable, so
 * the next batch may run its statements meanwhile (the SQLite store, one connection).
 */
export class GroupWriter<Tx> {
  readonly #driver: TxDriver<Tx>;
  readonly #maxInFlight: number;
  #queue: Job<Tx>[] = [];
  #scheduled = false;
  #inFlight = 0;
  /** Committed batches whose {@link TxDriver.durable} has not returned yet. */
  #settling = 0;
  /** Largest batch committed so far (diagnostics). */
  maxBatch = 0;

  constructor(driver: TxDriver<Tx>, options: GroupWriterOptions = {}) {
    const max = options.maxInFlight ?? 1;
    if (!Number.isInteger(max) || max < 1)
      throw new Error(`GroupWriter maxInFlight: ${max} is not allowed; it must be an integer ≥ 1`);
    this.#driver = driver;
    this.#maxInFlight = max;
  }

  /**
   * Queues `fn` to run inside the next group transaction; resolves with its result after commit.
   * @param savepoint run it in a savepoint of its own (default). `false` saves two round trips on a
   *   client-server database, for a job that changes nothing when it throws (one statement that
   *   writes only when all its checks pass); a database error in it then fails the whole batch.
   *   With {@link TxDriver.concurrent} such jobs of a batch run at once, so a job without a
   *   savepoint must not depend on the order of the others (jobs of one batch were all queued
   *   before any of them was answered, so any order is one the clients could have seen).
   */
  run<T>(fn: (tx: Tx) => T | Promise<T>, savepoint = true): Promise<T> {
    return new Promise<T>((resolve, reject) => {
      this.#queue.push({ run: fn, savepoint, resolve: resolve as (v: unknown) => void, reject });
      this.#schedule();
    });
  }

  /** Resolves once every queued write has settled (for a clean close). */
  async idle(): Promise<void> {
    while (this.#inFlight > 0 || this.#scheduled || this.#settling > 0 || this.#queue.length > 0)
      await new Promise((r) => setTimeout(r, 5));
  }

  #schedule(): void {
    if (this.#scheduled || this.#inFlight >= this.#maxInFlight || this.#queue.length === 0) return;
    this.#scheduled = true;
    setImmediate(() => {
      this.#scheduled = false;
      this.#inFlight++;
      void this.#flush().finally(() => {
        this.#inFlight--;
        this.#schedule();
      });
    });
  }

  async #flush(): Promise<void> {
    const jobs = this.#queue;
    this.#queue = [];
    if (jobs.length > this.maxBatch) this.maxBatch = jobs.length;
    const d = this.#driver;
    const outcomes: { ok: boolean; value: unknown }[] = new Array(jobs.length);
    let tx: Tx | undefined;
    try {
      tx = await d.begin();
      const t = tx;
      const one = async (job: Job<Tx>, i: number): Promise<void> => {
        if (job.savepoint) await d.exec(t, 'SAVEPOINT job');
        try {
          const value = await job.run(t);
          if (job.savepoint) await d.exec(t, 'RELEASE job');
          outcomes[i] = { ok: true, value };
        } catch (err) {
          // SQLITE_FULL, SQLITE_IOERR and the like roll back the whole transaction, not just the
          // savepoint: then nothing of this batch is stored, and every job fails with this error.
          if (!d.alive(t)) throw err;
          if (job.savepoint) {
            await d.exec(t, 'ROLLBACK TO job');
            await d.exec(t, 'RELEASE job');
          } else if (d.poisoned(t, err)) throw err;
          outcomes[i] = { ok: false, value: err };
        }
      };
      if (d.concurrent) {
        for (const [i, job] of jobs.entries()) if (job.savepoint) await one(job, i);
        const rest = await Promise.allSettled(
          jobs.map((job, i) => (job.savepoint ? undefined : one(job, i))),
        );
        const failed = rest.find((r) => r.status === 'rejected');
        if (failed) throw failed.reason;
      } else for (const [i, job] of jobs.entries()) await one(job, i);
      await (d.commit ? d.commit(tx) : d.exec(tx, 'COMMIT'));
    } catch (err) {
      // The commit itself failed (disk full, I/O error, the connection lost): nothing of this
      // batch is acknowledged.
      if (tx !== undefined) await d.abort(tx, err);
      for (const job of jobs) job.reject(err);
      return;
    }
    d.done?.(tx);
    const settle = () =>
      jobs.forEach((job, i) => {
        const o = outcomes[i]!;
        if (o.ok) job.resolve(o.value);
        else job.reject(o.value);
      });
    if (!d.durable) return settle();
    // The next batch may begin while this one becomes durable; its writes are answered after that.
    this.#settling++;
    const t = tx;
    void d
      .durable(t)
      .then(settle, (err: unknown) => {
        for (const job of jobs) job.reject(err);
      })
      .finally(() => this.#settling--);
  }
}
