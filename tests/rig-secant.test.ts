/**
 * src/rig/secant.ts on a small mesh: fitted (secant) normal deltas of two overlapping targets follow the
 * recomputed normals of their blends better than the tangents do, keep a single target right, and the
 * sample fields are seeded and exact.
 */
import { describe, expect, it } from 'vitest';
import {
  areaNormals,
  blendNormals,
  normalDerivative,
  secantDeltas,
  weldedNormals,
} from '../src/rig/normals.js';
import { operatingFields, secantNormalDeltas } from '../src/rig/secant.js';

/** An n × n grid in the xy plane (1 cm spacing), facing +z. */
function grid(n = 9): { positions: Float64Array; indices: Uint32Array } {
  const pos: number[] = [],
    idx: number[] = [];
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) pos.push(0.01 * i, 0.01 * j, 0);
  for (let j = 0; j + 1 < n; j++)
    for (let i = 0; i + 1 < n; i++) {
      const a = j * n + i;
      idx.push(a, a + 1, a + n, a + 1, a + n + 1, a + n);
    }
  return { positions: Float64Array.from(pos), indices: Uint32Array.from(idx) };
}

/** weight(r) × axis per vertex: a smooth bump of radius 3.5 cm around (cx, cy). */
function bump(positions: Float64Array, cx: number, cy: number, axis: readonly number[]): Float64Array {
  const d = new Float64Array(positions.length);
  for (let v = 0; v < positions.length / 3; v++) {
    const r = Math.hypot(positions[3 * v]! - cx, positions[3 * v + 1]! - cy) / 0.035;
    const w = r < 1 ? (1 - r * r) ** 2 : 0;
    for (let k = 0; k < 3; k++) d[3 * v + k] = w * axis[k]!;
  }
  return d;
}

function angles(a: Float64Array, b: Float64Array): number[] {
  const out: number[] = [];
  for (let v = 0; v < a.length / 3; v++) {
    const c = a[3 * v]! * b[3 * v]! + a[3 * v + 1]! * b[3 * v + 1]! + a[3 * v + 2]! * b[3 * v + 2]!;
    out.push((Math.acos(Math.min(1, Math.max(-1, c))) * 180) / Math.PI);
  }
  return out;
}

describe('src/rig/secant.ts', () => {
  const g = grid();
  const n0 = areaNormals(g.positions, g.indices);
  // A feature pushing the skin out, and one sliding it sideways beside it: their blend turns the
  // normals by the product of their gradients, which no tangent carries.
  const deltas = [bump(g.positions, 0.04, 0.04, [0, 0, 1]), bump(g.positions, 0.05, 0.04, [1, 0, 0])];
  const tangents = deltas.map((d) => normalDerivative(g.positions, g.indices, d));
  const shaded = (dn: readonly Float64Array[], w: readonly number[]) => blendNormals(n0, dn, w);
  const truth = (w: readonly number[]) => {
    const p = Float64Array.from(g.positions);
    deltas.forEach((d, j) => d.forEach((x, i) => (p[i]! += w[j]! * x)));
    return areaNormals(p, g.indices);
  };
  const expressions = [Float64Array.of(0.012, 0.016), Float64Array.of(0.016, -0.012)];
  const fit = operatingFields(expressions, { maxGain: 1, blends: 20 });
  const fitted = secantNormalDeltas(g.positions, g.indices, deltas, tangents, fit);

  // Within the sampled range; outside it (e.g. the opposite direction of a feature, which no field of
  // non-negative intensities reaches) the secant can miss more than the tangent.
  it('follows the recomputed normals of blends at the sample gains better than the tangents', () => {
    for (const w of [
      [0.012, 0.016],
      [0.016, -0.012],
      [0.01, 0.01],
    ]) {
      const t = truth(w);
      const before = Math.max(...angles(shaded(tangents, w), t));
      const after = Math.max(...angles(shaded(fitted, w), t));
      expect(before, String(w)).toBeGreaterThan(3);
      expect(after, String(w)).toBeLessThan(before / 2);
    }
  });

  it('is pulled towards the tangents by the regularisation', () => {
    const stiff = secantNormalDeltas(g.positions, g.indices, deltas, tangents, {
      ...fit,
      regularisation: 1e9,
    });
    stiff.forEach((d, j) => d.forEach((x, i) => expect(x).toBeCloseTo(tangents[j]![i]!, 4)));
    // A one-direction target alone: its tangent is exact at any weight (src/rig/normals.ts); the fit
    // trades some of that for the blends (here 7°: two targets, the extreme case; on the heads a feature
    // alone at 2.4 stays under 10°, tests/rig-normals.test.ts).
    const w = [0, 0.016];
    expect(Math.max(...angles(shaded(tangents, w), truth(w)))).toBeLessThan(1e-4);
    expect(Math.max(...angles(shaded(stiff, w), truth(w)))).toBeLessThan(0.01);
    expect(Math.max(...angles(shaded(fitted, w), truth(w)))).toBeLessThan(10);
  });

  it('changes only the vertices the tangents turn (the deltas stay sparse)', () => {
    deltas.forEach((_d, j) => {
      for (let v = 0; v < n0.length / 3; v++) {
        const t = Math.max(...[0, 1, 2].map((k) => Math.abs(tangents[j]![3 * v + k]!)));
        if (t >= 0.05) continue;
        for (let k = 0; k < 3; k++) expect(fitted[j]![3 * v + k]).toBe(tangents[j]![3 * v + k]);
      }
    });
  });

  it('secantDeltas (normals.ts) is the tangents refined over the fields; weldedNormals needs the fields', () => {
    const a = secantDeltas(g.positions, g.indices, deltas, fit);
    expect(a).toEqual(fitted);
    const prim = { positions: g.positions, indices: g.indices };
    expect(() => weldedNormals([prim], [deltas], ['secant', 'secant'])).toThrow(/secant targets need/);
    const welded = weldedNormals([prim], [deltas], ['secant', 'secant'], 1e-6, fit);
    expect([...welded[0]!.deltas[0]!]).toEqual([...Float32Array.from(fitted[0]!)]);
  });

  it('operatingFields: the expressions scaled exactly, single features, seeded blends', () => {
    const e = [Float64Array.of(0.01, 0, 0, 0, 0.02, -0.01), Float64Array.of(0, 0, 0.005, 0.003, 0, 0)];
    const a = operatingFields(e, { seed: 3, blends: 5, maxGain: 2 });
    // 2 expressions × 4 gains + (2 + 2 non-zero features) × 2 gains + 5 blends.
    expect(a.fields).toHaveLength(8 + 8 + 5);
    expect([...a.fields[3]!]).toEqual([0.02, 0, 0, 0, 0.04, -0.02]); // the first at maxGain
    expect([...a.fields[9]!]).toEqual([0.02, 0, 0, 0, 0, 0]); // its first feature alone at maxGain
    expect(a.weights[3]).toBe(3); // an expression at maxGain: kind weight 3 × (1)²
    expect(a.weights[0]).toBeCloseTo(3 / 16, 12); // at a quarter of it: 3 × (¼)²
    expect(operatingFields(e, { seed: 3, blends: 5, maxGain: 2 })).toEqual(a);
    expect(operatingFields(e, { seed: 4, blends: 5, maxGain: 2 }).fields.slice(16)).not.toEqual(
      a.fields.slice(16),
    );
    expect(() => operatingFields([])).toThrow(/operatingFields/);
    expect(() => secantNormalDeltas(g.positions, g.indices, deltas, tangents, { fields: [[1]] })).toThrow(
      /a field has 1 weights, not 2/,
    );
  });
});
