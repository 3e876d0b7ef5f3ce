import { describe, expect, it } from 'vitest';
import {
  EXPRESSION_IDS,
  EmofaceError,
  FEATURES,
  createExpressionSet,
  expressionVectors,
  normaliseExpressionId,
} from '../../src/engine/index.js';
import { fixtureVector, readTable1Csv } from './fixture.js';

const rows = readTable1Csv();
const BLENDS: Record<string, [string, string]> = {
  enthusiastic: ['joy', 'surprised'],
  furious: ['angry', 'surprised'],
  frustrated: ['sad', 'angry'],
  evil: ['joy', 'angry'],
};

describe('expressions', () => {
  it("the ten canonical ids are the paper's rating labels, in order", () => {
    expect(EXPRESSION_IDS).toEqual([
      'joy',
      'sad',
      'angry',
      'surprised',
      'disgusted',
      'afraid',
      'enthusiastic',
      'furious',
      'frustrated',
      'evil',
    ]);
  });

  for (const [blend, [a, b]] of Object.entries(BLENDS)) {
    it(`${blend} = ½ ${a} + ½ ${b}, from the fixture`, () => {
      const v = expressionVectors(blend);
      for (const f of FEATURES) {
        const va = fixtureVector(rows, a, f);
        const vb = fixtureVector(rows, b, f);
        v[f].forEach((c, k) => expect(c).toBeCloseTo(0.5 * va[k]! + 0.5 * vb[k]!, 15));
      }
    });
  }

  it('evil at 2.4: the lip corner moves [−0.006, 0.006, −0.0084] m', () => {
    const v = expressionVectors('evil', 2.4).LipCornerLeft;
    expect(v[0]).toBeCloseTo(-0.006, 15);
    expect(v[1]).toBeCloseTo(0.006, 15);
    expect(v[2]).toBeCloseTo(-0.0084, 15);
  });

  it.each([
    ['happy', 'joy'],
    ['Happy', 'joy'],
    ['anger', 'angry'],
    ['sadness', 'sad'],
    ['surprise', 'surprised'],
    ['disgust', 'disgusted'],
    ['fear', 'afraid'],
    [' JOY ', 'joy'],
    ['evil', 'evil'],
  ])('normalises %j to %s', (alias, id) => {
    expect(normaliseExpressionId(alias)).toBe(id);
  });

  it('an unknown id throws EmofaceError naming the value and the allowed ids', () => {
    expect(() => normaliseExpressionId('contempt')).toThrow(EmofaceError);
    expect(() => normaliseExpressionId('contempt')).toThrow(/"contempt".*allowed: joy, sad, angry/);
    expect(() => normaliseExpressionId(42 as unknown as string)).toThrow(/must be a string, got 42/);
  });

  it('custom expressions by weights over registered ones', () => {
    const set = createExpressionSet().register('smug', { weights: { joy: 0.3, disgusted: 0.2 } });
    const v = set.vectors('smug', 2).LipUpperLeft;
    const j = fixtureVector(rows, 'joy', 'LipUpperLeft');
    const d = fixtureVector(rows, 'disgusted', 'LipUpperLeft');
    v.forEach((c, k) => expect(c).toBeCloseTo(2 * (0.3 * j[k]! + 0.2 * d[k]!), 15));
    expect(set.ids).toContain('smug');
    // The default set is not changed by another set's registration.
    expect(() => normaliseExpressionId('smug')).toThrow(EmofaceError);
  });

  it('custom expressions by raw per-feature vectors; missing features are zero', () => {
    const set = createExpressionSet().register('wink', { features: { LidUpperLeft: [0, 0, 0.01] } });
    const v = set.vectors('wink');
    expect(v.LidUpperLeft).toEqual([0, 0, 0.01]);
    expect(v.LidUpperRight).toEqual([0, 0, 0]);
  });

  it('bad registrations throw with the bad value named', () => {
    const set = createExpressionSet();
    expect(() => set.register('joy', { weights: { sad: 1 } })).toThrow(/already registered/);
    expect(() => set.register('Bad Name', { weights: { sad: 1 } })).toThrow(/"Bad Name"/);
    expect(() => set.register('x', { features: { Ear: [0, 0, 0] } as never })).toThrow(
      /unknown feature "Ear"; allowed: Jaw/,
    );
    expect(() => set.register('x', { features: { Jaw: [0, NaN, 0] } })).toThrow(/features\.Jaw\[1\].*NaN/);
    expect(() => set.register('x', { weights: { joy: Infinity } })).toThrow(/weights\.joy.*Infinity/);
    expect(() => set.register('x', { weights: { nope: 1 } })).toThrow(/unknown expression "nope"/);
    expect(() => set.register('x', { weights: {} })).toThrow(/at least one/);
    expect(() => set.vectors('joy', -1)).toThrow(/intensity must be a finite number ≥ 0, got -1/);
  });
});
