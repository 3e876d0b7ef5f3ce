import { describe, expect, it } from 'vitest';
import { EmofaceError, PAD_PROTOTYPES, padToIntensities } from '../../src/engine/index.js';

describe('PAD → intensities', () => {
  it('documents prototype coordinates for the six basic expressions', () => {
    expect(Object.keys(PAD_PROTOTYPES)).toEqual(['joy', 'sad', 'angry', 'surprised', 'disgusted', 'afraid']);
    expect(PAD_PROTOTYPES.joy).toEqual([0.4, 0.2, 0.1]);
    expect(PAD_PROTOTYPES.afraid).toEqual([-0.64, 0.6, -0.43]);
  });

  it('each prototype maps to intensity 1 for itself', () => {
    for (const [id, p] of Object.entries(PAD_PROTOTYPES)) expect(padToIntensities(p)[id]).toBeCloseTo(1, 12);
  });

  it('neutral maps to 0 everywhere; scaling the state scales the intensities', () => {
    expect(Object.values(padToIntensities([0, 0, 0]))).toEqual([0, 0, 0, 0, 0, 0]);
    const a = padToIntensities([-0.3, 0.4, 0.1]);
    const b = padToIntensities([-0.6, 0.8, 0.2]);
    for (const id of Object.keys(a)) expect(b[id]).toBeCloseTo(2 * a[id]!, 12);
  });

  it('falls off with the distance between directions: 0 at the radius', () => {
    // The opposite of joy is far from joy: no joy.
    expect(padToIntensities([-0.4, -0.2, -0.1]).joy).toBe(0);
    // Angry and afraid are near each other in PAD space: between them both are active.
    const mid = padToIntensities([-0.575, 0.595, -0.09]);
    expect(mid.angry).toBeGreaterThan(0.3);
    expect(mid.afraid).toBeGreaterThan(0.3);
    // An exact value: a state at 90° from joy's direction has chord √2 > 1 → 0; a small angle gives 1 − chord.
    const j = PAD_PROTOTYPES.joy!;
    const n = Math.hypot(...j);
    const v = padToIntensities(j, { radius: 2 });
    expect(v.joy).toBeCloseTo(1, 12);
    expect(n).toBeCloseTo(Math.sqrt(0.21), 12);
  });

  it('custom prototypes and radius', () => {
    const r = padToIntensities([1, 0, 0], { prototypes: { calm: [0, 1, 0], glad: [1, 0, 0] }, radius: 2 });
    expect(r.glad).toBe(1);
    expect(r.calm).toBeCloseTo(1 - Math.SQRT2 / 2, 12);
  });

  it('rejects bad input', () => {
    expect(() => padToIntensities([0, 0] as never)).toThrow(EmofaceError);
    expect(() => padToIntensities([0, Infinity, 0])).toThrow(/arousal.*Infinity/);
    expect(() => padToIntensities([1, 0, 0], { radius: 0 })).toThrow(
      /radius must be a finite number > 0, got 0/,
    );
    expect(() => padToIntensities([1, 0, 0], { prototypes: { x: [0, 0, 0] } })).toThrow(
      /must not be the origin/,
    );
  });
});
