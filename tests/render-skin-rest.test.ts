/**
 * Resting wrinkles (src/render/skin.ts, `extras.emoface.skin.wrinkleRest`): an old head of the set shows
 * its wrinkle map at rest with per-region weights, and an expression deepens them:
 * weight = rest + (1 − rest) × the expression's weight. Heads without it (today's two) are unchanged.
 */
import { describe, expect, it } from 'vitest';
import { WRINKLE_WEIGHT_COUNT, blend, createField, wrinkleWeights } from '../src/engine/index.js';
import { skinShadingOn, type SkinTextureSet } from '../src/render/skin.js';
import { OLD } from '../scripts/heads/set.js';

const EXTRAS = {
  window: [0.3, 0.3, 0.4],
  metresPerUv: 0.565,
  poreTile: 0.02,
  wrinkleHeight: 0.0006,
  wrinkleTexels: 512,
  wrinkleSplit: [0.3, 0.1],
  textures: { detail: 'SkinDetail', pores: 'SkinPores', wrinkles: 'Wrinkles' },
};
// Only src/render/ imports three: stand-ins with just what skinShadingOn touches (no GPU, no shader).
const vector = () => ({ set: () => undefined });
const texture = () => ({ repeat: vector(), offset: vector() });
const textures = () =>
  ({ detail: texture(), pores: texture(), wrinkles: texture() }) as unknown as SkinTextureSet;
const skinMesh = () =>
  ({
    material: { name: 'Skin', clone: () => ({ normalScale: vector() }) },
  }) as unknown as Parameters<typeof skinShadingOn>[0];

describe('skin shading: resting wrinkles', () => {
  it('shows the rest weights on a neutral face and deepens them with an expression', () => {
    const rest = OLD.wrinkleRest;
    const skin = skinShadingOn(skinMesh(), textures(), { ...EXTRAS, wrinkleRest: rest });
    expect([...skin.weights].map((w) => Number(w.toFixed(6)))).toEqual(rest); // before any update
    skin.update(createField());
    expect([...skin.weights].map((w) => Number(w.toFixed(6)))).toEqual(rest);
    const joy = blend({ joy: 2.4 });
    const own = wrinkleWeights(joy);
    skin.update(joy);
    for (let i = 0; i < WRINKLE_WEIGHT_COUNT; i++)
      expect(skin.weights[i], `weight ${i}`).toBeCloseTo(rest[i]! + (1 - rest[i]!) * own[i]!, 6);
    expect(Math.max(...skin.weights)).toBeLessThan(1);
  });

  it('leaves a head without wrinkleRest as it was: the expression’s weights, 0 at rest', () => {
    const skin = skinShadingOn(skinMesh(), textures(), EXTRAS);
    skin.update(createField());
    expect([...skin.weights]).toEqual(new Array(WRINKLE_WEIGHT_COUNT).fill(0));
    const joy = blend({ joy: 2.4 });
    skin.update(joy);
    expect([...skin.weights]).toEqual([...Float32Array.from(wrinkleWeights(joy))]);
  });

  it('rejects a wrinkleRest of the wrong length, naming what is allowed', () => {
    expect(() => skinShadingOn(skinMesh(), textures(), { ...EXTRAS, wrinkleRest: [0.5, 0.5] })).toThrow(
      /wrinkleRest has 2 numbers; 12 are allowed/,
    );
  });
});
