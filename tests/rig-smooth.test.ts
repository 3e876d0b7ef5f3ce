/** src/rig/smooth.ts: Laplacian smoothing of region weights keeps the anchor exact and never grows a region. */
import { describe, expect, it } from 'vitest';
import { adjacency } from '../src/rig/geometry.js';
import { smoothWeights } from '../src/rig/smooth.js';

/** A strip of 20 vertices (a triangle fan of quads): 0 1 2 … 9 on top, 10 … 19 below. */
function strip() {
  const idx: number[] = [];
  for (let i = 0; i < 9; i++) idx.push(i, i + 1, i + 10, i + 1, i + 11, i + 10);
  return adjacency(20, Uint32Array.from(idx));
}

describe('smoothWeights', () => {
  const adj = strip();
  const w = Float32Array.from({ length: 20 }, (_, v) => {
    const i = v % 10;
    return i < 6 ? (i < 2 ? 1 : 0.2) : 0; // a steep step from 1 to 0.2, then 0 from column 6 on
  });

  it('keeps the pinned anchor exact, leaves zeros at zero and stays in [0, 1]', () => {
    const out = smoothWeights(w, adj, [0], { rounds: 20, step: 0.5 });
    expect(out[0]).toBe(1);
    for (let v = 0; v < 20; v++) {
      if (w[v] === 0) expect(out[v], `vertex ${v}`).toBe(0);
      expect(out[v]).toBeGreaterThanOrEqual(0);
      expect(out[v]).toBeLessThanOrEqual(1);
    }
  });

  it('flattens the steepest step and is linear in the weights', () => {
    const steep = (a: Float32Array) => Math.max(...[0, 1, 2, 3, 4].map((i) => Math.abs(a[i]! - a[i + 1]!)));
    const out = smoothWeights(w, adj, [0], { rounds: 5, step: 0.5 });
    expect(steep(out)).toBeLessThan(steep(w));
    const half = smoothWeights(
      Float32Array.from(w, (x) => x / 2),
      adj,
      [0],
      { rounds: 5, step: 0.5 },
    );
    for (let v = 1; v < 20; v++) expect(half[v]!).toBeCloseTo(out[v]! / 2, 2);
  });

  it('with 0 rounds returns the weights unchanged', () => {
    expect(smoothWeights(w, adj, [0], { rounds: 0, step: 0.5 })).toBe(w);
  });
});
