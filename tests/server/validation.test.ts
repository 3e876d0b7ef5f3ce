import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { ADMIN, call, createSession, participant } from '../../src/server/harness.js';
import { exportAll, startTest } from './helpers.js';

let server: Awaited<ReturnType<typeof startTest>>;
const p = participant('bad-input');
const other = participant('bad-input-other');
let sid: string;
let token: string;
let otherSid: string;
let otherToken: string;

beforeAll(async () => {
  server = await startTest();
  ({ sessionId: sid, token } = await createSession(server.url, p.body));
  ({ sessionId: otherSid, token: otherToken } = await createSession(server.url, other.body));
});
afterAll(() => server.cleanup());

/** Nothing of a rejected request may be stored: the export must stay as it was. */
async function expectUnchanged(before: unknown): Promise<void> {
  expect(await exportAll(server.url)).toMatchObject({ results: (before as { results: unknown }).results });
}

const trial = p.trials[0]!;
const put = (
  body: unknown,
  o: { token?: string; index?: string; session?: string; headers?: Record<string, string> } = {},
) =>
  call(server.url, 'PUT', `/api/sessions/${o.session ?? sid}/trials/${o.index ?? '0'}`, {
    token: o.token ?? token,
    body,
    ...(o.headers ? { headers: o.headers } : {}),
  });

describe('bad trial bodies get a 400 naming the field, and nothing is stored', { timeout: 30_000 }, () => {
  const cases: [string, unknown, string][] = [
    ['a rating as a string', { ...trial, naturalness: '5' }, '/naturalness'],
    ['a missing field', (({ ratings: _r, ...rest }) => rest)(trial), '/ratings'],
    ['an unknown field', { ...trial, extra: 1 }, '/extra'],
    ['a rating out of range', { ...trial, ratings: { ...trial.ratings, joy: 12 } }, '/ratings/joy'],
    [
      'a view not in the enum',
      { ...trial, condition: { ...trial.condition, view: 'top' } },
      '/condition/view',
    ],
    ['a bad date-time', { ...trial, savedAt: 'yesterday' }, '/savedAt'],
    ['an index that differs from the path', { ...trial, index: 1 }, '/index'],
    ['an array instead of an object', [trial], '/'],
    ['null', null, '/'],
  ];
  for (const [what, body, field] of cases) {
    it(what, async () => {
      const before = await exportAll(server.url);
      const r = await put(body);
      expect(r.status, r.text).toBe(400);
      expect(r.json.error).toBe('validation');
      expect(r.json.field).toBe(field);
      expect(String(r.json.message)).toContain(field);
      await expectUnchanged(before);
    });
  }

  it('an index beyond the planned trials', async () => {
    const r = await put({ ...trial, index: 61 }, { index: '61' });
    expect(r.status).toBe(400);
    expect(r.json).toMatchObject({ field: '/index' });
    expect(String(r.json.message)).toContain('61 trials');
  });

  it('a path index that is not a number', async () => {
    const r = await put(trial, { index: 'abc' });
    expect(r).toMatchObject({ status: 400, json: { field: 'index' } });
  });

  it('malformed JSON, a wrong content type, an empty body', async () => {
    expect((await put('{"index": 0,')).json).toMatchObject({ error: 'invalid_json' });
    const text = await put(JSON.stringify(trial), { headers: { 'content-type': 'text/plain' } });
    expect(text.status).toBe(415);
    const empty = await call(server.url, 'PUT', `/api/sessions/${sid}/trials/0`, { token });
    expect(empty).toMatchObject({ status: 400, json: { error: 'validation', field: '/' } });
  });

  it('a huge payload is refused with 413 before it is parsed', async () => {
    const before = await exportAll(server.url);
    const huge = {
      ...trial,
      shows: Array.from({ length: 900 }, () => ({ ...trial.shows[0]!, startMs: 1e300 })),
    };
    const r = await put(huge);
    expect(r.status).toBe(413);
    expect(r.json.error).toBe('payload_too_large');
    // 20 MB: the server does not read it all; the client sees a 413 or a closed connection.
    const giant = await put('"' + 'x'.repeat(20 * 1024 * 1024) + '"').catch((e: Error) => e);
    if (!(giant instanceof Error)) expect(giant.status).toBe(413);
    await expectUnchanged(before);
    expect((await put(trial)).status).toBe(201); // the server is fine afterwards
  });
});

describe('tokens: a participant writes only its own session and reads nothing', { timeout: 30_000 }, () => {
  it('no token is a 401, a wrong token or another session’s token a 403', async () => {
    const before = await exportAll(server.url);
    const t = p.trials[2]!;
    const none = await call(server.url, 'PUT', `/api/sessions/${sid}/trials/2`, { body: t });
    expect(none.status).toBe(401);
    expect(none.headers.get('www-authenticate')).toBe('Bearer');
    expect((await put(t, { index: '2', token: 'x'.repeat(43) })).status).toBe(403);
    expect((await put(t, { index: '2', token: otherToken })).status).toBe(403);
    expect((await put(other.trials[2], { index: '2', session: otherSid, token })).status).toBe(403);
    const complete = await call(server.url, 'POST', `/api/sessions/${otherSid}/complete`, { token });
    expect(complete.status).toBe(403);
    expect((await put(t, { index: '2', session: 'not-a-session', token })).status).toBe(403);
    await expectUnchanged(before);
  });

  it('admin routes refuse participant tokens, wrong tokens and no token', async () => {
    for (const path of ['/api/admin/sessions', '/api/admin/export.json', '/api/admin/export.csv']) {
      expect((await call(server.url, 'GET', path)).status).toBe(401);
      expect((await call(server.url, 'GET', path, { token })).status).toBe(403);
      expect((await call(server.url, 'GET', path, { token: ADMIN + 'x' })).status).toBe(403);
      expect((await call(server.url, 'GET', path, { token: ADMIN.slice(0, -1) })).status).toBe(403);
      expect((await call(server.url, 'GET', path, { token: ADMIN })).status).toBe(200);
    }
  });

  it('there is no route a participant could read from', async () => {
    for (const path of [`/api/sessions/${sid}`, `/api/sessions/${sid}/trials/0`, '/api/sessions']) {
      const r = await call(server.url, 'GET', path, { token });
      expect([404, 405]).toContain(r.status);
      expect(r.text).not.toContain(p.body.participant.id);
    }
  });
});

describe('bad session-create bodies', { timeout: 30_000 }, () => {
  const cases: [string, unknown, string][] = [
    ['no protocol', { ...p.body, protocol: undefined }, '/protocol'],
    [
      'an invalid protocol',
      { ...p.body, protocol: { ...p.body.protocol, timing: { onset: -1, hold: 0.3, decay: 0.3 } } },
      '/protocol/timing/onset',
    ],
    ['a participant id of the wrong type', { ...p.body, participant: { id: 7 } }, '/participant/id'],
    ['trials in the create body', { ...p.body, trials: p.trials.slice(0, 1) }, '/trials'],
    [
      'a completed session',
      { ...p.body, session: { ...p.body.session, completedAt: '2026-01-01T00:00:00Z' } },
      '/session/completedAt',
    ],
    ['a pilot session', { ...p.body, session: { ...p.body.session, pilot: true } }, '/session/pilot'],
    ['a wrong schema version', { ...p.body, schemaVersion: 'emoface-results/2' }, '/schemaVersion'],
  ];
  for (const [what, body, field] of cases) {
    it(what, async () => {
      const before = (await call(server.url, 'GET', '/api/admin/sessions', { token: ADMIN })).json;
      const r = await call(server.url, 'POST', '/api/sessions', { body });
      expect(r.status, r.text).toBe(400);
      expect(r.json.field).toBe(field);
      expect((await call(server.url, 'GET', '/api/admin/sessions', { token: ADMIN })).json).toEqual(before);
    });
  }

  it('a bad Idempotency-Key', async () => {
    const r = await call(server.url, 'POST', '/api/sessions', {
      body: p.body,
      headers: { 'idempotency-key': 'short' },
    });
    expect(r).toMatchObject({ status: 400, json: { field: 'Idempotency-Key' } });
  });

  it('a create body over 256 KiB', async () => {
    const body = { ...p.body, participant: { id: 'x', urlParams: { a: 'y'.repeat(300 * 1024) } } };
    expect((await call(server.url, 'POST', '/api/sessions', { body })).status).toBe(413);
  });
});
