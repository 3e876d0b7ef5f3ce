import { describe, expect, it } from 'vitest';
import {
  EXPRESSION_IDS,
  FEATURES,
  WRINKLE_REGIONS,
  WRINKLE_WEIGHT_COUNT,
  blend,
  createField,
  featureIndex,
  wrinkleIndex,
  wrinkleWeights,
  type FeatureName,
  type WrinkleRegion,
} from '../../src/engine/index.js';

const AXIS = { z: 0, x: 1, y: 2 } as const;

/** A field with one feature moved along one axis (m). */
function moved(moves: readonly [FeatureName, keyof typeof AXIS, number][]): Float64Array {
  const f = createField();
  for (const [name, axis, d] of moves) {
    const i = 3 * featureIndex(name) + AXIS[axis];
    f[i] = f[i]! + d;
  }
  return f;
}

const w = (field: Float64Array, region: WrinkleRegion, side: 0 | 1 = 0) =>
  wrinkleWeights(field)[wrinkleIndex(region) + side]!;

/** Each region's driving movements on the character's left (side 0), in Table 1's frame (+y down). */
const DRIVERS: Record<WrinkleRegion, readonly [FeatureName, keyof typeof AXIS, number][]> = {
  forehead: [
    ['BrowInnerLeft', 'y', -1],
    ['BrowOuterLeft', 'y', -1],
  ],
  glabella: [
    ['BrowInnerLeft', 'y', 1],
    ['BrowInnerLeft', 'x', -1],
  ],
  noseRoot: [['Nostrils', 'y', -1]],
  nasolabial: [
    ['CheekLeft', 'y', -1],
    ['LipCornerLeft', 'y', -1],
  ],
  eyeCreases: [
    ['CheekLeft', 'y', -1],
    ['LipCornerLeft', 'y', -1],
  ],
  chin: [
    ['LipLowerLeft', 'y', -1],
    ['LipLowerRight', 'y', -1],
  ],
};

describe('wrinkle weights', () => {
  it('are all 0 at neutral and lie in [0, 1) for every expression at 2.4', () => {
    const zero = wrinkleWeights(createField());
    expect(zero.length).toBe(WRINKLE_WEIGHT_COUNT);
    expect([...zero].every((v) => v === 0)).toBe(true);
    for (const id of EXPRESSION_IDS) {
      const ws = wrinkleWeights(blend({ [id]: 2.4 }));
      for (const v of ws) expect(v >= 0 && v < 1).toBe(true);
    }
  });

  it('grow strictly with each of their features (every 0.5 mm up to 30 mm)', () => {
    for (const region of WRINKLE_REGIONS) {
      for (const [name, axis, sign] of DRIVERS[region]) {
        let last = 0;
        for (let mm = 0.5; mm <= 30; mm += 0.5) {
          const v = w(moved([[name, axis, (sign * mm) / 1000]]), region);
          expect(v, `${region} by ${name}.${axis} at ${mm} mm`).toBeGreaterThan(last);
          last = v;
        }
      }
    }
  });

  it('do not grow when their features move the other way', () => {
    for (const region of WRINKLE_REGIONS)
      for (const [name, axis, sign] of DRIVERS[region])
        expect(w(moved([[name, axis, -sign * 0.01]]), region), `${region} by −${name}.${axis}`).toBe(0);
  });

  it('are unaffected by unrelated features: each region moves only with its own', () => {
    for (const region of WRINKLE_REGIONS) {
      const own = new Set(DRIVERS[region].map(([n, a]) => `${n}.${a}`));
      if (region === 'chin') own.add('Jaw.y');
      for (const name of FEATURES)
        for (const axis of ['z', 'x', 'y'] as const) {
          if (own.has(`${name}.${axis}`)) continue;
          for (const d of [-0.01, 0.01]) {
            const v = w(moved([[name, axis, d]]), region);
            expect(v, `${region} by ${name}.${axis} ${d}`).toBe(0);
          }
        }
    }
  });

  it('keep left and right separate where the face does (a left brow raise creases only the left)', () => {
    const f = moved([
      ['BrowInnerLeft', 'y', -0.006],
      ['CheekLeft', 'y', -0.01],
      ['BrowInnerRight', 'x', 0.01],
    ]);
    expect(w(f, 'forehead', 0)).toBeGreaterThan(0.4);
    expect(w(f, 'forehead', 1)).toBe(0);
    expect(w(f, 'eyeCreases', 0)).toBeGreaterThan(0.4);
    expect(w(f, 'eyeCreases', 1)).toBe(0);
    expect(w(f, 'glabella', 1)).toBeGreaterThan(0.4);
    expect(w(f, 'glabella', 0)).toBe(0);
    const nose = moved([['Nostrils', 'y', -0.004]]);
    expect(w(nose, 'noseRoot', 0)).toBe(w(nose, 'noseRoot', 1));
  });

  it('a dropped jaw relaxes the chin; the drives saturate below 1', () => {
    const lip = moved([
      ['LipLowerLeft', 'y', -0.003],
      ['LipLowerRight', 'y', -0.003],
    ]);
    const both = moved([
      ['LipLowerLeft', 'y', -0.003],
      ['LipLowerRight', 'y', -0.003],
      ['Jaw', 'y', 0.01],
    ]);
    expect(w(both, 'chin')).toBeLessThan(w(lip, 'chin'));
    expect(w(moved([['Nostrils', 'y', -1]]), 'noseRoot')).toBeLessThanOrEqual(1);
  });

  it('read the paper expressions as a face would: surprise the forehead, anger the glabella, joy the eyes', () => {
    const at = (id: string) => wrinkleWeights(blend({ [id]: 2.4 }));
    expect(at('surprised')[wrinkleIndex('forehead')]).toBeGreaterThan(0.8);
    expect(at('angry')[wrinkleIndex('glabella')]).toBeGreaterThan(0.8);
    expect(at('disgusted')[wrinkleIndex('noseRoot')]).toBeGreaterThan(0.8);
    expect(at('joy')[wrinkleIndex('eyeCreases')]).toBeGreaterThan(0.8);
    expect(at('joy')[wrinkleIndex('nasolabial')]).toBeGreaterThan(0.8);
    expect(at('joy')[wrinkleIndex('forehead')]).toBe(0);
    expect(() => wrinkleIndex('cheek' as WrinkleRegion)).toThrow(/unknown wrinkle region "cheek"/);
  });

  it('write into a given array without allocating a new one', () => {
    const out = new Float32Array(WRINKLE_WEIGHT_COUNT);
    expect(wrinkleWeights(blend({ joy: 1 }), out)).toBe(out);
  });
});
