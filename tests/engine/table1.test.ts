import { describe, expect, it } from 'vitest';
import {
  FEATURES,
  TABLE1,
  TABLE1_PROTOTYPES,
  expressionVectors,
  table1Field,
  toRendererFrame,
} from '../../src/engine/index.js';
import { COLUMN, fixtureVector, readTable1Csv } from './fixture.js';

const rows = readTable1Csv();

describe("Table 1 (the paper's muscle vectors)", () => {
  it('the fixture has 18 features × 6 prototypes × 3 components = 324 values', () => {
    expect(rows.length * 3).toBe(324);
    expect(new Set(rows.map((r) => r.feature))).toEqual(new Set(FEATURES));
    expect(new Set(rows.map((r) => r.prototype))).toEqual(new Set(TABLE1_PROTOTYPES));
  });

  it('every one of the 324 values equals the transcribed table exactly', () => {
    let checked = 0;
    for (const r of rows) {
      const v = TABLE1[r.prototype as keyof typeof TABLE1][r.feature as (typeof FEATURES)[number]];
      expect(v, `${r.prototype}.${r.feature}`).toEqual([r.z, r.x, r.y]);
      checked += 3;
    }
    expect(checked).toBe(324);
  });

  it('the basic expressions are Table 1 columns at intensity 1', () => {
    for (const [id] of Object.entries(COLUMN)) {
      const vec = expressionVectors(id);
      for (const f of FEATURES) expect(vec[f]).toEqual(fixtureVector(rows, id, f));
    }
  });

  it('spot values as printed: happy lip corner, angry inner brow, disgust nostrils', () => {
    expect(TABLE1.happy.LipCornerLeft).toEqual([-0.005, 0.009, -0.007]);
    expect(TABLE1.angry.BrowInnerRight).toEqual([0, 0.013, 0.012]);
    expect(TABLE1.disgust.Nostrils).toEqual([0, 0, -0.008]);
    expect(TABLE1.disgust.LipLowerRight).toEqual([-0.004, -0.002, 0.0025]);
    expect(TABLE1.surprise.Jaw).toEqual([-0.005, 0, 0.01]);
  });

  it('packs a column feature-major as [z, x, y]', () => {
    const f = table1Field('surprise');
    expect(f.length).toBe(54);
    expect([f[0], f[1], f[2]]).toEqual([-0.005, 0, 0.01]);
    expect(Array.from(f.slice(3 * 14, 3 * 14 + 3))).toEqual([0, 0, -0.005]); // BrowInnerLeft
  });

  it('data is frozen', () => {
    expect(Object.isFrozen(TABLE1)).toBe(true);
    expect(Object.isFrozen(TABLE1.happy)).toBe(true);
    expect(Object.isFrozen(TABLE1.happy.Jaw)).toBe(true);
  });
});

describe('toRendererFrame', () => {
  it('maps Table 1 [z, x, y] (+y down) to renderer [x, y, z] (+y up) as (x, −y, z)', () => {
    expect(toRendererFrame([0.1, 0.2, 0.3])).toEqual([0.2, -0.3, 0.1]);
    // Surprise drops the jaw (+y down in Table 1) and pulls it back: renderer y < 0, z < 0.
    expect(toRendererFrame(TABLE1.surprise.Jaw)).toEqual([0, -0.01, -0.005]);
    // Happy lip corner of the character's left moves to +x (outwards) and up (+y in the renderer).
    const [x, y] = toRendererFrame(TABLE1.happy.LipCornerLeft);
    expect(x).toBeGreaterThan(0);
    expect(y).toBeGreaterThan(0);
  });
});
