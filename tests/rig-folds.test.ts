/** src/rig/folds.ts: the flipped-triangle test and the glabella zone's edges. */
import { describe, expect, it } from 'vitest';
import { GLABELLA_TOLERANCE, countFolds, foldedTriangles, glabellaZone } from '../src/rig/folds.js';

describe('glabellaZone', () => {
  // Inner-brow anchors at x = ±0.016 m; triangles near the midline, at the brows' height, on the front.
  const anchors = [
    [0.016, 0.05, 0.1],
    [-0.016, 0.05, 0.1],
  ] as const;
  /** One triangle whose first vertex is at x = `x`, the other two 1 mm inside towards the midline. */
  const triangle = (x: number) => {
    const s = Math.sign(x) || 1;
    return [x, 0.05, 0.1, x - s * 0.001, 0.051, 0.1, x - s * 0.001, 0.049, 0.1];
  };
  const zoneOf = (x: number) =>
    glabellaZone({ positions: triangle(x), indices: [0, 1, 2], anchors: [anchors[0], anchors[1]] })[0];

  it('takes triangles between the anchors', () => {
    expect(zoneOf(0.005)).toBe(true);
    expect(zoneOf(-0.005)).toBe(true);
  });

  it('leaves out a triangle on an anchor vertex, however its x is rounded (float32, 1 µm JSON)', () => {
    for (const dx of [0, 5e-7, -5e-7, 3e-9, GLABELLA_TOLERANCE / 2]) {
      expect(zoneOf(0.016 - Math.abs(dx)), `left ${dx}`).toBe(false);
      expect(zoneOf(-0.016 + Math.abs(dx)), `right ${dx}`).toBe(false);
    }
    expect(zoneOf(0.016 - 2 * GLABELLA_TOLERANCE)).toBe(true);
  });

  it('leaves out a triangle with a vertex on the band edge, however it is rounded', () => {
    const P = triangle(0.005);
    for (const dy of [0, 5e-7, -5e-7]) {
      // Vertex 0 on the band's lower edge (25 mm below the anchors), the other two 2–3 mm above it.
      const low = P.map((v, i) => (i % 3 === 1 ? v - 0.025 - (i === 1 ? dy : -0.002) : v));
      expect(
        glabellaZone({ positions: low, indices: [0, 1, 2], anchors: [anchors[0], anchors[1]] })[0],
        `${dy}`,
      ).toBe(false);
    }
  });

  it('leaves out triangles outside the band or behind the face', () => {
    const P = triangle(0.005);
    const up = P.map((v, i) => (i % 3 === 1 ? v + 0.03 : v));
    const back = P.map((v, i) => (i % 3 === 2 ? v - 0.03 : v));
    const zone = (positions: number[]) =>
      glabellaZone({ positions, indices: [0, 1, 2], anchors: [anchors[0], anchors[1]] })[0];
    expect(zone(up)).toBe(false);
    expect(zone(back)).toBe(false);
  });
});

describe('foldedTriangles', () => {
  const P = [0, 0, 0, 1, 0, 0, 0, 1, 0];
  it('flags a triangle whose normal turns past 90°, counted by countFolds', () => {
    // Vertex 1 moves across vertex 0 by 2 m per unit gain: at gain 0.4 the triangle shrinks, at 0.6 it flips.
    const delta = [0, 0, 0, -2, 0, 0, 0, 0, 0];
    expect(foldedTriangles({ positions: P, indices: [0, 1, 2], delta, gain: 0.4 })).toEqual([false]);
    const flipped = foldedTriangles({ positions: P, indices: [0, 1, 2], delta, gain: 0.6 });
    expect(flipped).toEqual([true]);
    expect(countFolds(flipped, [true])).toEqual({ triangles: 1, folded: 1, inZone: 1, total: 1, outside: 0 });
  });
});
