import { describe, expect, it } from 'vitest';
import {
  EXPRESSION_IDS,
  EmofaceError,
  FIELD_LENGTH,
  blend,
  createField,
  defaultExpressions,
} from '../../src/engine/index.js';

const close = (a: Float64Array, b: Float64Array) => {
  expect(a.length).toBe(b.length);
  a.forEach((v, i) => expect(v).toBeCloseTo(b[i]!, 15));
};

describe('additive blender', () => {
  it('a single emotion at intensity k is k × its vectors', () => {
    for (const id of EXPRESSION_IDS) {
      const f = blend({ [id]: 2.4 });
      const base = defaultExpressions.field(id);
      f.forEach((v, i) => expect(v).toBeCloseTo(2.4 * base[i]!, 15));
    }
  });

  it('the sum over emotions of intensity × prototype (joy 0.5 + angry 0.5 = evil)', () => {
    close(blend({ joy: 0.5, angry: 0.5 }), blend({ evil: 1 }));
    close(blend({ happy: 0.5, anger: 0.5 }), blend({ evil: 1 }));
  });

  it('is linear: doubling every intensity doubles every displacement (geometric intensity)', () => {
    const a = blend({ joy: 0.3, sad: 0.7, afraid: 0.2 });
    const b = blend({ joy: 0.6, sad: 1.4, afraid: 0.4 });
    a.forEach((v, i) => expect(b[i]).toBeCloseTo(2 * v, 15));
    const sum = blend({ joy: 0.3, surprised: 0.9 });
    const parts = [blend({ joy: 0.3 }), blend({ surprised: 0.9 })];
    sum.forEach((v, i) => expect(v).toBeCloseTo(parts[0]![i]! + parts[1]![i]!, 15));
  });

  it('mood never moves the jaw; everything else is the same as an emotion', () => {
    const emotion = blend({ surprised: 1 });
    const mood = blend({ surprised: 1 }, { mood: true });
    expect([emotion[0], emotion[2]]).toEqual([-0.005, 0.01]);
    expect(Array.from(mood.slice(0, 3))).toEqual([0, 0, 0]);
    for (let i = 3; i < FIELD_LENGTH; i++) expect(mood[i]).toBe(emotion[i]);
  });

  it('writes into a given field, overwriting it', () => {
    const out = createField().fill(7);
    const r = blend({ joy: 1 }, { out });
    expect(r).toBe(out);
    close(out, blend({ joy: 1 }));
    close(blend({}), createField());
  });

  it.each([
    [{ joy: -0.1 }, /intensity of joy must be a finite number ≥ 0, got -0.1/],
    [{ joy: NaN }, /got NaN/],
    [{ joy: Infinity }, /got Infinity/],
    [{ contempt: 1 }, /unknown expression "contempt"/],
    [{ contempt: 0 }, /unknown expression "contempt"/],
  ])('rejects %o', (input, message) => {
    expect(() => blend(input)).toThrow(EmofaceError);
    expect(() => blend(input)).toThrow(message);
  });
});
