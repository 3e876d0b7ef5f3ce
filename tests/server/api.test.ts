import { readFileSync } from 'node:fs';
import { afterEach, describe, expect, it } from 'vitest';
import { ROUTES } from '../../src/server/api.js';
import { CSV_COLUMNS } from '../../src/server/export.js';
import { ADMIN, call, createSession, participant } from '../../src/server/harness.js';
import { exportAll, exportValidator, startTest, STORE } from './helpers.js';

let server: Awaited<ReturnType<typeof startTest>> | undefined;
afterEach(async () => {
  await server?.cleanup();
  server = undefined;
});

describe(`results API on a real ${STORE} database`, { timeout: 30_000 }, () => {
  it('runs a whole session: create, every trial, complete; the export is the simulated document', async () => {
    server = await startTest();
    const p = participant('api-p1');
    const { sessionId, token } = await createSession(server.url, p.body);
    expect(sessionId).toMatch(/^[0-9a-f-]{36}$/);
    expect(token).toMatch(/^[A-Za-z0-9_-]{43}$/);
    for (const t of p.trials) {
      const r = await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/${t.index}`, {
        token,
        body: t,
      });
      expect(r.status, r.text).toBe(201);
      expect(r.json).toEqual({ sessionId, index: t.index, stored: true });
    }
    const done = await call(server.url, 'POST', `/api/sessions/${sessionId}/complete`, {
      token,
      body: { completedAt: p.doc.session.completedAt },
    });
    expect(done.status).toBe(200);
    expect(done.json).toEqual({ sessionId, completedAt: p.doc.session.completedAt, trials: p.trials.length });

    const exp = await exportAll(server.url);
    const validate = exportValidator();
    expect(validate(exp), JSON.stringify(validate.errors)).toBe(true);
    expect(exp.schemaVersion).toBe('emoface-results-export/1');
    expect(exp.results).toEqual([p.doc]);
  });

  it('PUT is idempotent: the same trial again is a no-op 200, a different body is a 409 naming the index', async () => {
    server = await startTest();
    const p = participant('api-p2');
    const { sessionId, token } = await createSession(server.url, p.body);
    const t = p.trials[0]!;
    const path = `/api/sessions/${sessionId}/trials/0`;
    expect((await call(server.url, 'PUT', path, { token, body: t })).status).toBe(201);
    const again = await call(server.url, 'PUT', path, { token, body: t });
    expect(again.status).toBe(200);
    expect(again.json.stored).toBe(false);
    // The same content with keys in another order is the same trial.
    const reordered = Object.fromEntries(Object.entries(t).reverse());
    expect((await call(server.url, 'PUT', path, { token, body: reordered })).status).toBe(200);
    const changed = await call(server.url, 'PUT', path, {
      token,
      body: { ...t, naturalness: t.naturalness === 1 ? 2 : 1 },
    });
    expect(changed.status).toBe(409);
    expect(changed.json).toMatchObject({ error: 'conflict', field: '/index' });
    const exp = await exportAll(server.url);
    expect(exp.results[0]!.trials).toEqual([t]);
  });

  it('completing is idempotent and closes the session to new trials (identical resends still succeed)', async () => {
    server = await startTest();
    const p = participant('api-p3');
    const { sessionId, token } = await createSession(server.url, p.body);
    const put = (i: number) =>
      call(server!.url, 'PUT', `/api/sessions/${sessionId}/trials/${i}`, { token, body: p.trials[i] });
    expect((await put(0)).status).toBe(201);
    const first = await call(server.url, 'POST', `/api/sessions/${sessionId}/complete`, { token });
    expect(first.status).toBe(200);
    const second = await call(server.url, 'POST', `/api/sessions/${sessionId}/complete`, {
      token,
      body: { completedAt: '2030-01-01T00:00:00.000Z' },
    });
    expect(second.json.completedAt).toBe(first.json.completedAt);
    expect((await put(0)).status).toBe(200);
    const late = await put(1);
    expect(late.status).toBe(409);
    expect(late.json.error).toBe('session_completed');
  });

  it('an Idempotency-Key makes session creation safe to retry', async () => {
    server = await startTest();
    const p = participant('api-p4');
    const headers = { 'idempotency-key': 'k'.repeat(20) + '-abc' };
    const a = await call(server.url, 'POST', '/api/sessions', { body: p.body, headers });
    const b = await call(server.url, 'POST', '/api/sessions', { body: p.body, headers });
    expect(a.status).toBe(201);
    expect(b.status).toBe(200);
    expect(b.json).toEqual(a.json);
    const other = participant('api-p5');
    const c = await call(server.url, 'POST', '/api/sessions', { body: other.body, headers });
    expect(c.status).toBe(409);
    expect(c.json.field).toBe('Idempotency-Key');
    const list = await call(server.url, 'GET', '/api/admin/sessions', { token: ADMIN });
    expect((list.json.sessions as unknown[]).length).toBe(1);
  });

  it('lists sessions for the admin with trial counts', async () => {
    server = await startTest();
    const p = participant('api-p6');
    const { sessionId, token } = await createSession(server.url, p.body);
    await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/0`, { token, body: p.trials[0] });
    const r = await call(server.url, 'GET', '/api/admin/sessions', { token: ADMIN });
    expect(r.status).toBe(200);
    expect(r.json.sessions).toEqual([
      {
        sessionId,
        protocolId: 'broekens2010',
        participantId: 'api-p6',
        clientSessionId: 'sim-api-p6',
        createdAt: expect.any(String),
        completedAt: null,
        trials: 1,
        plannedTrials: p.trials.length,
      },
    ]);
  });

  it('exports tidy CSV: one row per trial × label, in on-screen label order', async () => {
    server = await startTest();
    const p = participant('api-p7');
    const { sessionId, token } = await createSession(server.url, p.body);
    for (const t of p.trials.slice(0, 3))
      await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/${t.index}`, { token, body: t });
    const r = await call(server.url, 'GET', '/api/admin/export.csv', { token: ADMIN });
    expect(r.status).toBe(200);
    expect(r.headers.get('content-type')).toMatch(/^text\/csv/);
    const lines = r.text.trimEnd().split('\r\n');
    expect(lines[0]).toBe(CSV_COLUMNS.join(','));
    const labels = p.doc.session.labelOrder;
    expect(lines.length).toBe(1 + 3 * labels.length);
    const rows = lines
      .slice(1)
      .map((l) => Object.fromEntries(l.split(',').map((v, i) => [CSV_COLUMNS[i], v])));
    const t1 = p.trials[1]!;
    const second = rows.slice(labels.length, 2 * labels.length);
    expect(second.map((row) => row.label)).toEqual(labels);
    expect(second[0]).toMatchObject({
      server_session_id: sessionId,
      session_id: 'sim-api-p7',
      participant_id: 'api-p7',
      protocol_id: 'broekens2010',
      trial_index: '1',
      practice: String(t1.practice),
      condition_id: String(t1.conditionId),
      expression: t1.expression,
      label: labels[0],
      label_position: '1',
      rating: String(t1.ratings[labels[0]!]),
      naturalness: String(t1.naturalness),
      completed_at: '',
    });
  });

  it('restarts cleanly on the same data: trials, tokens and the admin token survive', async () => {
    const first = await startTest({ adminToken: undefined });
    const p = participant('api-p8');
    const { sessionId, token } = await createSession(first.url, p.body);
    await call(first.url, 'PUT', `/api/sessions/${sessionId}/trials/0`, { token, body: p.trials[0] });
    expect(first.admin.source).toBe('generated');
    const adminToken = first.admin.token;
    if (STORE === 'sqlite') expect(readFileSync(first.admin.path!, 'utf8').trim()).toBe(adminToken);
    else expect(first.admin.path).toMatch(/^table emoface_meta of postgres:/);
    await first.close();
    server = await startTest({ adminToken: undefined }, first.dataDir);
    expect(server.admin).toMatchObject({ source: 'file', token: adminToken });
    const r = await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/1`, {
      token,
      body: p.trials[1],
    });
    expect(r.status).toBe(201);
    const exp = await call(server.url, 'GET', '/api/admin/export.json', { token: adminToken });
    expect((exp.json.results as { trials: unknown[] }[])[0]!.trials).toEqual(p.trials.slice(0, 2));
    const cleanupBoth = server.cleanup;
    server.cleanup = async () => {
      await cleanupBoth();
      await first.cleanup().catch(() => undefined);
    };
  });

  it('the admin reads the server’s own measurements, a window at a time', async () => {
    server = await startTest();
    expect((await call(server.url, 'GET', '/api/admin/metrics')).status).toBe(401);
    await call(server.url, 'GET', '/api/admin/metrics', { token: ADMIN }); // the next window starts
    const p = participant('api-metrics');
    const { sessionId, token } = await createSession(server.url, p.body);
    for (const t of p.trials.slice(0, 3))
      await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/${t.index}`, { token, body: t });
    const r = await call(server.url, 'GET', '/api/admin/metrics', { token: ADMIN });
    expect(r.status).toBe(200);
    const m = r.json as {
      routes: Record<string, { count: number; p50Ms: number; p99Ms: number; maxMs: number }>;
      eventLoopDelay: { count: number; p99Ms: number };
      gc: { count: number };
      seconds: number;
    };
    expect(Object.keys(m.routes).sort()).toEqual([
      'GET /api/admin/metrics',
      'POST /api/sessions',
      'PUT /api/sessions/{id}/trials/{index}',
    ]);
    const put = m.routes['PUT /api/sessions/{id}/trials/{index}']!;
    expect(put.count).toBe(3);
    expect(put.p50Ms).toBeGreaterThan(0);
    expect(put.p50Ms).toBeLessThanOrEqual(put.p99Ms);
    expect(put.p99Ms).toBeLessThanOrEqual(put.maxMs);
    expect(m.seconds).toBeGreaterThan(0);
    expect(m.eventLoopDelay.p99Ms).toBeGreaterThanOrEqual(0);
    const again = await call(server.url, 'GET', '/api/admin/metrics', { token: ADMIN });
    expect(Object.keys((again.json as typeof m).routes)).toEqual(['GET /api/admin/metrics']);
  });

  it('documents every route in openapi.json, served at /api/openapi.json', async () => {
    server = await startTest();
    const r = await call(server.url, 'GET', '/api/openapi.json');
    expect(r.status).toBe(200);
    const doc = r.json as { openapi: string; paths: Record<string, Record<string, unknown>> };
    expect(doc.openapi).toBe('3.1.0');
    const documented = Object.entries(doc.paths).flatMap(([path, ops]) =>
      Object.keys(ops).map((m) => `${m.toUpperCase()} ${path.replace(/\{[^}]+\}/g, 'x.json')}`),
    );
    for (const route of ROUTES) {
      const hit = documented.find((d) => {
        const [m, p] = d.split(' ');
        return m === route.method && route.pattern.test(p!);
      });
      expect(hit, `${route.method} ${route.pattern} is not in openapi.json`).toBeDefined();
    }
    expect(documented.length).toBe(ROUTES.length);
    const schema = await call(server.url, 'GET', '/api/schemas/results.schema.json');
    expect(schema.json.$id).toBe('https://emoface.dev/schemas/results.schema.json');
  });
});
