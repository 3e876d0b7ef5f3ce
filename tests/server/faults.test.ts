/**
 * Faults: a disk that fills up during writes (nothing acknowledged is lost, a clear 507, the server
 * recovers when space returns), and a corrupt or foreign database file at start (a clear error
 * naming the file, and the file left exactly as it was). kill -9 during writes: crash.test.ts.
 */
import Database from 'better-sqlite3';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterEach, describe, expect, it } from 'vitest';
import { DB_FILE, openDatabase } from '../../src/server/db.js';
import { ADMIN, call, createSession, participant, spawnServer, tempDir } from '../../src/server/harness.js';
import type { SqliteBackend } from '../../src/server/store-sqlite.js';
import { exportAll, startTest } from './helpers.js';

/** The SQLite connection of a test server (this file is SQLite's: vitest.config.ts). */
const sqlite = (s: { store: { backend: unknown } }) => (s.store.backend as SqliteBackend).db;

const cleanups: (() => unknown)[] = [];
afterEach(async () => {
  for (const c of cleanups.splice(0).reverse()) await c();
});
function fresh(): string {
  const t = tempDir('emoface-faults-');
  cleanups.push(t.cleanup);
  return t.dir;
}
const digest = (f: string) => createHash('sha256').update(readFileSync(f)).digest('hex');

describe('disk full during writes', { timeout: 60_000 }, () => {
  it('answers 507 disk_full, loses no acknowledged trial, and writes again once there is space', async () => {
    const server = await startTest({}, fresh());
    cleanups.push(() => server.close());
    const pages = sqlite(server).pragma('page_count', { simple: true }) as number;
    sqlite(server).pragma(`max_page_count = ${pages + 40}`); // a disk with ~160 KiB left
    const acked: string[] = [];
    let full: { status: number; json: Record<string, unknown> } | null = null;
    const parts: { sessionId: string; token: string; trials: ReturnType<typeof participant>['trials'] }[] =
      [];
    for (let s = 0; s < 40 && !full; s++) {
      const p = participant(`full-${s}`);
      const c = await call(server.url, 'POST', '/api/sessions', { body: p.body });
      if (c.status !== 201) {
        full = c;
        break;
      }
      const h = c.json as { sessionId: string; token: string };
      parts.push({ ...h, trials: p.trials });
      for (const t of p.trials.slice(0, 20)) {
        const r = await call(server.url, 'PUT', `/api/sessions/${h.sessionId}/trials/${t.index}`, {
          token: h.token,
          body: t,
        });
        if (r.status !== 201) {
          full = r;
          break;
        }
        acked.push(`${h.sessionId}/${t.index}`);
      }
    }
    expect(full, 'the disk filled up').not.toBeNull();
    expect(full!.status, JSON.stringify((server as unknown as { logs: string[] }).logs).slice(0, 1500)).toBe(
      507,
    );
    expect(full!.json.error).toBe('disk_full');
    expect(String(full!.json.message)).toMatch(/disk is full; nothing of this request was stored/);
    expect(acked.length).toBeGreaterThan(10);
    const storedKeys = (await exportAll(server.url)).results.flatMap((d, i) =>
      d.trials.map((t) => `${parts[i]!.sessionId}/${t.index}`),
    );
    expect(storedKeys).toEqual(acked);
    expect((await call(server.url, 'GET', '/api/health')).status).toBe(200);
    // space again: the refused trial goes through on retry
    sqlite(server).pragma('max_page_count = 1073741823');
    const last = parts[parts.length - 1]!;
    const next = last.trials.find((t) => !acked.includes(`${last.sessionId}/${t.index}`))!;
    const retry = await call(server.url, 'PUT', `/api/sessions/${last.sessionId}/trials/${next.index}`, {
      token: last.token,
      body: next,
    });
    expect(retry.status).toBe(201);
  });
});

describe('hostile sizes', { timeout: 60_000 }, () => {
  it('the three requests that used to make every CSV export run out of memory are refused; the exports answer', async () => {
    const server = await startTest({}, fresh());
    cleanups.push(() => server.close());
    const p = participant('hostile');
    const labels = Array.from({ length: 62_000 }, (_, i) => `l${i}`);
    const big = await call(server.url, 'POST', '/api/sessions', {
      body: { ...p.body, session: { ...p.body.session, labelOrder: labels } },
    });
    expect([400, 413]).toContain(big.status);
    const { sessionId, token } = await createSession(server.url, p.body);
    const long = 'x'.repeat(62_000);
    for (const [i, body] of [
      [0, { ...p.trials[0]!, condition: { ...p.trials[0]!.condition, head: long } }],
      [1, { ...p.trials[1]!, savedAt: long }],
    ] as const) {
      const r = await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/${i}`, { token, body });
      expect(r.status, r.text).toBe(400);
    }
    for (const path of ['/api/admin/export.csv', '/api/admin/export.json']) {
      const r = await call(server.url, 'GET', path, { token: ADMIN });
      expect(r.status).toBe(200);
      expect(r.text.length).toBeLessThan(100_000);
    }
  });
});

describe('a bad database file at start', { timeout: 60_000 }, () => {
  const cases: [string, (file: string) => void, RegExp][] = [
    ['a text file', (f) => writeFileSync(f, 'participant,rating\np1,5\n'), /is not an SQLite database/],
    [
      'another application’s SQLite database',
      (f) => {
        const db = new Database(f);
        db.exec(
          'CREATE TABLE invoices (id INTEGER PRIMARY KEY, total REAL); INSERT INTO invoices VALUES (1, 9.5);',
        );
        db.close();
      },
      /holds tables \(invoices\) but no emoface schema version/,
    ],
    [
      'an SQLite database with another application id',
      (f) => {
        const db = new Database(f);
        db.pragma('application_id = 1234');
        db.pragma('user_version = 1');
        db.close();
      },
      /belongs to another application \(application_id 1234/,
    ],
    [
      'an emoface database whose pages are corrupt',
      (f) => {
        const dir = join(f, '..');
        const db = openDatabase(dir);
        db.pragma('journal_mode = DELETE');
        db.close();
        const bytes = readFileSync(f);
        for (let i = 100; i < Math.min(bytes.length, 4096); i++) bytes[i] = (i * 37) & 0xff;
        writeFileSync(f, bytes);
      },
      /cannot be read as a database|is not an SQLite database|malformed/,
    ],
  ];
  for (const [what, make, message] of cases) {
    it(`${what}: a clear error naming the file, the file unchanged`, () => {
      const dir = fresh();
      const file = join(dir, DB_FILE);
      make(file);
      const before = digest(file);
      expect(() => openDatabase(dir)).toThrow(message);
      expect(() => openDatabase(dir)).toThrow(file);
      expect(digest(file)).toBe(before);
      expect(existsSync(`${file}-wal`)).toBe(false);
    });
  }

  it('npm start exits with that error and touches nothing', async () => {
    const dir = fresh();
    const file = join(dir, DB_FILE);
    writeFileSync(file, 'not a database');
    await expect(spawnServer(dir)).rejects.toThrow(
      /exited \(1\)[\s\S]*is not an SQLite database[\s\S]*did not change it/,
    );
    expect(readFileSync(file, 'utf8')).toBe('not a database');
  });

  it('a database of schema version 1 is migrated, keeping its data', async () => {
    const dir = fresh();
    const server = await startTest({}, dir);
    const p = participant('v1');
    const { sessionId, token } = await createSession(server.url, p.body);
    await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/0`, { token, body: p.trials[0] });
    await server.close();
    const db = new Database(join(dir, DB_FILE));
    db.exec('DROP INDEX sessions_by_time');
    db.pragma('user_version = 1');
    db.pragma('application_id = 0');
    db.close();
    const again = await startTest({}, dir);
    cleanups.push(() => again.close());
    expect(sqlite(again).pragma('user_version', { simple: true })).toBe(2);
    expect((await exportAll(again.url)).results[0]!.trials).toEqual([p.trials[0]]);
  });
});
