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

describe('GroupWriter with several batches in flight', () => {
  /** A driver without a database: it logs each batch's begin and commit, and commits when told to. */
  function gated() {
    const log: string[] = [];
    const commits: (() => void)[] = [];
    let open = 0;
    let n = 0;
    let most = 0;
    const w = new GroupWriter<number>(
      {
        begin: () => {
          const id = ++n;
          most = Math.max(most, ++open);
          log.push(`begin ${id}`);
          return id;
        },
        exec: () => undefined,
        alive: () => true,
        poisoned: () => false,
        commit: (id) =>
          new Promise<void>((resolve) =>
            commits.push(() => {
              open--;
              log.push(`commit ${id}`);
              resolve();
            }),
          ),
        abort: () => void open--,
      },
      { maxInFlight: 2 },
    );
    const turn = () => new Promise((r) => setImmediate(r));
    return { w, log, commits, turn, most: () => most };
  }

  it('opens the next batch while one commits, never more than maxInFlight, and answers each after its own commit', async () => {
    const { w, log, commits, turn, most } = gated();
    const answered: string[] = [];
    const put = (name: string) => w.run((id) => `${name}@${id}`).then((v) => void answered.push(v));
    const a = [put('a1'), put('a2')];
    await turn();
    await turn();
    const b = [put('b1')];
    await turn();
    await turn();
    const c = [put('c1'), put('c2')]; // both batches open: these wait for one to commit
    await turn();
    await turn();
    expect(log).toEqual(['begin 1', 'begin 2']);
    expect(answered).toEqual([]);
    commits.shift()!(); // batch 1 commits: its writes are answered, and batch 3 takes c1 and c2
    await Promise.all(a);
    expect(answered).toEqual(['a1@1', 'a2@1']);
    await turn();
    await turn();
    expect(log).toEqual(['begin 1', 'begin 2', 'commit 1', 'begin 3']);
    commits.shift()!();
    commits.shift()!();
    await Promise.all([...b, ...c]);
    expect(answered).toEqual(['a1@1', 'a2@1', 'b1@2', 'c1@3', 'c2@3']);
    expect(most()).toBe(2);
    await w.idle();
  });

  it('refuses a maxInFlight that is not a whole number ≥ 1', () => {
    const driver = {
      begin: () => 0,
      exec: () => undefined,
      alive: () => true,
      poisoned: () => false,
      abort: () => undefined,
    };
    expect(() => new GroupWriter(driver, { maxInFlight: 0 })).toThrow(
      /maxInFlight: 0 is not allowed; it must be an integer ≥ 1/,
    );
    expect(() => new GroupWriter(driver, { maxInFlight: 1.5 })).toThrow(/maxInFlight: 1.5 is not allowed/);
  });
});
