/**
 * Trials and sessions that contradict their protocol are refused with a 400 naming the field, and
 * nothing of them is stored; hostile sizes are refused before they reach the database.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { ADMIN, call, createSession, participant } from '../../src/server/harness.js';
import { exportAll, startTest } from './helpers.js';

let server: Awaited<ReturnType<typeof startTest>>;
const p = participant('consistency');
let sid: string;
let token: string;

beforeAll(async () => {
  server = await startTest();
  ({ sessionId: sid, token } = await createSession(server.url, p.body));
});
afterAll(() => server.cleanup());

const t0 = p.trials[0]!; // practice trial
const t3 = p.trials[3]!; // a real trial
const label = p.body.session.labelOrder[0]!;
const put = (index: number, body: unknown) =>
  call(server.url, 'PUT', `/api/sessions/${sid}/trials/${index}`, { token, body });

describe('a trial must agree with its session’s stored protocol', { timeout: 30_000 }, () => {
  const other = p.trials.find((t) => t.expression !== t3.expression && !t.practice)!;
  const cases: [string, number, unknown, string, RegExp][] = [
    [
      'a rating of 7 on the 5-point scale',
      3,
      { ...t3, ratings: { ...t3.ratings, [label]: 7 } },
      `/ratings/${label}`,
      /1 … 5/,
    ],
    ['a rating of 11', 3, { ...t3, ratings: { ...t3.ratings, [label]: 11 } }, `/ratings/${label}`, /1 … 5/],
    ['a naturalness of 6', 3, { ...t3, naturalness: 6 }, '/naturalness', /1 … 5/],
    [
      'a label not in the protocol',
      3,
      { ...t3, ratings: { ...t3.ratings, pride: 3 } },
      '/ratings/pride',
      /not a label/,
    ],
    [
      'the label "constructor"',
      3,
      { ...t3, ratings: { ...t3.ratings, constructor: 3 } },
      '/ratings/constructor',
      /not a label/,
    ],
    [
      'a missing label',
      3,
      { ...t3, ratings: Object.fromEntries(Object.entries(t3.ratings).slice(1)) },
      `/ratings/${Object.keys(t3.ratings)[0]}`,
      /required/,
    ],
    [
      'another expression than planned',
      3,
      { ...t3, expression: other.expression },
      '/expression',
      new RegExp(t3.expression),
    ],
    ['an expression not in the protocol', 3, { ...t3, expression: 'smirk' }, '/expression', /must be/],
    [
      'another condition than planned',
      3,
      { ...t3, conditionId: (t3.conditionId % 6) + 1 },
      '/conditionId',
      new RegExp(String(t3.conditionId)),
    ],
    ['a condition not in the protocol', 3, { ...t3, conditionId: 99 }, '/conditionId', /must be/],
    [
      'a head not in the protocol',
      3,
      { ...t3, condition: { ...t3.condition, head: 'alien' } },
      '/condition/head',
      /must be/,
    ],
    [
      'intensity 9999',
      3,
      { ...t3, condition: { ...t3.condition, intensity: 9999 } },
      '/condition/intensity',
      /must be/,
    ],
    [
      'intensity 2 instead of the condition’s gain',
      3,
      { ...t3, condition: { ...t3.condition, intensity: 2 } },
      '/condition/intensity',
      /must be/,
    ],
    [
      'a distance other than the condition’s',
      3,
      { ...t3, condition: { ...t3.condition, distance: 3 } },
      '/condition/distance',
      /must be/,
    ],
    [
      'nrShows 50 with 2 shows',
      3,
      { ...t3, nrShows: 50, shows: [t3.shows[0], t3.shows[0]] },
      '/nrShows',
      /2 shows/,
    ],
    ['a practice flag on a real trial', 3, { ...t3, practice: true }, '/practice', /must be false/],
    [
      'a label order other than the session’s',
      3,
      { ...t3, labelOrder: [...t3.labelOrder!].reverse() },
      '/labelOrder',
      /label order/,
    ],
    ['a 62 kB string', 3, { ...t3, savedAt: 'x'.repeat(62_000) }, '/savedAt', /must NOT have more than 64/],
  ];
  for (const [what, index, body, field, message] of cases) {
    it(what, async () => {
      const before = await exportAll(server.url);
      const r = await put(index, { ...(body as object), index });
      expect(r.status, r.text).toBe(400);
      expect(r.json).toMatchObject({ error: 'validation', field });
      expect(String(r.json.message)).toMatch(message);
      expect(await exportAll(server.url)).toEqual({ ...before, exportedAt: expect.any(String) });
    });
  }

  it('a rating keyed "__proto__" (an own key after JSON.parse) is refused, not dropped', async () => {
    const text = JSON.stringify(t3).replace('"ratings":{', '"ratings":{"__proto__":3,');
    expect(Object.keys((JSON.parse(text) as typeof t3).ratings)).toContain('__proto__');
    const r = await put(3, text);
    expect(r.status, r.text).toBe(400);
    expect(r.json.field).toBe('/ratings/__proto__');
  });

  it('the consistent trials are stored, and a resend that adds "__proto__" is not taken as equal', async () => {
    expect((await put(0, t0)).status).toBe(201);
    expect((await put(3, t3)).status).toBe(201);
    const text = JSON.stringify(t3).replace('"ratings":{', '"ratings":{"__proto__":{"x":1},');
    expect((await put(3, text)).status).toBe(400);
    const changed = { ...t3, ratings: { ...t3.ratings, [label]: (t3.ratings[label]! % 5) + 1 } };
    expect((await put(3, changed)).status).toBe(409);
    expect((await put(3, t3)).status).toBe(200);
    const sessions = (await exportAll(server.url)).results;
    expect(sessions[0]!.trials).toEqual([t0, t3]);
  });
});

describe('a session must agree with its own protocol, at bounded sizes', { timeout: 30_000 }, () => {
  const s = p.body.session;
  const cases: [string, unknown, string | RegExp][] = [
    [
      'a label order with an unknown label',
      { ...s, labelOrder: [...s.labelOrder.slice(1), 'pride'] },
      '/session/labelOrder/9',
    ],
    [
      'a label order with a label twice',
      { ...s, labelOrder: [...s.labelOrder.slice(1), s.labelOrder[1]!] },
      '/session/labelOrder/9',
    ],
    ['a label order missing a label', { ...s, labelOrder: s.labelOrder.slice(1) }, '/session/labelOrder'],
    [
      '62,000 labels',
      { ...s, labelOrder: Array.from({ length: 62_000 }, (_, i) => `l${i}`) },
      '/session/labelOrder',
    ],
    ['a trial order one short', { ...s, trialOrder: s.trialOrder.slice(1) }, '/session/trialOrder'],
    [
      'a trial order with a pair twice',
      { ...s, trialOrder: [...s.trialOrder.slice(1), s.trialOrder[1]!] },
      /^\/session\/trialOrder\/\d+$/,
    ],
    [
      'a trial order with an unknown expression',
      { ...s, trialOrder: [{ conditionId: 1, expression: 'smirk' }, ...s.trialOrder.slice(1)] },
      '/session/trialOrder/0',
    ],
    [
      'an unbounded trial order',
      { ...s, trialOrder: Array.from({ length: 10_001 }, () => s.trialOrder[0]!) },
      '/session/trialOrder',
    ],
    ['a protocol condition with an unknown head', null, '/protocol/conditions/0/head'],
  ];
  for (const [what, session, field] of cases) {
    it(what, async () => {
      const before = (await call(server.url, 'GET', '/api/admin/sessions', { token: ADMIN })).json;
      const body =
        session === null
          ? {
              ...p.body,
              protocol: {
                ...p.body.protocol,
                conditions: [
                  { ...p.body.protocol.conditions[0]!, head: 'alien' },
                  ...p.body.protocol.conditions.slice(1),
                ],
              },
            }
          : { ...p.body, session };
      const r = await call(server.url, 'POST', '/api/sessions', { body });
      expect([400, 413], r.text).toContain(r.status);
      if (r.status === 400) {
        if (typeof field === 'string') expect(r.json.field).toBe(field);
        else expect(String(r.json.field)).toMatch(field);
      }
      expect((await call(server.url, 'GET', '/api/admin/sessions', { token: ADMIN })).json).toEqual(before);
    });
  }
});
