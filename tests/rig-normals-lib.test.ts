/** src/rig/normals.ts on small meshes: derivative, exactness, storage range, no seam across primitives. */
import { describe, expect, it } from 'vitest';
import {
  areaNormals,
  blendNormals,
  compactNormals,
  normalDeltas,
  normalDerivative,
  weldedNormals,
} from '../src/rig/normals.js';

/** A 5 × 5 grid in the xy plane (1 cm spacing), facing +z. */
function grid(): { positions: Float64Array; indices: Uint32Array } {
  const n = 5,
    pos: number[] = [],
    idx: number[] = [];
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) pos.push(0.01 * i, 0.01 * j, 0);
  for (let j = 0; j + 1 < n; j++)
    for (let i = 0; i + 1 < n; i++) {
      const a = j * n + i;
      idx.push(a, a + 1, a + n, a + 1, a + n + 1, a + n);
    }
  return { positions: Float64Array.from(pos), indices: Uint32Array.from(idx) };
}

/** A bump: weight 1 at the centre vertex, falling off with distance, times `axis`. */
function bump(positions: Float64Array, axis: readonly number[]): Float64Array {
  const d = new Float64Array(positions.length);
  for (let v = 0; v < positions.length / 3; v++) {
    const r = Math.hypot(positions[3 * v]! - 0.02, positions[3 * v + 1]! - 0.02);
    const w = Math.max(0, 1 - r / 0.025) ** 2;
    for (let k = 0; k < 3; k++) d[3 * v + k] = w * axis[k]!;
  }
  return d;
}

const angle = (a: Float64Array, b: Float64Array, v: number) =>
  (Math.acos(
    Math.min(1, a[3 * v]! * b[3 * v]! + a[3 * v + 1]! * b[3 * v + 1]! + a[3 * v + 2]! * b[3 * v + 2]!),
  ) *
    180) /
  Math.PI;

function maxAngle(a: Float64Array, b: Float64Array): number {
  let m = 0;
  for (let v = 0; v < a.length / 3; v++) m = Math.max(m, angle(a, b, v));
  return m;
}

describe('src/rig/normals.ts', () => {
  const g = grid();
  const n0 = areaNormals(g.positions, g.indices);

  it('areaNormals of a flat grid are +z', () => {
    for (let v = 0; v < n0.length / 3; v++) expect([...n0.subarray(3 * v, 3 * v + 3)]).toEqual([0, 0, 1]);
  });

  it('normalDerivative is exact after normalising for a one-direction target at any weight', () => {
    for (const axis of [
      [0, 0, 1],
      [0.6, 0, 0.8],
      [0, 1, 0],
    ]) {
      const d = bump(g.positions, axis);
      const dn = normalDerivative(g.positions, g.indices, d);
      for (const s of [0.002, 0.01, 0.03]) {
        const moved = g.positions.map((x, i) => x + s * d[i]!);
        const truth = areaNormals(moved, g.indices);
        expect(maxAngle(blendNormals(n0, [dn], [s]), truth), `${axis} × ${s}`).toBeLessThan(1e-4);
      }
    }
  });

  it('normalDerivative is first order for a mix of two fields (error shrinks with the square of the weight)', () => {
    const d1 = bump(g.positions, [0, 0, 1]);
    const d2 = g.positions.map((x, i) => (i % 3 === 0 ? (0.5 * g.positions[i + 1]!) / 0.04 : 0));
    const dn = [d1, d2].map((d) => normalDerivative(g.positions, g.indices, d));
    const err = (s: number) => {
      const moved = g.positions.map((x, i) => x + s * (d1[i]! + d2[i]!));
      return maxAngle(blendNormals(n0, dn, [s, s]), areaNormals(moved, g.indices));
    };
    expect(err(0.002)).toBeLessThan(0.5);
    expect(err(0.001) / err(0.002)).toBeLessThan(0.3);
  });

  it('normalDeltas is exact at weight 1 and within ±1, also where a vertex turns past 60°', () => {
    const d = bump(g.positions, [0, 0, 0.06]);
    const dn = normalDeltas(g.positions, g.indices, d);
    const moved = g.positions.map((x, i) => x + d[i]!);
    const truth = areaNormals(moved, g.indices);
    expect(maxAngle(blendNormals(n0, [dn], [1]), truth)).toBeLessThan(1e-4);
    expect(maxAngle(n0, truth)).toBeGreaterThan(60);
    expect(Math.max(...dn.map(Math.abs))).toBeLessThanOrEqual(1 + 1e-12);
  });

  it('normalDeltas on a fold-over: exact where the vertex does not flip, bounded and non-zero where it does', () => {
    const d = bump(g.positions, [0.03, 0, 0.04]);
    const dn = normalDeltas(g.positions, g.indices, d);
    const truth = areaNormals(
      g.positions.map((x, i) => x + d[i]!),
      g.indices,
    );
    const shaded = blendNormals(n0, [dn], [1]);
    let flipped = 0;
    for (let v = 0; v < n0.length / 3; v++) {
      expect(
        Math.hypot(n0[3 * v]! + dn[3 * v]!, n0[3 * v + 1]! + dn[3 * v + 1]!, n0[3 * v + 2]! + dn[3 * v + 2]!),
      ).toBeGreaterThan(0.1);
      if (truth[3 * v + 2]! < 0) flipped++;
      else expect(angle(shaded, truth, v)).toBeLessThan(1e-4);
    }
    expect(flipped).toBeGreaterThan(0);
    expect(Math.max(...dn.map(Math.abs))).toBeLessThanOrEqual(1);
  });

  it('weldedNormals gives a surface split in two primitives the normals of the whole (no seam)', () => {
    const d = bump(g.positions, [0, 0, 1]);
    // Split the triangles in two halves; each primitive keeps all vertices (a seam at the split).
    const half = g.indices.length / 2;
    const prims = [g.indices.subarray(0, half), g.indices.subarray(half)].map((indices) => ({
      positions: g.positions,
      indices,
    }));
    const out = weldedNormals(prims, [[d], [d]], ['firstOrder']);
    const whole = normalDerivative(g.positions, g.indices, d);
    for (const p of out) {
      for (let i = 0; i < whole.length; i++) expect(p.deltas[0]![i]).toBeCloseTo(whole[i]!, 4);
      for (let i = 0; i < n0.length; i++) expect(p.normals[i]).toBeCloseTo(n0[i]!, 6);
    }
    // Each half alone would have a seam: different normals along the split.
    const alone = normalDerivative(g.positions, prims[0]!.indices, d);
    expect(alone.some((x, i) => Math.abs(x - whole[i]!) > 1e-3)).toBe(true);
  });

  it('compactNormals drops components under the floor and keeps the rest to 12 bits of mantissa', () => {
    const c = compactNormals([1e-5, -2e-5, 0.123456789, -300.1234]);
    expect(c[0]).toBe(0);
    expect(c[1]).toBe(0);
    expect(Math.abs(c[2]! - 0.123456789) / 0.123456789).toBeLessThan(2.5e-4);
    expect(Math.abs(c[3]! + 300.1234) / 300.1234).toBeLessThan(2.5e-4);
  });
});
