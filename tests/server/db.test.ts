import { afterEach, describe, expect, it } from 'vitest';
import { openDatabase } from '../../src/server/db.js';
import { GroupWriter } from '../../src/server/writer.js';
import { tempDir } from '../../src/server/harness.js';

const cleanups: (() => void)[] = [];
afterEach(() => cleanups.splice(0).forEach((c) => c()));

function fresh() {
  const t = tempDir('emoface-db-');
  cleanups.push(t.cleanup);
  return t.dir;
}

describe('openDatabase', () => {
  it('opens in WAL mode with synchronous FULL and the current schema', () => {
    const dir = fresh();
    const db = openDatabase(dir);
    expect(db.pragma('journal_mode', { simple: true })).toBe('wal');
    expect(db.pragma('synchronous', { simple: true })).toBe(2); // FULL
    expect(db.pragma('user_version', { simple: true })).toBe(2);
    db.close();
    const again = openDatabase(dir); // reopening migrates nothing and keeps the settings
    expect(again.pragma('synchronous', { simple: true })).toBe(2);
    again.close();
  });

  it('refuses a database written by a newer server, naming both versions', () => {
    const dir = fresh();
    const db = openDatabase(dir);
    db.pragma('user_version = 7');
    db.close();
    expect(() => openDatabase(dir)).toThrow(/schema version 7; this server knows up to 2/);
  });
});

describe('GroupWriter', () => {
  it('commits a batch in one transaction; a failing write rolls back only itself', async () => {
    const db = openDatabase(fresh());
    db.exec('CREATE TABLE t (k INTEGER PRIMARY KEY, v TEXT NOT NULL) STRICT');
    const w = new GroupWriter({
      begin: () => db.exec('BEGIN'),
      exec: (_tx, sql) => db.exec(sql),
      alive: () => db.inTransaction,
      poisoned: () => !db.inTransaction,
      abort: () => {
        if (db.inTransaction) db.exec('ROLLBACK');
      },
    });
    const insert = db.prepare('INSERT INTO t (k, v) VALUES (?, ?)');
    const results = await Promise.allSettled([
      w.run(() => insert.run(1, 'a').changes),
      w.run(() => {
        insert.run(2, 'b');
        throw new Error('refused after writing');
      }),
      w.run(() => insert.run(3, 'c').changes),
      w.run(() => insert.run(1, 'duplicate').changes),
    ]);
    expect(results.map((r) => r.status)).toEqual(['fulfilled', 'rejected', 'fulfilled', 'rejected']);
    expect(w.maxBatch).toBe(4);
    expect(db.prepare('SELECT k, v FROM t ORDER BY k').all()).toEqual([
      { k: 1, v: 'a' },
      { k: 3, v: 'c' },
    ]);
    db.close();
  });
});
