/**
 * Protocol heads that sample the head catalogue: lists and queries resolved against a catalogue,
 * one clear error per bad value, the Latin-square assignment exact for a seed, the identity in the
 * trial records, and the paper's protocol unchanged to the byte.
 *
 * tests/fixtures/heads.json is a catalogue (valid under schemas/heads.schema.json) whose six heads
 * are the two bundled files under several ids: female.glb as female-old-african, female-young-asian
 * and female-young-caucasian (alias female); male.glb as male-old-asian, male-young-african and
 * male-young-caucasian (alias male).
 */
import { createHash } from 'node:crypto';
import { describe, expect, it } from 'vitest';
import { catalogue, catalogueJson, identityProtocol } from '../fixtures/sampled-protocol.js';
import { validateResults } from '../../src/generated/validators.js';
import {
  conditionHeadUrls,
  conditionIdentity,
  headUrl,
  parseHeadCatalogue,
  resolveHeadSamples,
} from '../../src/study/head-sample.js';
import { DEFAULT_PROTOCOL, ProtocolError, parseProtocol, type Protocol } from '../../src/study/protocol.js';
import { formatSchemaErrors } from '../../src/study/schema-errors.js';
import { createResults } from '../../src/study/session.js';
import { simulateParticipant } from '../../src/study/simulate.js';

const problems = (fn: () => unknown): readonly string[] => {
  try {
    fn();
  } catch (err) {
    if (err instanceof ProtocolError) return err.problems;
    throw err;
  }
  throw new Error('no error');
};

const session = (p: Protocol, seed: number) =>
  createResults({
    protocol: p,
    participant: { id: 'x' },
    sessionId: 's',
    startedAt: '2026-01-01T00:00:00.000Z',
    seed,
    catalogue,
  });

describe('resolving sampled heads', () => {
  it('resolves a list in its order (aliases to ids) and a query in id order, with URLs next to the catalogue', () => {
    const r = resolveHeadSamples(identityProtocol(), catalogue);
    expect(Object.keys(r)).toEqual(['adults', 'pair']);
    expect(r.pair!.map((h) => h.id)).toEqual([
      'female-young-caucasian',
      'male-old-asian',
      'male-young-african',
    ]);
    expect(r.adults!.map((h) => h.id)).toEqual([
      'female-old-african',
      'female-young-asian',
      'female-young-caucasian',
      'male-old-asian',
      'male-young-african',
      'male-young-caucasian',
    ]);
    expect(r.pair![1]).toEqual({
      id: 'male-old-asian',
      sex: 'male',
      age: 'old',
      ancestry: 'asian',
      url: 'heads/male.glb',
    });
  });

  it('matches every given field (one value or any of a list); {} is every head', () => {
    const p = identityProtocol({
      adults: { sex: 'female', ancestry: ['asian', 'african'] },
      pair: {},
    });
    const r = resolveHeadSamples(p, catalogue, 'https://cdn.example/set/heads.json');
    expect(r.adults!.map((h) => h.id)).toEqual(['female-old-african', 'female-young-asian']);
    expect(r.pair).toHaveLength(6);
    expect(r.adults![0]!.url).toBe('https://cdn.example/set/female.glb');
  });

  it('gives one clear error for an id that is not in the catalogue, naming it and what exists', () => {
    expect(
      problems(() => resolveHeadSamples(identityProtocol({ pair: ['male', 'male-old-martian'] }), catalogue)),
    ).toEqual([
      'heads.pair[1]: "male-old-martian" is not a head of the catalogue (heads/heads.json); ids: female-old-african, female-young-asian, female-young-caucasian, male-old-asian, male-young-african, male-young-caucasian; aliases: female, male',
    ]);
    expect(
      problems(() =>
        resolveHeadSamples(identityProtocol({ pair: ['male', 'male-young-caucasian'] }), catalogue),
      ),
    ).toEqual(['heads.pair[1]: "male-young-caucasian" names head male-young-caucasian a second time']);
  });

  it('gives one clear error for a query value or field that is not allowed, naming it and what is allowed', () => {
    expect(problems(() => identityProtocol({ adults: { age: 'adult' } }))).toEqual([
      'heads.adults.age: "adult" is not allowed; must be one of "baby", "child", "young", "old"',
    ]);
    expect(problems(() => identityProtocol({ adults: { age: ['young', 'elderly'] } }))).toEqual([
      'heads.adults.age[1]: "elderly" is not allowed; must be one of "baby", "child", "young", "old"',
    ]);
    expect(problems(() => identityProtocol({ adults: { race: 'asian' } }))).toEqual([
      'heads.adults: unknown property "race"',
    ]);
  });

  it('says which values the catalogue has when a query matches no head', () => {
    expect(
      problems(() => resolveHeadSamples(identityProtocol({ adults: { age: 'child' } }), catalogue)),
    ).toEqual([
      'heads.adults: the query {"age":"child"} matches none of the catalogue\'s 6 heads (heads/heads.json); the catalogue has sex female, male; age old, young; ancestry african, asian, caucasian',
    ]);
  });

  it('refuses a session without a catalogue, and a URL lookup of a sampled head', () => {
    expect(() =>
      createResults({
        protocol: identityProtocol(),
        participant: { id: 'x' },
        sessionId: 's',
        startedAt: '2026-01-01T00:00:00.000Z',
      }),
    ).toThrow(
      'protocol identity: head "adults", "pair" samples the head catalogue; pass the catalogue (heads/heads.json)',
    );
    expect(() => headUrl(identityProtocol(), 'adults')).toThrow(
      'head "adults" of protocol identity samples the head catalogue',
    );
  });

  it('validates the catalogue: its schema and its aliases', () => {
    expect(
      problems(() => parseHeadCatalogue({ ...catalogueJson, aliases: { old: 'male-old-african' } })),
    ).toEqual(['aliases.old: "male-old-african" is not a head id of the catalogue']);
    expect(problems(() => parseHeadCatalogue({ ...catalogueJson, schemaVersion: 'heads/0' }))).toEqual([
      'schemaVersion: must be "emoface-heads/1"',
    ]);
  });
});

describe('counterbalancing identities across participants', () => {
  const p = identityProtocol();
  const shown = (seed: number) =>
    [7, 8, 9].map((id) => conditionIdentity(p, session(p, seed).session.headSamples, id)!.id);

  it('is a balanced Latin square row, seed mod rows: exact for each seed', () => {
    // adults: 6 heads, 6 rows; pair: 3 heads, 6 rows (the square and its mirror image).
    expect(session(p, 4).session.headSamples!.adults!.squareRow).toBe(4);
    expect(session(p, 4).session.headSamples!.pair!.squareRow).toBe(4);
    expect(shown(0)).toEqual(['female-old-african', 'female-young-asian', 'female-young-caucasian']);
    expect(shown(1)).toEqual(['female-young-asian', 'female-young-caucasian', 'male-old-asian']);
    expect(shown(3)).toEqual(['male-old-asian', 'male-young-african', 'male-young-african']);
    expect(shown(5)).toEqual(['male-young-caucasian', 'female-old-african', 'male-old-asian']);
    expect(shown(11)).toEqual(shown(5));
  });

  it('shows every head of a sample equally often in each condition over the rows, and two different ones to each participant', () => {
    for (const [col, id] of [
      [0, 7],
      [1, 8],
    ] as const) {
      const seen = [0, 1, 2, 3, 4, 5].map((s) => shown(s)[col]);
      expect(new Set(seen).size, `condition ${id}`).toBe(6);
    }
    for (let s = 0; s < 6; s++) expect(shown(s)[0]).not.toBe(shown(s)[1]);
    const pair = [0, 1, 2, 3, 4, 5].map((s) => shown(s)[2]);
    for (const id of ['female-young-caucasian', 'male-old-asian', 'male-young-african'])
      expect(pair.filter((x) => x === id)).toHaveLength(2);
  });

  it('keeps the trial order: sampling changes which head, never the order of trials', () => {
    const plain = parseProtocol({
      ...p,
      heads: DEFAULT_PROTOCOL.heads,
      conditions: p.conditions.map((c) => ({ ...c, head: 'male' })),
    });
    const a = session(p, 17).session;
    const b = createResults({
      protocol: plain,
      participant: { id: 'x' },
      sessionId: 's',
      startedAt: '2026-01-01T00:00:00.000Z',
      seed: 17,
    }).session;
    expect(a.trialOrder).toEqual(b.trialOrder);
    expect(a.labelOrder).toEqual(b.labelOrder);
  });

  it('loads only the files of the heads the participant sees', () => {
    const urls = conditionHeadUrls(p, session(p, 3).session.headSamples);
    expect([...urls]).toEqual([
      [1, 'heads/male.glb'],
      [2, 'heads/male.glb'],
      [7, 'heads/male.glb'],
      [8, 'heads/male.glb'],
      [9, 'heads/male.glb'],
    ]);
  });
});

describe('the results of a sampled protocol', () => {
  const p = identityProtocol();
  const doc = simulateParticipant({ protocol: p, participantId: 'P007', seed: 2, catalogue });

  it('record the head id, sex, age and ancestry in every trial of a sampled condition, and are valid', () => {
    const ok = validateResults(doc);
    expect(formatSchemaErrors(validateResults.errors)).toEqual([]);
    expect(ok).toBe(true);
    const byCondition = new Map(doc.trials.map((t) => [t.conditionId, t.identity]));
    expect(byCondition.get(1)).toBeUndefined();
    expect(byCondition.get(7)).toEqual({
      id: 'female-young-caucasian',
      sex: 'female',
      age: 'young',
      ancestry: 'caucasian',
    });
    expect(byCondition.get(8)).toEqual({ id: 'male-old-asian', sex: 'male', age: 'old', ancestry: 'asian' });
    expect(byCondition.get(9)).toEqual({
      id: 'male-young-african',
      sex: 'male',
      age: 'young',
      ancestry: 'african',
    });
    expect(Object.keys(doc.trials.find((t) => t.conditionId === 9)!).slice(0, 5)).toEqual([
      'index',
      'practice',
      'conditionId',
      'condition',
      'identity',
    ]);
    expect(doc.trials.find((t) => t.conditionId === 9)!.condition.head).toBe('pair');
  });
});

describe('the paper’s protocol', () => {
  it('gives byte-identical results to emoface before sampled heads (sha256 of the simulated documents)', () => {
    // Computed with the commit before this feature (07bd082) from the same calls.
    const digests = [0, 1, 7, 2640576162].map((seed) =>
      createHash('sha256')
        .update(
          JSON.stringify(
            simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: `P${seed}`, seed }),
          ),
        )
        .digest('hex'),
    );
    expect(digests).toEqual([
      '0639faebe714c9e6cb6fda2e8317c23a81acce014a13c5cc76322128fe1abf0f',
      '488aca9d427879118ae879ccd4759d4493a2210010515fc058609d15520058e0',
      'e510b9c5a74863802530b108bc4033694c744e9c050ac31740ade6b487ba423c',
      'c078c528de4dc8961b4a9e67a989a1f0af8cd11caa00212abf568f8798fb3e02',
    ]);
    const doc = simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: 'P1', seed: 1 });
    expect(doc.session.headSamples).toBeUndefined();
    expect(doc.trials.some((t) => 'identity' in t)).toBe(false);
  });
});
