/** The raw commit rate of a store's database: what the saturation figure is divided by (bench/server.ts). */
import Database from 'better-sqlite3';
import { join } from 'node:path';
import pg from 'pg';
import { tempDir } from '../../src/server/harness.js';
import type { PgCluster } from '../../src/server/pg-cluster.js';

/** The two stores the server benchmark measures. */
export type Store = 'sqlite' | 'postgres';

/**
 * Durable single-row commits per second of the store's database, `seconds` long: trial-sized rows
 * (`bytes`), each INSERT its own transaction. SQLite with the server's settings (WAL,
 * synchronous=FULL); PostgreSQL over `connections` concurrent connections with synchronous_commit on.
 */
export async function rawCommitRate(
  store: Store,
  seconds: number,
  bytes: number,
  connections: number,
  cluster?: PgCluster,
): Promise<number> {
  const body = 'x'.repeat(bytes);
  if (store === 'sqlite') {
    const tmp = tempDir('emoface-bench-raw-');
    const db = new Database(join(tmp.dir, 'raw.sqlite'));
    try {
      db.pragma('journal_mode = WAL');
      db.pragma('synchronous = FULL');
      db.exec('CREATE TABLE t (k INTEGER PRIMARY KEY, body TEXT NOT NULL) STRICT');
      const ins = db.prepare('INSERT INTO t (body) VALUES (?)');
      let n = 0;
      const end = performance.now() + seconds * 1000;
      const t0 = performance.now();
      while (performance.now() < end) {
        ins.run(body);
        n++;
      }
      return n / ((performance.now() - t0) / 1000);
    } finally {
      db.close();
      tmp.cleanup();
    }
  }
  const url = await cluster!.createDatabase();
  const clients = await Promise.all(
    Array.from({ length: connections }, async () => {
      const c = new pg.Client({ connectionString: url });
      await c.connect();
      return c;
    }),
  );
  try {
    await clients[0]!.query('CREATE TABLE t (k bigserial PRIMARY KEY, body text NOT NULL)');
    let n = 0;
    const t0 = performance.now();
    const end = t0 + seconds * 1000;
    await Promise.all(
      clients.map(async (c) => {
        while (performance.now() < end) {
          await c.query({ name: 'ins', text: 'INSERT INTO t (body) VALUES ($1)', values: [body] });
          n++;
        }
      }),
    );
    return n / ((performance.now() - t0) / 1000);
  } finally {
    await Promise.all(clients.map((c) => c.end()));
  }
}
