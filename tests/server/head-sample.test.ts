/**
 * The results server and sampled heads: a session must carry the head samples its protocol asks for
 * with the seed's Latin-square row, and a trial's identity must be the head the session shows in its
 * condition; the tidy CSV and Psych-DS rows carry head_id, head_sex, head_age and head_ancestry.
 */
import { describe, expect, it } from 'vitest';
import { checkSessionCreate, checkTrial } from '../../src/server/consistency.js';
import { CSV_COLUMNS, tidyRows } from '../../src/server/export.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import { simulateParticipant } from '../../src/study/simulate.js';
import type { SessionCreateBody } from '../../src/generated/schema-types.js';
import { thrownMessage } from './helpers.js';
import { catalogue, identityProtocol } from '../fixtures/sampled-protocol.js';

const doc = simulateParticipant({ protocol: identityProtocol(), participantId: 'S1', seed: 2, catalogue });
const { trials, ...session } = doc;
const body = session as SessionCreateBody;
const withSamples = (samples: unknown) =>
  ({ ...body, session: { ...body.session, headSamples: samples } }) as SessionCreateBody;

describe('a session of a protocol with sampled heads', () => {
  it('is accepted with its own samples and rows', () => {
    expect(thrownMessage(() => checkSessionCreate(body))).toBe('accepted');
  });

  it('is refused without samples, with a wrong row, a head twice or a head the query does not allow', () => {
    const s = body.session.headSamples!;
    expect(thrownMessage(() => checkSessionCreate(withSamples(undefined)))).toBe(
      'session: /session/headSamples is required: protocol heads "adults", "pair" sample the catalogue',
    );
    expect(
      thrownMessage(() => checkSessionCreate(withSamples({ ...s, pair: { ...s.pair!, squareRow: 3 } }))),
    ).toBe('session: /session/headSamples/pair/squareRow must be 2: the seed 2 mod 6 rows');
    const old = { ...s.adults!.heads[0]!, age: 'child' };
    expect(
      thrownMessage(() =>
        checkSessionCreate(
          withSamples({ ...s, adults: { ...s.adults!, heads: [old, ...s.adults!.heads.slice(1)] } }),
        ),
      ),
    ).toBe('session: /session/headSamples/adults/heads/0/age is "child"; the query allows "young", "old"');
    const twice = [s.pair!.heads[0]!, s.pair!.heads[0]!, s.pair!.heads[2]!];
    expect(
      thrownMessage(() => checkSessionCreate(withSamples({ ...s, pair: { ...s.pair!, heads: twice } }))),
    ).toBe('session: /session/headSamples/pair/heads/1/id "female-young-caucasian" appears twice');
  });

  it('of the paper’s protocol is refused with head samples', () => {
    const paper = simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: 'S2' });
    const b = {
      ...paper,
      trials: [],
      session: { ...paper.session, headSamples: body.session.headSamples },
    } as SessionCreateBody;
    expect(thrownMessage(() => checkSessionCreate(b))).toBe(
      'session: /session/headSamples must be absent: no head of the protocol samples the catalogue',
    );
  });
});

describe('a trial of a sampled condition', () => {
  const t9 = trials.find((t) => t.conditionId === 9)!;
  const t1 = trials.find((t) => t.conditionId === 1 && !t.practice)!;

  it('is accepted with the head the session shows, refused with another or none', () => {
    expect(thrownMessage(() => checkTrial(body, t9))).toBe('accepted');
    expect(t9.identity!.id).toBe('male-young-african');
    const other = {
      ...t9,
      identity: { id: 'male-old-asian', sex: 'male', age: 'old', ancestry: 'asian' },
    } as typeof t9;
    expect(thrownMessage(() => checkTrial(body, other))).toBe(
      'trial: /identity must be {"id":"male-young-african","sex":"male","age":"young","ancestry":"african"}, the head this session shows in condition 9 (session.headSamples.pair)',
    );
    const none = { ...t9 };
    delete none.identity;
    expect(thrownMessage(() => checkTrial(body, none))).toMatch(
      /^trial: \/identity must be \{"id":"male-young-african"/,
    );
    expect(thrownMessage(() => checkTrial(body, { ...t1, identity: t9.identity! }))).toBe(
      'trial: /identity must be absent: condition 1\'s head "male" does not sample the catalogue',
    );
  });

  it('has its head id, sex, age and ancestry in the tidy rows; other trials leave them empty', () => {
    const col = (name: (typeof CSV_COLUMNS)[number]) => CSV_COLUMNS.indexOf(name) - 1; // rows lack server_session_id
    const r9 = tidyRows(session, t9)[0]!;
    expect([
      r9[col('head')],
      r9[col('head_id')],
      r9[col('head_sex')],
      r9[col('head_age')],
      r9[col('head_ancestry')],
    ]).toEqual(['pair', 'male-young-african', 'male', 'young', 'african']);
    const r1 = tidyRows(session, t1)[0]!;
    expect([r1[col('head')], r1[col('head_id')], r1[col('head_ancestry')]]).toEqual(['male', null, null]);
  });
});
