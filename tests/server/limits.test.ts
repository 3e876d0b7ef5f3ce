/**
 * Limits with clear errors (sessions per client per hour, the data quota, connections per client),
 * the paginated admin list, and exports that stream with backpressure from one snapshot.
 */
import { Socket } from 'node:net';
import { PassThrough } from 'node:stream';
import type { ServerResponse } from 'node:http';
import { afterEach, describe, expect, it } from 'vitest';
import { ADMIN, call, createSession, participant } from '../../src/server/harness.js';
import { streamChunks } from '../../src/server/stream.js';
import { exportAll, exportValidator, startTest } from './helpers.js';

let server: Awaited<ReturnType<typeof startTest>> | undefined;
afterEach(async () => {
  await server?.cleanup();
  server = undefined;
});

describe('sessions per client per hour', { timeout: 30_000 }, () => {
  it('answers 429 too_many_sessions past the limit; idempotent replays do not count', async () => {
    server = await startTest({ sessionsPerHour: 3 });
    const headers = { 'idempotency-key': 'replay-key-0123456789' };
    const first = await call(server.url, 'POST', '/api/sessions', { body: participant('h0').body, headers });
    expect(first.status).toBe(201);
    for (let i = 0; i < 3; i++)
      expect(
        (await call(server.url, 'POST', '/api/sessions', { body: participant('h0').body, headers })).status,
      ).toBe(200);
    expect((await call(server.url, 'POST', '/api/sessions', { body: participant('h1').body })).status).toBe(
      201,
    );
    expect((await call(server.url, 'POST', '/api/sessions', { body: participant('h2').body })).status).toBe(
      201,
    );
    const over = await call(server.url, 'POST', '/api/sessions', { body: participant('h3').body });
    expect(over.status).toBe(429);
    expect(over.json.error).toBe('too_many_sessions');
    expect(String(over.json.message)).toContain('EMOFACE_SESSIONS_PER_HOUR');
    expect(Number(over.headers.get('retry-after'))).toBeGreaterThan(60); // an hour's refill: 1200 s per session
    // writing trials to the sessions it has is not limited by it
    const { sessionId, token } = first.json as { sessionId: string; token: string };
    const p = participant('h0');
    const put = await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/0`, {
      token,
      body: p.trials[0],
    });
    expect(put.status).toBe(201);
  });
});

describe('data quota (EMOFACE_MAX_DATA_MB)', { timeout: 60_000 }, () => {
  it('answers 507 once the quota is reached, stores nothing of the refused writes, keeps all acknowledged data', async () => {
    server = await startTest({ maxDataMb: 1 });
    const acked: { index: number; sessionId: string }[] = [];
    const refused: number[] = [];
    let n = 0;
    // ~8 KB per session document and ~1.5 KB per trial: 1 MiB fills after some 40 sessions of 10 trials
    outer: for (let s = 0; s < 200; s++) {
      const p = participant(`quota-${s}`);
      const c = await call(server.url, 'POST', '/api/sessions', { body: p.body });
      if (c.status === 507) {
        expect(c.json.error).toBe('quota_exceeded');
        expect(String(c.json.message)).toContain('EMOFACE_MAX_DATA_MB');
        refused.push(-1);
        break;
      }
      expect(c.status).toBe(201);
      const { sessionId, token } = c.json as { sessionId: string; token: string };
      for (let i = 0; i < 10; i++) {
        const r = await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/${i}`, {
          token,
          body: p.trials[i],
        });
        if (r.status === 507) {
          refused.push(i);
          break outer;
        }
        expect(r.status).toBe(201);
        acked.push({ sessionId, index: i });
        n++;
      }
    }
    expect(refused.length).toBe(1);
    expect(n).toBeGreaterThan(100);
    expect(await server.store.storedBytes()).toBeLessThanOrEqual(1024 * 1024);
    const exp = await exportAll(server.url);
    const stored = exp.results.flatMap((d) => d.trials.map((t) => t.index));
    expect(stored.length).toBe(acked.length);
    // the server keeps answering reads, and refuses further writes with the same clear error
    expect((await call(server.url, 'GET', '/api/health')).status).toBe(200);
    expect((await call(server.url, 'POST', '/api/sessions', { body: participant('late').body })).status).toBe(
      507,
    );
  });
});

describe('connections per client', { timeout: 30_000 }, () => {
  it('answers 503 too_many_connections past the cap and serves again once connections close', async () => {
    server = await startTest({ maxConnectionsPerClient: 3 });
    const url = new URL(server.url);
    const open = await Promise.all(
      Array.from(
        { length: 3 },
        () =>
          new Promise<Socket>((resolve) => {
            const s = new Socket();
            s.connect(Number(url.port), url.hostname, () => resolve(s));
          }),
      ),
    );
    await new Promise((r) => setTimeout(r, 100));
    const over = await call(server.url, 'GET', '/api/health');
    expect(over.status).toBe(503);
    expect(over.json.error).toBe('too_many_connections');
    expect(String(over.json.message)).toContain('EMOFACE_MAX_CONNECTIONS');
    for (const s of open) s.destroy();
    await new Promise((r) => setTimeout(r, 200));
    expect((await call(server.url, 'GET', '/api/health')).status).toBe(200);
  });
});

describe('admin session list', { timeout: 60_000 }, () => {
  it('paginates oldest first with a cursor; limit and after are checked', async () => {
    server = await startTest();
    const ids: string[] = [];
    for (let i = 0; i < 7; i++)
      ids.push((await createSession(server.url, participant(`page-${i}`).body)).sessionId);
    const seen: string[] = [];
    let after: string | null = null;
    let pages = 0;
    do {
      const q: string = `/api/admin/sessions?limit=3${after ? `&after=${after}` : ''}`;
      const r = await call(server.url, 'GET', q, { token: ADMIN });
      expect(r.status).toBe(200);
      expect(r.json.total).toBe(7);
      const page = r.json.sessions as { sessionId: string }[];
      expect(page.length).toBeLessThanOrEqual(3);
      seen.push(...page.map((s) => s.sessionId));
      after = r.json.next as string | null;
      pages++;
    } while (after !== null);
    expect(pages).toBe(3);
    expect(seen).toEqual(ids);
    const def = await call(server.url, 'GET', '/api/admin/sessions', { token: ADMIN });
    expect((def.json.sessions as unknown[]).length).toBe(7);
    expect(def.json.next).toBeNull();
    for (const bad of [
      'limit=0',
      'limit=1001',
      'limit=x',
      'after=nope',
      `after=${'0'.repeat(8)}-0000-0000-0000-${'0'.repeat(12)}`,
    ]) {
      const r = await call(server.url, 'GET', `/api/admin/sessions?${bad}`, { token: ADMIN });
      expect(r.status, bad).toBe(400);
      expect(['limit', 'after']).toContain(r.json.field);
    }
  });
});

describe('streaming exports', { timeout: 60_000 }, () => {
  it('streamChunks waits for drain: a stalled client stops the export pulling rows', async () => {
    const sink = new PassThrough({ highWaterMark: 1024 });
    let pulled = 0;
    function* chunks() {
      for (let i = 0; i < 10_000; i++) {
        pulled++;
        yield 'x'.repeat(1000);
      }
    }
    const done = streamChunks(sink as unknown as ServerResponse, chunks());
    await new Promise((r) => setTimeout(r, 100));
    expect(pulled).toBeLessThan(50); // nobody reads: a few chunks fill the buffer, then it waits
    let read = 0;
    sink.on('data', (c: Buffer) => (read += c.length));
    await done;
    expect(pulled).toBe(10_000);
    expect(read).toBe(10_000 * 1000);
  });

  it('a client that goes away ends the export and its snapshot', async () => {
    const sink = new PassThrough({ highWaterMark: 1024 });
    let closed = false;
    function* chunks() {
      try {
        for (;;) yield 'y'.repeat(1000);
      } finally {
        closed = true;
      }
    }
    const done = streamChunks(sink as unknown as ServerResponse, chunks());
    await new Promise((r) => setTimeout(r, 50));
    sink.destroy();
    expect(await done).toBe(false);
    expect(closed).toBe(true);
  });

  it('JSON and CSV exports stream every session from one snapshot, valid under the export schema', async () => {
    server = await startTest();
    const docs = [];
    for (let i = 0; i < 5; i++) {
      const p = participant(`stream-${i}`);
      const { sessionId, token } = await createSession(server.url, p.body);
      for (let t = 0; t < i; t++)
        await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/${t}`, { token, body: p.trials[t] });
      docs.push({ ...p.body, trials: p.trials.slice(0, i) });
    }
    const exp = await exportAll(server.url);
    const validate = exportValidator();
    expect(validate(exp), JSON.stringify(validate.errors)).toBe(true);
    expect(exp.results).toEqual(docs);
    const csv = await call(server.url, 'GET', '/api/admin/export.csv', { token: ADMIN });
    const rows = csv.text.trim().split('\r\n');
    expect(rows.length).toBe(1 + (0 + 1 + 2 + 3 + 4) * 10);
  });
});
