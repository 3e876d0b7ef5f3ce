/**
 * The results server checks protocols that sample heads against its own head catalogue (by default
 * the package's public/heads/heads.json): a protocol naming a head id the catalogue lacks, or a query
 * matching none of its heads, is refused with a 400 naming the protocol field; a session whose samples
 * are not the heads the catalogue resolves (another catalogue, a changed sex or order) is refused too.
 * And what the exports carry (head_id, head_sex, head_age, head_ancestry) is the catalogue's.
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { SessionCreateBody } from '../../src/generated/schema-types.js';
import { loadHeadCatalogue, PACKAGE_HEAD_CATALOGUE } from '../../src/server/app.js';
import { checkSessionCreate } from '../../src/server/consistency.js';
import { ADMIN, call, createSession } from '../../src/server/harness.js';
import { parseHeadCatalogue } from '../../src/study/head-sample.js';
import { simulateParticipant } from '../../src/study/simulate.js';
import { catalogue as fixture, identityProtocol } from '../fixtures/sampled-protocol.js';
import { exportAll, startTest, thrownMessage } from './helpers.js';

const packaged = loadHeadCatalogue();
const heads = new Map(packaged.heads.map((h) => [h.id, h]));

/** A session-create body (no trials) and its trials, simulated against `catalogue`. */
function session(catalogue: typeof packaged, seed = 2) {
  const doc = simulateParticipant({
    protocol: identityProtocol(),
    participantId: `S${seed}`,
    seed,
    catalogue,
  });
  const { trials, ...rest } = doc;
  return { body: { ...rest, session: { ...rest.session, completedAt: null } } as SessionCreateBody, trials };
}

describe('the package’s head catalogue', () => {
  it('is the one the server loads by default, and a bad file is named', () => {
    expect(packaged).toEqual(parseHeadCatalogue(JSON.parse(readFileSync('public/heads/heads.json', 'utf8'))));
    expect(PACKAGE_HEAD_CATALOGUE).toMatch(/public\/heads\/heads\.json$/);
    expect(() => loadHeadCatalogue('tests/fixtures/missing-heads.json')).toThrow(
      /^head catalogue tests\/fixtures\/missing-heads\.json: ENOENT/,
    );
    expect(() => loadHeadCatalogue('package.json')).toThrow(/^head catalogue package\.json is invalid: /);
  });
});

describe('a session checked against the server’s catalogue', () => {
  const { body } = session(packaged);

  it('is accepted when its samples are the catalogue’s heads', () => {
    expect(thrownMessage(() => checkSessionCreate(body, packaged))).toBe('accepted');
    expect(body.session.headSamples!.adults!.heads).toHaveLength(12);
  });

  it('is refused when its protocol names a head the catalogue lacks, or queries one that matches none', () => {
    const unknown = {
      ...body,
      protocol: {
        ...body.protocol,
        heads: { ...body.protocol.heads, pair: ['female', 'male-old-martian', 'male'] },
      },
    } as SessionCreateBody;
    expect(thrownMessage(() => checkSessionCreate(unknown, packaged))).toMatch(
      /^session: \/protocol\/heads\/pair\/1 "male-old-martian" is not a head of the catalogue \(the server’s head catalogue\); ids: female-young-african, /,
    );
    const child = {
      ...body,
      protocol: { ...body.protocol, heads: { ...body.protocol.heads, adults: { age: 'child' } } },
    } as SessionCreateBody;
    expect(thrownMessage(() => checkSessionCreate(child, packaged))).toBe(
      'session: /protocol/heads/adults the query {"age":"child"} matches none of the catalogue\'s 12 heads (the server’s head catalogue); the catalogue has sex female, male; age young, old; ancestry african, asian, caucasian',
    );
  });

  it('is refused when its samples come from another catalogue, or a head’s identity or order changed', () => {
    // The fixture catalogue has six of the twelve: the client resolved the query to six heads.
    const other = session(fixture).body;
    expect(thrownMessage(() => checkSessionCreate(other))).toBe('accepted');
    expect(thrownMessage(() => checkSessionCreate(other, packaged))).toMatch(
      /^session: \/session\/headSamples\/adults\/heads has 6 heads; the server’s head catalogue resolves heads\.adults to 12 \("female-old-african", /,
    );
    const s = body.session.headSamples!;
    const swapped = {
      ...s.pair!,
      heads: [s.pair!.heads[0]!, { ...s.pair!.heads[1]!, sex: 'female' }, s.pair!.heads[2]!],
    };
    const changed = {
      ...body,
      session: { ...body.session, headSamples: { ...s, pair: swapped } },
    } as SessionCreateBody;
    expect(thrownMessage(() => checkSessionCreate(changed, packaged))).toBe(
      'session: /session/headSamples/pair/heads/1 is {"age":"old","ancestry":"asian","id":"male-old-asian","sex":"female"}; the server’s head catalogue has {"age":"old","ancestry":"asian","id":"male-old-asian","sex":"male"} there (heads.pair, in the catalogue’s order)',
    );
    const reordered = { ...s.adults!, heads: [...s.adults!.heads].reverse() };
    const order = {
      ...body,
      session: { ...body.session, headSamples: { ...s, adults: reordered } },
    } as SessionCreateBody;
    expect(thrownMessage(() => checkSessionCreate(order, packaged))).toMatch(
      /^session: \/session\/headSamples\/adults\/heads\/0 is \{.*"id":"male-young-caucasian".*\}; the server’s head catalogue has \{.*"id":"female-old-african".*\} there/,
    );
  });
});

describe('the results server with its catalogue', { timeout: 60_000 }, () => {
  let server: Awaited<ReturnType<typeof startTest>>;
  beforeAll(async () => {
    server = await startTest();
  });
  afterAll(() => server.cleanup());

  it('refuses a protocol naming an unknown head with a 400 that names the field', async () => {
    const { body } = session(packaged, 5);
    const bad = {
      ...body,
      protocol: { ...body.protocol, heads: { ...body.protocol.heads, pair: ['female', 'nobody', 'male'] } },
    };
    const r = await call(server.url, 'POST', '/api/sessions', { body: bad });
    expect(r.status).toBe(400);
    expect(r.json['details']).toEqual([
      {
        field: '/protocol/heads/pair/1',
        message: expect.stringMatching(/^"nobody" is not a head of the catalogue/),
      },
    ]);
    const fromFixture = session(fixture, 6).body;
    const r2 = await call(server.url, 'POST', '/api/sessions', { body: fromFixture });
    expect(r2.status).toBe(400);
    expect(r2.text).toMatch(/headSamples\/adults\/heads has 6 heads/);
  });

  it('stores a sampled session; its exports carry the catalogue’s head id, sex, age and ancestry', async () => {
    const { body, trials } = session(packaged, 7);
    const { sessionId, token } = await createSession(server.url, body);
    for (const [i, t] of trials.entries()) {
      const r = await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/${i}`, { token, body: t });
      expect(r.status, r.text).toBe(201);
    }
    const csv = await call(server.url, 'GET', '/api/admin/export.csv', { token: ADMIN });
    expect(csv.status).toBe(200);
    const [header, ...rows] = csv.text
      .trim()
      .split('\r\n')
      .map((l) => l.split(','));
    const col = (name: string) => header!.indexOf(name);
    const sampled = rows.filter((r) => r[col('head_id')] !== '');
    expect(new Set(sampled.map((r) => r[col('head')]))).toEqual(new Set(['adults', 'pair']));
    for (const r of sampled) {
      const h = heads.get(r[col('head_id')]!);
      expect(h, r[col('head_id')]).toBeDefined();
      expect([r[col('head_sex')], r[col('head_age')], r[col('head_ancestry')]]).toEqual([
        h!.sex,
        h!.age,
        h!.ancestry,
      ]);
    }
    const json = await exportAll(server.url);
    const doc = json.results.find((d) => d.session.seed === 7)!;
    for (const t of doc.trials.filter((x) => x.identity)) {
      const h = heads.get(t.identity!.id)!;
      expect(t.identity).toEqual({ id: h.id, sex: h.sex, age: h.age, ancestry: h.ancestry });
    }
  });
});
