/**
 * The SQLite store's durability off the event loop (src/server/store-sqlite.ts): the writing
 * connection commits with synchronous=OFF and the store flushes the WAL itself (fdatasync on the
 * thread pool) before it answers a batch; checkpoints flush the database file before the next batch.
 * The flush is injected here so the tests hold it and see what is answered when.
 */
import Database from 'better-sqlite3';
import { existsSync, statSync } from 'node:fs';
import type { FileHandle } from 'node:fs/promises';
import { join } from 'node:path';
import { afterEach, describe, expect, it } from 'vitest';
import { DB_FILE } from '../../src/server/db.js';
import { participant, tempDir } from '../../src/server/harness.js';
import { CHECKPOINT_BYTES, SqliteBackend } from '../../src/server/store-sqlite.js';
import { ResultsStore } from '../../src/server/store.js';

const cleanups: (() => unknown)[] = [];
afterEach(async () => {
  for (const c of cleanups.splice(0).reverse()) await c();
});

/** A flush the test releases by hand, recording which file (WAL or database) each call flushed. */
function heldSync(dir: string) {
  const calls: { file: 'wal' | 'db'; release: (err?: Error) => void }[] = [];
  const file = join(dir, DB_FILE);
  const sync = async (f: FileHandle) => {
    const ino = (await f.stat()).ino;
    const which = ino === statSync(`${file}-wal`).ino ? 'wal' : ino === statSync(file).ino ? 'db' : null;
    if (!which) throw new Error(`flush of an unknown file (inode ${ino})`);
    await new Promise<void>((resolve, reject) =>
      calls.push({ file: which, release: (err) => (err ? reject(err) : resolve()) }),
    );
  };
  return { calls, sync };
}

/** A store whose flushes the test releases ({@link heldSync}); closed after the test, flushes let through. */
function openHeld() {
  const t = tempDir('emoface-durable-');
  cleanups.push(t.cleanup);
  const held = heldSync(t.dir);
  const store = new ResultsStore(new SqliteBackend(t.dir, held.sync));
  cleanups.push(() => releaseAll(held.calls, store.close()));
  return { dir: t.dir, held, store };
}

function open(sync?: (f: FileHandle) => Promise<void>) {
  const t = tempDir('emoface-durable-');
  cleanups.push(t.cleanup);
  const backend = new SqliteBackend(t.dir, sync);
  const store = new ResultsStore(backend);
  cleanups.push(() => store.close());
  return { dir: t.dir, backend, store };
}

/** Resolves after the event loop has turned a few times (I/O, immediates). */
const turns = async (n = 5) => {
  for (let i = 0; i < n; i++) await new Promise((r) => setImmediate(r));
};

/** Lets every pending flush through, as they come, until `until` settles. */
async function releaseAll<T>(calls: { release: (err?: Error) => void }[], until: Promise<T>): Promise<T> {
  let done = false;
  void until.finally(() => (done = true)).catch(() => undefined);
  while (!done) {
    calls.splice(0).forEach((c) => c.release());
    await turns(1);
  }
  return until;
}

describe('SQLite: durable before answered, without blocking the event loop', () => {
  it('the writing connection leaves syncing and checkpoints to the store', () => {
    const { backend } = open();
    expect(backend.db.pragma('synchronous', { simple: true })).toBe(0); // OFF: the store flushes
    expect(backend.db.pragma('wal_autocheckpoint', { simple: true })).toBe(0);
    expect(backend.db.pragma('journal_mode', { simple: true })).toBe('wal');
  });

  it('a write is committed, then answered only after its WAL flush; the next batch runs meanwhile', async () => {
    const { dir, held, store } = openHeld();
    const p = participant('durable-1');
    let answered = false;
    const created = store.createSession(p.body).then((r) => ((answered = true), r));
    while (held.calls.length === 0) await turns(1);
    // committed (another connection sees the session) but not answered while the flush is held
    const reader = new Database(join(dir, DB_FILE), { readonly: true });
    cleanups.push(() => reader.close());
    const count = () => (reader.prepare('SELECT count(*) AS n FROM sessions').get() as { n: number }).n;
    expect(count()).toBe(1);
    expect(held.calls.map((c) => c.file)).toEqual(['wal']);
    await turns();
    expect(answered).toBe(false);
    // a second session's batch runs its statements while the first flush is still held
    const second = store.createSession(participant('durable-2').body);
    while (held.calls.length < 2) await turns(1);
    expect(count()).toBe(2);
    expect(answered).toBe(false);
    held.calls.shift()!.release();
    const { sessionId } = await created;
    expect(sessionId).toMatch(/\S/);
    held.calls.shift()!.release();
    await second;
  });

  it('a failed flush fails its batch (nothing of it acknowledged), and the store writes again after', async () => {
    const { held, store } = openHeld();
    const failing = store.createSession(participant('durable-3').body);
    while (held.calls.length === 0) await turns(1);
    held.calls.shift()!.release(Object.assign(new Error('EIO: i/o error, fdatasync'), { code: 'EIO' }));
    await expect(failing).rejects.toThrow(/EIO/);
    const again = await releaseAll(held.calls, store.createSession(participant('durable-4').body));
    expect(again.sessionId).toMatch(/\S/);
  });

  it(`past ${CHECKPOINT_BYTES / 1048576} MiB it checkpoints: WAL flushed, then the database file, before the next batch`, async () => {
    const t = tempDir('emoface-durable-');
    cleanups.push(t.cleanup);
    const files: ('wal' | 'db')[] = [];
    const dbFile = join(t.dir, DB_FILE);
    const sync = async (f: FileHandle) => {
      files.push((await f.stat()).ino === statSync(dbFile).ino ? 'db' : 'wal');
      await f.datasync();
    };
    const store = new ResultsStore(new SqliteBackend(t.dir, sync));
    const people = Array.from({ length: 90 }, (_, i) => participant(`durable-cp-${i}`));
    const before = statSync(dbFile).size;
    const ids = await Promise.all(people.map((p) => store.createSession(p.body)));
    await Promise.all(
      people.map(async (p, i) => {
        for (const tr of p.trials) await store.putTrial(ids[i]!.sessionId, tr.index, tr);
      }),
    );
    const stored = await store.storedBytes();
    expect(stored).toBeGreaterThan(CHECKPOINT_BYTES);
    // every database flush follows a WAL flush, and the pages reached the database file
    const dbAt = files.flatMap((f, i) => (f === 'db' ? [i] : []));
    expect(dbAt.length).toBeGreaterThanOrEqual(1);
    expect(dbAt.length).toBeLessThanOrEqual(Math.ceil(stored / CHECKPOINT_BYTES));
    for (const i of dbAt) expect(files[i - 1]).toBe('wal');
    expect(statSync(dbFile).size - before).toBeGreaterThan(CHECKPOINT_BYTES / 2);
    await store.close();
    // closed: the WAL checkpointed away with SQLite's own syncs; everything readable from the file
    expect(existsSync(`${dbFile}-wal`)).toBe(false);
    const again = new Database(dbFile, { readonly: true });
    const n = (again.prepare('SELECT count(*) AS n FROM trials').get() as { n: number }).n;
    again.close();
    expect(n).toBe(people.reduce((s, p) => s + p.trials.length, 0));
  });
});
