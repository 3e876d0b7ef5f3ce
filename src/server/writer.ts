import type Database from 'better-sqlite3';

interface Job {
  readonly run: () => unknown;
  readonly resolve: (value: unknown) => void;
  readonly reject: (err: unknown) => void;
}

/**
 * Group commit: write operations queued during one turn of the event loop run in a single
 * transaction (each inside its own savepoint, so one failing operation rolls back only itself), and
 * their promises settle only after that transaction has committed — with synchronous=FULL, after
 * the data is on disk. Under load this turns hundreds of fsyncs into one without weakening the
 * guarantee that an acknowledged write is durable.
 */
export class GroupWriter {
  readonly #db: Database.Database;
  #queue: Job[] = [];
  #scheduled = false;
  /** Largest batch committed so far (diagnostics). */
  maxBatch = 0;

  constructor(db: Database.Database) {
    this.#db = db;
  }

  /** Queues `fn` to run inside the next group transaction; resolves with its result after commit. */
  run<T>(fn: () => T): Promise<T> {
    return new Promise<T>((resolve, reject) => {
      this.#queue.push({ run: fn, resolve: resolve as (v: unknown) => void, reject });
      if (!this.#scheduled) {
        this.#scheduled = true;
        setImmediate(() => this.#flush());
      }
    });
  }

  #flush(): void {
    this.#scheduled = false;
    const jobs = this.#queue;
    this.#queue = [];
    if (jobs.length > this.maxBatch) this.maxBatch = jobs.length;
    const outcomes: { ok: boolean; value: unknown }[] = [];
    try {
      this.#db.transaction(() => {
        for (const job of jobs) {
          try {
            outcomes.push({ ok: true, value: this.#db.transaction(job.run)() });
          } catch (err) {
            // SQLITE_FULL, SQLITE_IOERR and the like roll back the whole transaction, not just the
            // savepoint: then nothing of this batch is stored, and every job fails with this error.
            if (!this.#db.inTransaction) throw err;
            outcomes.push({ ok: false, value: err });
          }
        }
      })();
    } catch (err) {
      // The commit itself failed (disk full, I/O error): nothing of this batch is acknowledged.
      for (const job of jobs) job.reject(err);
      return;
    }
    jobs.forEach((job, i) => {
      const o = outcomes[i]!;
      if (o.ok) job.resolve(o.value);
      else job.reject(o.value);
    });
  }
}
