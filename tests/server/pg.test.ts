/**
 * The PostgreSQL store's own behaviour (vitest.config.ts runs this in the `postgres` project only):
 * its schema and migrations, the databases it refuses, and the rules that hold across processes
 * because the database enforces them (two stores on one database stand for two processes).
 */
import pg from 'pg';
import { afterEach, describe, expect, it } from 'vitest';
import { SCHEMA_VERSION } from '../../src/server/db.js';
import { call, createSession, participant } from '../../src/server/harness.js';
import { PgBackend } from '../../src/server/store-pg.js';
import { ResultsStore } from '../../src/server/store.js';
import { freshDatabase, startTest } from './helpers.js';

const cleanups: (() => Promise<unknown>)[] = [];
afterEach(async () => {
  for (const c of cleanups.splice(0).reverse()) await c();
});

async function sql(url: string, text: string, values: unknown[] = []) {
  const c = new pg.Client({ connectionString: url });
  await c.connect();
  try {
    return (await c.query(text, values)).rows as Record<string, unknown>[];
  } finally {
    await c.end();
  }
}

/** Bytes of JSON stored, counted from the tables themselves. */
async function countedBytes(url: string): Promise<number> {
  const [row] = await sql(
    url,
    `SELECT (SELECT coalesce(sum(octet_length(create_body) + octet_length(doc)), 0) FROM sessions)
          + (SELECT coalesce(sum(octet_length(body)), 0) FROM trials) AS n`,
  );
  return Number(row!.n);
}

/**
 * Holds the quota's usage row locked from a connection of its own, as a batch of another process
 * does while it commits: batches that reach their commit meanwhile wait there. `release` lets them go.
 */
async function holdUsageRow(url: string): Promise<{ release: (setBytes?: number) => Promise<void> }> {
  const c = new pg.Client({ connectionString: url });
  await c.connect();
  await c.query('BEGIN; SELECT bytes FROM emoface_usage WHERE id = 1 FOR UPDATE');
  return {
    /** Commits, after setting the count to `setBytes` if given (as another process's batch would). */
    release: async (setBytes?: number) => {
      if (setBytes !== undefined)
        await c.query('UPDATE emoface_usage SET bytes = $1 WHERE id = 1', [setBytes]);
      await c.query('COMMIT');
      await c.end();
    },
  };
}

/** Waits until `n` connections of the database wait for a lock (the batches at their commit). */
async function waitersOnLock(url: string, n: number): Promise<void> {
  for (const t0 = Date.now(); Date.now() - t0 < 20_000; await new Promise((r) => setTimeout(r, 20))) {
    const [row] = await sql(
      url,
      "SELECT count(*)::integer AS n FROM pg_stat_activity WHERE datname = current_database() AND wait_event_type = 'Lock'",
    );
    if (Number(row!.n) >= n) return;
  }
  throw new Error(`fewer than ${n} connections came to wait for the usage row in 20 s`);
}

async function open(url: string, maxBytes = Infinity): Promise<PgBackend> {
  const b = await PgBackend.open(url, maxBytes);
  cleanups.push(() => b.close());
  return b;
}

describe('PostgreSQL schema and migrations', () => {
  it('creates the current schema once, even when two processes start together', async () => {
    const url = await freshDatabase();
    await Promise.all([open(url), open(url), open(url)]);
    const meta = await sql(url, 'SELECT key, value FROM emoface_meta ORDER BY key');
    expect(meta).toEqual([
      { key: 'application', value: 'emoface' },
      { key: 'schema_version', value: String(SCHEMA_VERSION) },
    ]);
    const tables = (
      await sql(url, "SELECT tablename FROM pg_tables WHERE schemaname = 'public' ORDER BY 1")
    ).map((r) => r.tablename);
    expect(tables).toEqual(['emoface_meta', 'emoface_usage', 'sessions', 'trials']);
    const b = await open(url);
    const r = await b.pool.query('SHOW synchronous_commit');
    expect(r.rows[0].synchronous_commit).toBe('on');
  });

  it('migrates a version-1 database to the current version, keeping its data', async () => {
    const url = await freshDatabase();
    const b = await PgBackend.open(url);
    const store = new ResultsStore(b);
    const p = participant('pg-v1');
    const { sessionId } = await store.createSession(p.body);
    await store.putTrial(sessionId, 0, p.trials[0]!);
    await store.close();
    await sql(
      url,
      "DROP INDEX sessions_by_time; UPDATE emoface_meta SET value = '1' WHERE key = 'schema_version'",
    );
    const again = new ResultsStore(await open(url));
    expect(await sql(url, "SELECT value FROM emoface_meta WHERE key = 'schema_version'")).toEqual([
      { value: String(SCHEMA_VERSION) },
    ]);
    expect(
      await sql(url, "SELECT indexname FROM pg_indexes WHERE indexname = 'sessions_by_time'"),
    ).toHaveLength(1);
    const trials = [];
    for await (const s of again.exportSessions()) for await (const t of s.trials()) trials.push(t);
    expect(trials).toEqual([p.trials[0]]);
  });

  it('refuses, unchanged, a database of other tables, of another application, or of a newer schema', async () => {
    const other = await freshDatabase();
    await sql(
      other,
      'CREATE TABLE invoices (id integer PRIMARY KEY, total real); INSERT INTO invoices VALUES (1, 9.5)',
    );
    await expect(PgBackend.open(other)).rejects.toThrow(
      /holds tables \(invoices\) but no emoface schema version/,
    );
    expect(await sql(other, "SELECT tablename FROM pg_tables WHERE schemaname = 'public'")).toEqual([
      { tablename: 'invoices' },
    ]);

    const foreign = await freshDatabase();
    await sql(
      foreign,
      "CREATE TABLE emoface_meta (key text PRIMARY KEY, value text NOT NULL); INSERT INTO emoface_meta VALUES ('application', 'billing')",
    );
    await expect(PgBackend.open(foreign)).rejects.toThrow(
      /belongs to another application \(emoface_meta.application is "billing"\)/,
    );

    const newer = await freshDatabase();
    await (await PgBackend.open(newer)).close();
    await sql(newer, "UPDATE emoface_meta SET value = '7' WHERE key = 'schema_version'");
    await expect(PgBackend.open(newer)).rejects.toThrow(
      new RegExp(`has schema version 7; this server knows up to ${SCHEMA_VERSION}`),
    );
  });

  it('names the database, without its password, when it cannot connect', async () => {
    await expect(PgBackend.open('postgres://emoface:hunter2@127.0.0.1:1/nowhere')).rejects.toThrow(
      /could not connect to PostgreSQL at postgres:\/\/emoface:\*\*\*@127\.0\.0\.1:1\/nowhere \(EMOFACE_DATABASE_URL\)/,
    );
  });
});

describe('rules that hold across processes', { timeout: 60_000 }, () => {
  it('the same trial through two stores at once is stored once; a different body is a 409', async () => {
    const url = await freshDatabase();
    const [s1, s2] = [new ResultsStore(await open(url)), new ResultsStore(await open(url))];
    const p = participant('pg-race');
    const { sessionId } = await s1.createSession(p.body);
    for (const t of p.trials.slice(0, 20)) {
      const both = await Promise.all([
        s1.putTrial(sessionId, t.index, t),
        s2.putTrial(sessionId, t.index, t),
      ]);
      expect(both.map((r) => r.created).sort()).toEqual([false, true]);
    }
    const t = p.trials[20]!;
    const racing = await Promise.allSettled([
      s1.putTrial(sessionId, t.index, t),
      s2.putTrial(sessionId, t.index, { ...t, naturalness: t.naturalness === 1 ? 2 : 1 }),
    ]);
    expect(racing.filter((r) => r.status === 'fulfilled')).toHaveLength(1);
    const lost = racing.find((r) => r.status === 'rejected') as PromiseRejectedResult;
    expect(lost.reason).toMatchObject({ status: 409, code: 'conflict' });
    expect(await sql(url, 'SELECT count(*)::integer AS n FROM trials')).toEqual([{ n: 21 }]);
  });

  it('one Idempotency-Key through two stores at once creates one session', async () => {
    const url = await freshDatabase();
    const [s1, s2] = [new ResultsStore(await open(url)), new ResultsStore(await open(url))];
    const p = participant('pg-key');
    const [a, b] = await Promise.all([
      s1.createSession(p.body, 'same-key-0123456789'),
      s2.createSession(p.body, 'same-key-0123456789'),
    ]);
    expect(a.sessionId).toBe(b.sessionId);
    expect([a.created, b.created].sort()).toEqual([false, true]);
    expect(await sql(url, 'SELECT count(*)::integer AS n FROM sessions')).toEqual([{ n: 1 }]);
  });

  it('a completion in one process closes the session to new trials in the other', async () => {
    const url = await freshDatabase();
    const [s1, s2] = [new ResultsStore(await open(url)), new ResultsStore(await open(url))];
    const p = participant('pg-complete');
    const { sessionId } = await s1.createSession(p.body);
    await s2.putTrial(sessionId, 0, p.trials[0]!); // s2 caches the session
    await s1.completeSession(sessionId, undefined);
    await expect(s2.putTrial(sessionId, 1, p.trials[1]!)).rejects.toMatchObject({
      status: 409,
      code: 'session_completed',
    });
  });

  it('a batch’s trials go as one statement: the same index twice in it is stored once, a different body is a 409', async () => {
    const url = await freshDatabase();
    const store = new ResultsStore(await open(url));
    const [a, b] = [participant('pg-batch-a'), participant('pg-batch-b')];
    const sa = (await store.createSession(a.body)).sessionId;
    const sb = (await store.createSession(b.body)).sessionId;
    await store.putTrial(sb, 0, b.trials[0]!); // b's document is cached, a's is read in the batch
    const t = a.trials[0]!;
    const settled = await Promise.allSettled([
      store.putTrial(sa, t.index, t),
      store.putTrial(sa, t.index, t),
      store.putTrial(sa, t.index, { ...t, naturalness: t.naturalness === 1 ? 2 : 1 }),
      ...b.trials.slice(1, 6).map((x) => store.putTrial(sb, x.index, x)),
    ]);
    expect(store.maxBatch).toBeGreaterThanOrEqual(settled.length); // all in one batch
    expect(settled.map((r) => (r.status === 'fulfilled' ? r.value.created : r.reason.status))).toEqual([
      true,
      false,
      409,
      true,
      true,
      true,
      true,
      true,
    ]);
    const rows = await sql(url, 'SELECT session_id, idx, body FROM trials ORDER BY session_id, idx');
    expect(rows).toHaveLength(7);
    expect(rows.find((r) => r.session_id === sa)!.body).toBe(JSON.stringify(t));
  });

  it('trials sent together never pass the data quota', async () => {
    const url = await freshDatabase();
    const p = participant('pg-batch-quota');
    const probe = new ResultsStore(await open(url));
    const { sessionId } = await probe.createSession(p.body);
    await probe.putTrial(sessionId, 0, p.trials[0]!);
    const base = await probe.storedBytes();
    const next = p.trials.slice(1, 7);
    const sizes = next.map((t) => Buffer.byteLength(JSON.stringify(t)));
    // room for the first three of the six, not for the fourth
    const quota = base + sizes[0]! + sizes[1]! + sizes[2]! + Math.floor(sizes[3]! / 2);
    const store = new ResultsStore(await open(url, quota), undefined, quota);
    await store.putTrial(sessionId, 0, p.trials[0]!); // caches the document: the six go in one statement
    const settled = await Promise.allSettled(next.map((t) => store.putTrial(sessionId, t.index, t)));
    const created = settled.filter((r) => r.status === 'fulfilled').length;
    for (const r of settled)
      if (r.status === 'rejected') expect(r.reason).toMatchObject({ status: 507, code: 'quota_exceeded' });
    expect(created).toBeGreaterThanOrEqual(1);
    expect(created).toBeLessThan(6);
    const [row] = await sql(
      url,
      `SELECT (SELECT coalesce(sum(octet_length(create_body) + octet_length(doc)), 0) FROM sessions)
            + (SELECT coalesce(sum(octet_length(body)), 0) FROM trials) AS n`,
    );
    expect(Number(row!.n)).toBeLessThanOrEqual(quota);
    expect(await store.storedBytes()).toBe(Number(row!.n));
  });

  it('the data quota counts what every process stored (one usage row in the database)', async () => {
    const url = await freshDatabase();
    const quota = 64 * 1024;
    const stores = [
      new ResultsStore(await open(url, quota), undefined, quota),
      new ResultsStore(await open(url, quota), undefined, quota),
    ];
    let refused = 0;
    for (let i = 0; i < 20; i++) {
      const p = participant(`pg-quota-${i}`);
      try {
        const { sessionId } = await stores[i % 2]!.createSession(p.body);
        await Promise.all(p.trials.slice(0, 4).map((t, k) => stores[k % 2]!.putTrial(sessionId, t.index, t)));
      } catch (err) {
        expect(err).toMatchObject({ status: 507, code: 'quota_exceeded' });
        refused++;
      }
    }
    expect(refused).toBeGreaterThan(0);
    const [row] = await sql(
      url,
      `SELECT (SELECT coalesce(sum(octet_length(create_body) + octet_length(doc)), 0) FROM sessions)
            + (SELECT coalesce(sum(octet_length(body)), 0) FROM trials) AS n`,
    );
    expect(await stores[0]!.storedBytes()).toBe(Number(row!.n));
    expect(Number(row!.n)).toBeLessThanOrEqual(quota);
  });

  it('two processes racing at the quota: the commit-time check refuses the batch that would pass it, 507, nothing of it stored', async () => {
    const url = await freshDatabase();
    const p = participant('pg-quota-race');
    const setup = new ResultsStore(await open(url));
    const { sessionId } = await setup.createSession(p.body);
    await setup.putTrial(sessionId, 0, p.trials[0]!);
    const [a, b] = [p.trials[1]!, p.trials[2]!];
    const size = (t: typeof a) => Buffer.byteLength(JSON.stringify(t));
    // room for a or b, not both
    const quota =
      (await countedBytes(url)) + Math.max(size(a), size(b)) + Math.floor(Math.min(size(a), size(b)) / 2);
    const [s1, s2] = [
      new ResultsStore(await open(url, quota), undefined, quota),
      new ResultsStore(await open(url, quota), undefined, quota),
    ];
    await s1.putTrial(sessionId, 0, p.trials[0]!); // both cache the session: a trial is one statement
    await s2.putTrial(sessionId, 0, p.trials[0]!);
    // Both batches begin, check against the same stored bytes, insert their trial, and wait at commit.
    const lock = await holdUsageRow(url);
    const racing = Promise.allSettled([
      s1.putTrial(sessionId, a.index, a),
      s2.putTrial(sessionId, b.index, b),
    ]);
    await waitersOnLock(url, 2);
    await lock.release();
    const settled = await racing;
    expect(settled.filter((r) => r.status === 'fulfilled')).toHaveLength(1);
    const lost = settled.find((r) => r.status === 'rejected') as PromiseRejectedResult;
    expect(lost.reason).toMatchObject({ status: 507, code: 'quota_exceeded' });
    expect(String(lost.reason.message)).toContain('nothing of this request was stored');
    const won = settled[0]!.status === 'fulfilled' ? a : b;
    const rows = await sql(url, 'SELECT idx FROM trials ORDER BY idx');
    expect(rows.map((r) => r.idx)).toEqual([0, won.index]);
    const stored = await countedBytes(url);
    expect(stored).toBeLessThanOrEqual(quota);
    expect(await s1.storedBytes()).toBe(stored);
    // acknowledged data is kept and replays still answer; the loser's resend is refused by the check in the process
    expect(await s2.putTrial(sessionId, won.index, won)).toEqual({ created: false });
    const again = won === a ? b : a;
    await expect(s1.putTrial(sessionId, again.index, again)).rejects.toMatchObject({ status: 507 });
    expect(await countedBytes(url)).toBe(stored);
  });

  it('over HTTP: a trial whose batch the commit-time check refuses is answered 507 quota_exceeded, and is not stored', async () => {
    const url = await freshDatabase();
    const server = await startTest({ databaseUrl: url, maxDataMb: 1 });
    cleanups.push(() => server.cleanup());
    const p = participant('pg-quota-http');
    const { sessionId, token } = await createSession(server.url, p.body);
    const put = (i: number) =>
      call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/${i}`, { token, body: p.trials[i] });
    expect((await put(0)).status).toBe(201);
    // The batch of trial 1 fits the count it read at BEGIN; meanwhile "another process" fills the
    // quota to 10 bytes short, and commits just before this batch books its bytes.
    const lock = await holdUsageRow(url);
    const refused = put(1);
    await waitersOnLock(url, 1);
    await lock.release(1048576 - 10);
    const r = await refused;
    expect(r.status).toBe(507);
    expect(r.json.error).toBe('quota_exceeded');
    expect(String(r.json.message)).toContain('EMOFACE_MAX_DATA_MB');
    expect(String(r.json.message)).toContain('nothing of this request was stored');
    expect((await sql(url, 'SELECT idx FROM trials ORDER BY idx')).map((row) => row.idx)).toEqual([0]);
    // the resend is refused by the server's own check now; a replay of what is stored still answers
    expect((await put(1)).status).toBe(507);
    expect((await put(0)).status).toBe(200);
    expect((await call(server.url, 'GET', '/api/health')).status).toBe(200);
  });

  it('two batches in flight in one process: each counts the other’s reservation, so only the write that does not fit is refused', async () => {
    const url = await freshDatabase();
    const p = participant('pg-quota-flight');
    const setup = new ResultsStore(await open(url));
    const { sessionId } = await setup.createSession(p.body);
    await setup.putTrial(sessionId, 0, p.trials[0]!);
    const [a, b] = [p.trials[1]!, p.trials[2]!];
    const size = (t: typeof a) => Buffer.byteLength(JSON.stringify(t));
    const quota = (await countedBytes(url)) + size(a) + Math.floor(size(b) / 2);
    const store = new ResultsStore(await open(url, quota), undefined, quota);
    await store.putTrial(sessionId, 0, p.trials[0]!);
    const lock = await holdUsageRow(url);
    const first = store.putTrial(sessionId, a.index, a); // batch 1: reserves a, waits at its commit
    await waitersOnLock(url, 1);
    // batch 2, beside it: b does not fit beside a's reservation; the replay of trial 0 is answered
    const second = Promise.allSettled([
      store.putTrial(sessionId, b.index, b),
      store.putTrial(sessionId, 0, p.trials[0]!),
    ]);
    const settledEarly = await Promise.race([
      second,
      new Promise((r) => setTimeout(() => r('waiting'), 500)),
    ]);
    await lock.release();
    expect(await first).toEqual({ created: true });
    const [refused, replay] = await second;
    expect(settledEarly).not.toBe('waiting'); // batch 2 did not need batch 1's commit to decide
    expect(refused).toMatchObject({ status: 'rejected', reason: { status: 507, code: 'quota_exceeded' } });
    expect(replay).toEqual({ status: 'fulfilled', value: { created: false } });
    expect((await sql(url, 'SELECT idx FROM trials ORDER BY idx')).map((r) => r.idx)).toEqual([0, a.index]);
    expect(await store.storedBytes()).toBe(await countedBytes(url));
  });
});

describe('query plans as the tables grow', { timeout: 60_000 }, () => {
  it('a batch finds stored trials by their key, not by reading the whole table, however it grew after the server started', async () => {
    const url = await freshDatabase();
    const store = new ResultsStore(await open(url));
    const people = Array.from({ length: 20 }, (_, i) => participant(`pg-plan-${i}`));
    const ids: string[] = [];
    for (const p of people) ids.push((await store.createSession(p.body)).sessionId);
    // one batch per trial index: the 20 sessions' trials sent together
    const batch = (k: number) =>
      Promise.all(people.map((p, i) => store.putTrial(ids[i]!, p.trials[k]!.index, p.trials[k]!)));
    // while the table is small: more executions than PostgreSQL's plan cache needs to settle on a
    // generic plan (five), which it would keep reusing however the table grows
    for (let k = 0; k < 12; k++) await batch(k);
    // the table grows by far more than the server wrote (another process, a restore), not analyzed
    const rows = 20_000;
    await sql(
      url,
      `INSERT INTO sessions (id, create_body, doc, protocol_id, participant_id, planned_trials, created_at)
       VALUES ('bulk', '{}', '{}', 'p', 'bulk', ${rows}, '2026-01-01T00:00:00.000Z')`,
    );
    await sql(
      url,
      `INSERT INTO trials SELECT 'bulk', g, repeat('x', 200), '2026-01-01T00:00:00.000Z' FROM generate_series(0, ${rows - 1}) g`,
    );
    for (let k = 12; k < 24; k++) await batch(k);
    await store.close(); // the pooled connections end, and report what they read
    const inserted = rows + 24 * people.length;
    let stat: Record<string, unknown> | undefined;
    for (const t0 = Date.now(); Date.now() - t0 < 20_000; await new Promise((r) => setTimeout(r, 100))) {
      [stat] = await sql(
        url,
        "SELECT n_tup_ins::integer AS ins, seq_tup_read::integer AS read FROM pg_stat_user_tables WHERE relname = 'trials'",
      );
      if (stat!.ins === inserted) break;
    }
    expect(stat!.ins).toBe(inserted);
    // a generic plan's sequential scan would read all 20,000 rows in each of the last 12 batches
    expect(stat!.read).toBeLessThan(rows);
  });
});
