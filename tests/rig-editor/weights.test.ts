import { describe, expect, it } from 'vitest';
import { FEATURES, type FeatureName } from '../../src/engine/index.js';
import { weldPrimitives, type PrimitiveGeometry } from '../../src/rig/mesh.js';
import { WEIGHT_EPSILON, falloffWeight } from '../../src/rig/falloff.js';
import { DEFAULT_REGIONS, GUIDED_ORDER, mirrorFeature } from '../../src/rig/params.js';
import { mirrorLeftToRight } from '../../src/rig/autoplace.js';
import { computeWeights, splitLines, type AnchorPositions, type Vec3 } from '../../src/rig/weights.js';

/** A flat 0.2 × 0.24 m grid in the plane z = 0, 2 mm cells split into two primitives (top and bottom half). */
function grid(step = 0.002): PrimitiveGeometry[] {
  const make = (y0: number, y1: number): PrimitiveGeometry => {
    const xs = Math.round(0.2 / step),
      ys = Math.round((y1 - y0) / step);
    const positions: number[] = [];
    const indices: number[] = [];
    for (let j = 0; j <= ys; j++)
      for (let i = 0; i <= xs; i++) positions.push(-0.1 + i * step, y0 + j * step, 0);
    const id = (i: number, j: number) => j * (xs + 1) + i;
    for (let j = 0; j < ys; j++)
      for (let i = 0; i < xs; i++)
        // Diagonals mirrored across x = 0, so the mesh (and its edge distances) is left-right symmetric.
        if (i < xs / 2)
          indices.push(id(i, j), id(i + 1, j), id(i, j + 1), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
        else indices.push(id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1));
    return { positions, indices };
  };
  return [make(-0.14, -0.04), make(-0.04, 0.1)];
}

/** The bundled male anchors projected onto z = 0 and snapped to the 2 mm grid. */
function anchorsOnGrid(): AnchorPositions {
  const snap = (v: number) => Math.round(v / 0.002) * 0.002;
  const T: Record<string, Vec3> = {
    Jaw: [0, -0.1, 0],
    Nostrils: [0, -0.06, 0],
    LipLowerLeft: [0.012, -0.074, 0],
    LipUpperLeft: [0.012, -0.066, 0],
    LipCornerLeft: [0.024, -0.07, 0],
    CheekLeft: [0.032, -0.032, 0],
    LidLowerLeft: [0.03, -0.006, 0],
    LidUpperLeft: [0.03, 0.004, 0],
    BrowInnerLeft: [0.016, 0.022, 0],
    BrowOuterLeft: [0.05, 0.022, 0],
  };
  const out = {} as Record<FeatureName, Vec3>;
  for (const f of FEATURES) {
    const src = T[f] ?? T[mirrorFeature(f)]!;
    const sx = T[f] ? 1 : -1;
    out[f] = [snap(sx * src[0]), snap(src[1]), 0];
  }
  return out;
}

describe('falloffWeight', () => {
  const r = { radius: 0.02, peak: 1, falloff: 0 };
  it('is peak at the anchor and peak·(1 − (d/R)²)² inside, 0 from R on (the bundled formula)', () => {
    expect(falloffWeight(0, r)).toBe(1);
    expect(falloffWeight(0.01, r)).toBeCloseTo(0.5625, 12); // (1 − 0.25)²
    expect(falloffWeight(0.01, { ...r, peak: 0.5 })).toBeCloseTo(0.28125, 12);
    expect(falloffWeight(0.02, r)).toBe(0);
    expect(falloffWeight(0.05, r)).toBe(0);
    expect(falloffWeight(Infinity, r)).toBe(0);
  });
  it('keeps the peak over the plateau (falloff·R) and falls to 0 at R', () => {
    const p = { ...r, falloff: 0.5 };
    expect(falloffWeight(0.009, p)).toBe(1);
    expect(falloffWeight(0.015, p)).toBeCloseTo(0.5625, 12); // t = 0.5
    expect(falloffWeight(0.0199999, p)).toBe(0); // below the weight epsilon
  });
  it('drops weights below the epsilon and is monotone', () => {
    let prev = Infinity;
    for (let d = 0; d <= 0.02; d += 0.0005) {
      const w = falloffWeight(d, r);
      expect(w).toBeLessThanOrEqual(prev);
      expect(w === 0 || w >= WEIGHT_EPSILON).toBe(true);
      prev = w;
    }
  });
});

describe('mirroring', () => {
  it('pairs every Left feature with its Right and keeps midline features', () => {
    for (const f of FEATURES) expect(mirrorFeature(mirrorFeature(f))).toBe(f);
    expect(mirrorFeature('BrowInnerLeft')).toBe('BrowInnerRight');
    expect(mirrorFeature('Jaw')).toBe('Jaw');
    const placed = new Set(GUIDED_ORDER.flatMap((f) => [f, mirrorFeature(f)]));
    expect(placed.size).toBe(18);
  });
  it('mirrors left anchors to the right across the midline, snapped to the surface', () => {
    const mesh = weldPrimitives(grid());
    const a = anchorsOnGrid();
    const moved = { ...a, CheekLeft: [0.04, -0.03, 0] as Vec3 };
    const m = mirrorLeftToRight(mesh, moved);
    expect(m.CheekRight[0]).toBeCloseTo(-0.04, 9);
    expect(m.CheekRight[1]).toBeCloseTo(-0.03, 9);
    expect(m.Jaw).toEqual(a.Jaw);
  });
  it('gives mirror-image weights for mirrored anchors on a symmetric mesh', () => {
    const mesh = weldPrimitives(grid());
    const w = computeWeights({ mesh, anchors: anchorsOnGrid(), regions: DEFAULT_REGIONS });
    const P = mesh.positions;
    const index = new Map<string, number>();
    for (let v = 0; v < P.length / 3; v++)
      index.set(`${Math.round(P[3 * v]! * 1e5)},${Math.round(P[3 * v + 1]! * 1e5)}`, v);
    for (const f of ['CheekLeft', 'LipUpperLeft', 'LidLowerLeft', 'BrowOuterLeft'] as const) {
      const l = w[f]!,
        r = w[mirrorFeature(f)]!;
      let worst = 0;
      for (let v = 0; v < P.length / 3; v++) {
        const u = index.get(`${Math.round(-P[3 * v]! * 1e5)},${Math.round(P[3 * v + 1]! * 1e5)}`)!;
        worst = Math.max(worst, Math.abs(l[v]! - r[u]!));
      }
      expect(worst, f).toBeLessThan(1e-6);
    }
  });
});

describe('computeWeights', () => {
  const mesh = weldPrimitives(grid());
  const anchors = anchorsOnGrid();
  const w = computeWeights({ mesh, anchors, regions: DEFAULT_REGIONS });
  const P = mesh.positions;
  const n = P.length / 3;

  it('welds the two primitives into one surface (shared seam row)', () => {
    expect(n).toBe(101 * 121);
    expect(mesh.maps[0]![mesh.maps[0]!.length - 1]).toBe(mesh.maps[1]![101 - 1]);
  });

  it('gives every feature weights in [0, 1], peak at its anchor, 0 beyond its radius', () => {
    for (const f of FEATURES) {
      const arr = w[f]!;
      const r = DEFAULT_REGIONS[f];
      let max = 0,
        min = Infinity,
        reach = 0;
      for (let v = 0; v < n; v++) {
        max = Math.max(max, arr[v]!);
        min = Math.min(min, arr[v]!);
        if (arr[v]! > 0)
          reach = Math.max(reach, Math.hypot(P[3 * v]! - anchors[f][0], P[3 * v + 1]! - anchors[f][1]));
      }
      expect(min, f).toBe(0);
      expect(max, f).toBeCloseTo(r.peak, 6);
      expect(reach, f).toBeLessThan(r.radius); // straight distance ≤ surface distance < R
    }
  });

  it('keeps upper and lower lips apart at the mouth line, and upper and lower lids at the eye line', () => {
    const lines = splitLines(anchors);
    const bad = { upperLip: 0, lowerLip: 0, jaw: 0, lidOverlap: 0, upperLid: 0 };
    let upperLip = 0;
    for (let v = 0; v < n; v++) {
      const x = P[3 * v]!,
        y = P[3 * v + 1]!;
      const above = y >= lines.mouthY(x);
      if (w.LipUpperLeft![v]! > 0 || w.LipUpperRight![v]! > 0) {
        upperLip++;
        if (!above) bad.upperLip++;
      }
      if ((w.LipLowerLeft![v]! > 0 || w.LipLowerRight![v]! > 0) && above) bad.lowerLip++;
      if (w.Jaw![v]! > 0 && above) bad.jaw++;
      if (w.LidUpperLeft![v]! > 0 && w.LidLowerLeft![v]! > 0) bad.lidOverlap++;
      if (w.LidUpperLeft![v]! > 0 && y < lines.eyeY.left) bad.upperLid++;
    }
    expect(upperLip).toBeGreaterThan(20);
    expect(bad).toEqual({ upperLip: 0, lowerLip: 0, jaw: 0, lidOverlap: 0, upperLid: 0 });
  });

  it('fades regions with avoidLids to 0 where the lids are fully weighted', () => {
    const peak = DEFAULT_REGIONS.LidUpperLeft.peak; // ≥ 0.5: full fade
    const v = Array.from({ length: n }, (_, i) => i).find(
      (i) => Math.abs(w.LidUpperLeft![i]! - peak) < 1e-6,
    )!;
    expect(v).toBeDefined();
    expect(w.BrowInnerLeft![v]).toBe(0);
    expect(w.CheekLeft![v]).toBe(0);
  });

  it('computes only the features asked for, the same as in a full run', () => {
    const one = computeWeights({ mesh, anchors, regions: DEFAULT_REGIONS }, ['CheekLeft']);
    expect(Object.keys(one)).toEqual(['CheekLeft']);
    expect(one.CheekLeft).toEqual(w.CheekLeft);
  });
});

describe('unconnected parts', () => {
  it('copy the weights of the skin under them when they come within 4 mm, and stay still when farther', () => {
    const patch = (z: number): PrimitiveGeometry => ({
      positions: [0.03, -0.032, z, 0.034, -0.032, z, 0.032, -0.028, z],
      indices: [0, 1, 2],
    });
    const mesh = weldPrimitives([...grid(), patch(0.002), patch(0.01)]);
    const w = computeWeights({ mesh, anchors: anchorsOnGrid(), regions: DEFAULT_REGIONS }, [
      'CheekLeft',
    ]).CheekLeft!;
    const near = mesh.maps[2]!,
      far = mesh.maps[3]!;
    for (const v of near) {
      expect(mesh.follow[v]).toBeGreaterThanOrEqual(0);
      expect(w[v]).toBe(w[mesh.follow[v]!]);
      expect(w[v]).toBeGreaterThan(0.3);
    }
    for (const v of far) {
      expect(mesh.follow[v]).toBe(-1);
      expect(w[v]).toBe(0);
    }
  });
});
