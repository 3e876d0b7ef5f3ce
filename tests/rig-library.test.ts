/**
 * The one rig library (src/rig/) shared by the heads build (scripts/heads/) and the rig editor: the
 * falloff, the lid and midline fades, the lids, the blink and the target combination. The heads build's
 * byte-identity is tests/rig-build.test.ts; the editor's own behaviour is tests/rig-editor/.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { FEATURES, type FeatureName } from '../src/engine/index.js';
import { blinkAngles, blinkDeltas } from '../src/rig/blink.js';
import { WEIGHT_EPSILON, cleanWeight, lidFade, midlineFactor, smoothstep } from '../src/rig/falloff.js';
import { disjointLids, rotateLids } from '../src/rig/lids.js';
import { weldPrimitives, nearestVertex, type PrimitiveGeometry } from '../src/rig/mesh.js';
import { BUNDLED_REGIONS, DEFAULT_REGIONS, type RegionSettings } from '../src/rig/params.js';
import { importRig } from '../src/rig/format.js';
import { combineTargets } from '../src/rig/targets.js';
import { fitNoFold, fitRegion, fitTogether, lidColumnCap } from '../src/rig/cheek.js';
import { foldedTriangles } from '../src/rig/folds.js';
import {
  computeWeights,
  finishRegion,
  geodesicWeights,
  type AnchorPositions,
  type Vec3,
} from '../src/rig/weights.js';

/** A flat 0.16 × 0.2 m grid in z = 0 (2 mm cells), x from −0.08 to 0.08, y from −0.12 to 0.08. */
function grid(): PrimitiveGeometry {
  const step = 0.002,
    xs = 80,
    ys = 100;
  const positions: number[] = [];
  const indices: number[] = [];
  for (let j = 0; j <= ys; j++)
    for (let i = 0; i <= xs; i++) positions.push(-0.08 + i * step, -0.12 + j * step, 0);
  const id = (i: number, j: number) => j * (xs + 1) + i;
  for (let j = 0; j < ys; j++)
    for (let i = 0; i < xs; i++)
      indices.push(id(i, j), id(i + 1, j), id(i, j + 1), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return { positions, indices };
}

/** The bundled male's anchors (public/heads/male.rig.json) flattened onto z = 0. */
function anchors(): AnchorPositions {
  const rig = JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')) as {
    anchors: { feature: FeatureName; position: number[] }[];
  };
  return Object.fromEntries(
    rig.anchors.map((a) => [a.feature, [a.position[0]!, a.position[1]!, 0]]),
  ) as never;
}

describe('falloff.ts', () => {
  it('smoothstep is 0 below a, 1 above b, ½ at the middle', () => {
    expect(smoothstep(0, 0.5, -1)).toBe(0);
    expect(smoothstep(0, 0.5, 0.25)).toBe(0.5);
    expect(smoothstep(0, 0.5, 2)).toBe(1);
  });
  it('cleanWeight clamps to [0, 1] and drops weights below the epsilon', () => {
    expect(cleanWeight(1.5)).toBe(1);
    expect(cleanWeight(-0.2)).toBe(0);
    expect(cleanWeight(WEIGHT_EPSILON / 2)).toBe(0);
    expect(cleanWeight(0.3)).toBe(0.3);
  });
  it('the lid fade is 1 off the lids and 0 from lid weight 0.5; the midline factor is 0 across the midline', () => {
    expect(lidFade(0)).toBe(1);
    expect(lidFade(0.5)).toBe(0);
    expect(midlineFactor(-0.001, 1, 0.016)).toBe(0);
    expect(midlineFactor(0.008, 1, 0.016)).toBe(0.5);
    expect(midlineFactor(-0.02, -1, 0.016)).toBe(1);
  });
  it('the shared midline factor is ½ on the midline, 0 from width/2 past it, and sums to 1 with its mirror', () => {
    expect(midlineFactor(0, 1, 0.024, true)).toBe(0.5);
    expect(midlineFactor(-0.012, 1, 0.024, true)).toBe(0);
    expect(midlineFactor(0.012, 1, 0.024, true)).toBe(1);
    expect(midlineFactor(0.012, -1, 0.024, true)).toBe(0);
    for (const x of [-0.011, -0.004, 0.001, 0.007])
      expect(midlineFactor(x, 1, 0.024, true) + midlineFactor(x, -1, 0.024, true)).toBeCloseTo(1, 12);
  });
});

describe('geodesicWeights (the one region formula)', () => {
  const mesh = weldPrimitives([grid()]);
  const P = mesh.positions;
  const n = P.length / 3;

  it('is peak·(1 − (d/R)²)² × lid fade × midline fade, as the bundled heads wrote it out', () => {
    // falloff 0, avoidLids, midlineFade 16 mm (not shared), unsmoothed: the earlier inner brows.
    const region: RegionSettings = { ...BUNDLED_REGIONS.BrowInnerLeft, radius: 0.04, midlineFade: 0.016 };
    expect(region.midlineShare).toBe(true);
    delete (region as { midlineShare?: boolean }).midlineShare;
    const seed = nearestVertex(mesh, [0.016, 0.02, 0]);
    const lid = (v: number) => Math.max(0, 1 - Math.hypot(P[3 * v]! - 0.03, P[3 * v + 1]!) / 0.02);
    const w = geodesicWeights(P, mesh.adjacency, seed, () => true, region, 1, lid);
    // The bundled heads' formula before the library (scripts/heads/rig.ts), on the grid's straight rows.
    let checked = 0;
    for (let v = 0; v < n; v++) {
      const dx = P[3 * v]! - P[3 * seed]!,
        dy = P[3 * v + 1]! - P[3 * seed + 1]!;
      if (dy !== 0 || Math.abs(dx) >= region.radius) continue; // edge distance = straight distance on a row
      const t = Math.abs(dx) / region.radius;
      const raw =
        region.peak * (1 - t * t) ** 2 * (1 - smoothstep(0, 0.5, lid(v))) * smoothstep(0, 0.016, P[3 * v]!);
      expect(w[v]!, `x=${P[3 * v]}`).toBeCloseTo(raw < WEIGHT_EPSILON ? 0 : raw, 6);
      checked++;
    }
    expect(checked).toBeGreaterThan(30);
    for (let v = 0; v < n; v++) if (P[3 * v]! <= 0) expect(w[v]).toBe(0);
  });

  it('lidRamp ramps the weight linearly from the anchor to the skin the lid fade zeroes', () => {
    // A lid band at y ≥ 0.01 (lid weight 1), an anchor 24 mm below it: on the column through the anchor
    // the weight is min(falloff, d_lid / (d_anchor + d_lid)), linear towards the lid.
    const lid = (v: number) => (P[3 * v + 1]! >= 0.01 ? 1 : 0);
    const seed = nearestVertex(mesh, [0.03, -0.014, 0]);
    const region: RegionSettings = { radius: 0.045, peak: 1, falloff: 0, side: 'both', avoidLids: true };
    const plain = geodesicWeights(P, mesh.adjacency, seed, () => true, region, 1, lid);
    const ramp = geodesicWeights(P, mesh.adjacency, seed, () => true, { ...region, lidRamp: true }, 1, lid);
    expect(ramp[seed]).toBe(1);
    let checked = 0;
    for (let v = 0; v < n; v++) {
      if (Math.abs(P[3 * v]! - P[3 * seed]!) > 1e-9) continue;
      const y = P[3 * v + 1]!;
      expect(ramp[v]!).toBeLessThanOrEqual(plain[v]! + 1e-7);
      if (y > P[3 * seed + 1]! && y < 0.01) {
        const da = y - P[3 * seed + 1]!,
          dl = 0.01 - y;
        const want = Math.min(plain[v]!, dl / (da + dl));
        expect(ramp[v]!, `y=${y}`).toBeCloseTo(want < WEIGHT_EPSILON ? 0 : want, 5);
        checked++;
      }
      if (y >= 0.01) expect(ramp[v]).toBe(0);
    }
    expect(checked).toBeGreaterThan(8);
  });

  it('lateralStretch reaches R·(1 + k) straight outward and R towards the midline and straight up', () => {
    const seed = nearestVertex(mesh, [0.024, -0.07, 0]);
    const region: RegionSettings = { radius: 0.03, peak: 1, falloff: 0, side: 'both', avoidLids: false };
    const k = 0.5;
    const w = geodesicWeights(P, mesh.adjacency, seed, () => true, { ...region, lateralStretch: k }, 1, null);
    const f = (d: number, R: number) => {
      const t = d / R;
      const x = t < 1 ? (1 - t * t) ** 2 : 0;
      return x < WEIGHT_EPSILON ? 0 : x;
    };
    let out = 0,
      medial = 0,
      up = 0;
    for (let v = 0; v < n; v++) {
      const dx = P[3 * v]! - P[3 * seed]!,
        dy = P[3 * v + 1]! - P[3 * seed + 1]!;
      if (dy === 0 && dx > 0) {
        // Straight outward (+x for a left feature): the radius is R·(1 + k).
        expect(w[v]!, `dx=${dx}`).toBeCloseTo(f(dx, region.radius * (1 + k)), 5);
        out++;
      } else if (dy === 0 && dx < 0) {
        expect(w[v]!, `dx=${dx}`).toBeCloseTo(f(-dx, region.radius), 5);
        medial++;
      } else if (Math.abs(dx) < 1e-9 && dy !== 0) {
        // Straight up or down: cos θ = 0, the plain radius.
        expect(w[v]!, `dy=${dy}`).toBeCloseTo(f(Math.abs(dy), region.radius), 5);
        up++;
      }
    }
    expect([out, medial, up].every((c) => c > 10)).toBe(true);
    // The mirror partner (side −1) stretches towards −x instead.
    const right = geodesicWeights(
      P,
      mesh.adjacency,
      seed,
      () => true,
      { ...region, lateralStretch: k },
      -1,
      null,
    );
    const probe = nearestVertex(mesh, [0.024 - 0.036, -0.07, 0]);
    expect(right[probe]!).toBeGreaterThan(0);
    expect(w[probe]).toBe(0);
  });

  it('gives the editor the weights the heads build gets for the same anchors and parameters', () => {
    const a = anchors();
    const regions = { ...DEFAULT_REGIONS } as Record<FeatureName, RegionSettings>;
    const checkedFeatures = [
      'LipCornerLeft',
      'BrowInnerLeft',
      'CheekLeft',
      'Nostrils',
      'LipUpperLeft',
    ] as const;
    for (const f of checkedFeatures) regions[f] = { ...BUNDLED_REGIONS[f], kind: 'geodesic', side: 'both' };
    const editor = computeWeights({ mesh, anchors: a, regions });
    const lidSum = new Float32Array(n);
    for (const f of FEATURES.filter((f) => f.startsWith('Lid')))
      for (let v = 0; v < n; v++) lidSum[v]! += editor[f]![v]!;
    for (const f of checkedFeatures) {
      // The calls scripts/heads/rig.ts makes, with the editor's lid weights as the lid weights: the
      // column ramp against the lower lid of the region's eye, then the fit to the design moves.
      const seed = nearestVertex(mesh, a[f]);
      const scale = regions[f].lidFadeScale ?? 1;
      const share = regions[f].lidShare;
      const cap =
        share !== undefined
          ? lidColumnCap({ positions: P, anchor: seed, lid: editor.LidLowerLeft!, share })
          : null;
      const finished = finishRegion(
        geodesicWeights(
          P,
          mesh.adjacency,
          seed,
          () => true,
          regions[f],
          1,
          (v) => scale * lidSum[v]!,
        ),
        mesh.adjacency,
        seed,
        regions[f],
        cap,
      );
      const pinned = FEATURES.map((g) => nearestVertex(mesh, a[g]));
      const alone = fitRegion(finished, {
        positions: P,
        indices: mesh.indices,
        pinned,
        region: regions[f],
        lowerLid: share !== undefined ? editor.LidLowerLeft! : null,
      });
      // The nostrils then fitted together with every other region (cheek.ts fitTogether).
      const others = Object.fromEntries(FEATURES.filter((g) => g !== f).map((g) => [g, editor[g]!]));
      const heads = regions[f].fitTogether
        ? fitTogether(alone, { positions: P, indices: mesh.indices, pinned, feature: f, others })
        : alone;
      expect(editor[f], f).toEqual(heads);
      expect(
        heads.some((w) => w > 0.3),
        f,
      ).toBe(true);
    }
  });

  it('shares the midline between the editor’s default inner brows (midlineShare, as the bundled heads)', () => {
    expect(DEFAULT_REGIONS.BrowInnerLeft).toMatchObject({ midlineFade: 0.024, midlineShare: true, peak: 1 });
    const w = computeWeights({ mesh, anchors: anchors(), regions: DEFAULT_REGIONS }, [
      'BrowInnerLeft',
      'BrowInnerRight',
    ]);
    let shared = 0;
    for (let v = 0; v < n; v++) {
      // Nothing past 12 mm on the other side; on the midline both reach the skin.
      if (P[3 * v]! <= -0.012) expect(w.BrowInnerLeft![v]).toBe(0);
      if (P[3 * v]! >= 0.012) expect(w.BrowInnerRight![v]).toBe(0);
      if (P[3 * v]! === 0 && Math.abs(P[3 * v + 1]! - anchors().BrowInnerLeft[1]) < 0.008) {
        expect(w.BrowInnerLeft![v]).toBeGreaterThan(0.1);
        expect(w.BrowInnerRight![v]).toBeGreaterThan(0.1);
        shared++;
      }
    }
    expect(shared).toBeGreaterThan(0);
    // Neither reaches the other's anchor, so each anchor moves exactly its own Table 1 vector.
    const a = anchors();
    expect(w.BrowInnerRight![nearestVertex(mesh, a.BrowInnerLeft)]).toBe(0);
    expect(w.BrowInnerLeft![nearestVertex(mesh, a.BrowInnerLeft)]).toBe(1);
  });

  it('reads the bundled heads’ midlineFade back into the editor (importRig)', () => {
    const rig = importRig(JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')));
    expect(rig.regions.BrowInnerLeft).toMatchObject({ midlineFade: 0.024, midlineShare: true, peak: 1 });
    expect(rig.regions.BrowOuterLeft.midlineFade).toBeUndefined();
    expect(rig.regions.BrowOuterLeft.midlineShare).toBeUndefined();
  });

  it('reads the bundled heads’ falloff plateau back into the editor (importRig)', () => {
    const rig = importRig(JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')));
    expect(rig.regions.Nostrils.falloff).toBe(BUNDLED_REGIONS.Nostrils.falloff);
    expect(rig.regions.Nostrils.falloff).toBeGreaterThan(0);
    expect(rig.regions.CheekLeft.falloff).toBe(0);
  });

  it('gives the editor the bundled smoothing, column ramp and fit: defaults, and read back from a bundled rig (importRig)', () => {
    const close = (got: readonly number[] | undefined, want: number[]) => {
      expect(got?.length).toBe(want.length);
      want.forEach((m, i) => expect(got![i]).toBeCloseTo(m, 9));
    };
    expect(DEFAULT_REGIONS.CheekLeft.smoothRounds).toBe(10);
    close(DEFAULT_REGIONS.CheekLeft.fitMoves, [0.0264, -0.0096]);
    expect(DEFAULT_REGIONS.CheekLeft.lidShare).toBeCloseTo(1.7 / 11, 12);
    expect(DEFAULT_REGIONS.CheekLeft.lidRamp).toBeUndefined();
    expect(DEFAULT_REGIONS.CheekLeft.lidFadeScale).toBeUndefined();
    expect(DEFAULT_REGIONS.LidUpperLeft.smoothRounds).toBe(10);
    close(DEFAULT_REGIONS.LidUpperLeft.fitMoves, [0.0072, -0.0048]);
    close(DEFAULT_REGIONS.LidLowerRight.fitMoves, [0.006, -0.0048]);
    expect(DEFAULT_REGIONS.LipCornerLeft.smoothRounds).toBeUndefined();
    expect(DEFAULT_REGIONS.LipCornerLeft.lateralStretch).toBeUndefined();
    expect(DEFAULT_REGIONS.LipCornerLeft.fitMoves).toBeUndefined();
    expect(DEFAULT_REGIONS.Nostrils.fitTogether).toBe(true);
    expect(DEFAULT_REGIONS.LipUpperLeft.fitTogether).toBeUndefined();
    const rig = importRig(JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')));
    expect(rig.regions.CheekLeft.smoothRounds).toBe(10);
    close(rig.regions.CheekLeft.fitMoves, [0.0264, -0.0096]);
    expect(rig.regions.CheekLeft.lidShare).toBeCloseTo(1.7 / 11, 6);
    expect(rig.regions.BrowOuterLeft.smoothRounds).toBe(60);
    expect(rig.regions.BrowOuterLeft.lidRamp).toBeUndefined();
    expect(rig.regions.LipCornerLeft.lateralStretch).toBeUndefined();
    expect(() =>
      importRig({
        ...JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')),
        anchors: [
          {
            feature: 'LipCornerLeft',
            position: [0, 0, 0],
            region: { kind: 'geodesic', radius: 0.042, peak: 1, lateralStretch: -1 },
          },
        ],
      }),
    ).toThrow(/lateralStretch = -1, expected 0 ≤ x ≤ 4/);
    expect(rig.regions.BrowOuterLeft.fitMoves).toBeUndefined();
    expect(rig.regions.Nostrils.fitTogether).toBe(true);
    expect(rig.regions.BrowOuterLeft.fitTogether).toBeUndefined();
    for (const [k, bad, msg] of [
      ['fitTogether', 'yes', /fitTogether = "yes", expected true or false/],
      ['lidShare', 1, /lidShare = 1, expected 0 ≤ x < 1/],
      ['fitMoves', [0.01, 'up'], /fitMoves = \[0.01,"up"\], expected up to 8 moves/],
    ] as const)
      expect(() =>
        importRig({
          ...JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')),
          anchors: [
            {
              feature: 'Jaw',
              position: [0, 0, 0],
              region: { kind: 'geodesic', radius: 0.01, peak: 1, [k]: bad },
            },
          ],
        }),
      ).toThrow(msg);
    expect(() =>
      importRig({
        ...JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')),
        anchors: [
          {
            feature: 'Jaw',
            position: [0, 0, 0],
            region: { kind: 'geodesic', radius: 0.01, peak: 1, lidRamp: 1 },
          },
        ],
      }),
    ).toThrow(/lidRamp = 1, expected true or false/);
    expect(() =>
      importRig({
        ...JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')),
        anchors: [
          {
            feature: 'Jaw',
            position: [0, 0, 0],
            region: { kind: 'geodesic', radius: 0.01, peak: 1, smoothRounds: 1.5 },
          },
        ],
      }),
    ).toThrow(/smoothRounds = 1.5, expected an integer ≥ 0/);
  });
});

describe('cheek.ts (the column ramp and the fit to design moves)', () => {
  const mesh = weldPrimitives([grid()]);
  const P = mesh.positions;
  const n = P.length / 3;
  // A lower lid below an eye opening at y = 0.01: weight rising from 0 at y = 0 to 1 at its margin.
  const lid = Float32Array.from({ length: n }, (_, v) => {
    const y = P[3 * v + 1]!;
    return y > 0.0101 || Math.abs(P[3 * v]! - 0.03) > 0.02 ? 0 : Math.min(1, Math.max(0, y / 0.01));
  });
  const seed = nearestVertex(mesh, [0.03, -0.014, 0]);
  const k = 0.155;

  it('caps the weight so the column between the anchor and the margin is squeezed evenly', () => {
    const cap = lidColumnCap({ positions: P, anchor: seed, lid, share: k })!;
    expect(cap[seed]).toBeCloseTo(1, 12);
    // Moved up by M with the cap as its weight and the lid by k·M, the column keeps one rate.
    const M = 0.0264;
    const column: [number, number][] = [];
    for (let v = 0; v < n; v++) {
      if (Math.abs(P[3 * v]! - P[3 * seed]!) > 1e-9) continue;
      const y = P[3 * v + 1]!;
      if (y < P[3 * seed + 1]! || y > 0.0101) continue;
      column.push([y, y + M * cap[v]! + k * M * lid[v]!]);
    }
    column.sort((a, b) => a[0] - b[0]);
    expect(column.length).toBeGreaterThan(10);
    const rate = (column.at(-1)![1] - column[0]![1]) / (column.at(-1)![0] - column[0]![0]);
    expect(rate).toBeGreaterThan(0);
    for (let i = 1; i < column.length; i++) {
      const r = (column[i]![1] - column[i - 1]![1]) / (column[i]![0] - column[i - 1]![0]);
      expect(r).toBeCloseTo(rate, 6);
    }
    expect(cap[nearestVertex(mesh, [0.03, 0.01, 0])]).toBeCloseTo(0, 9);
    expect(() => lidColumnCap({ positions: P, anchor: seed, lid, share: 1 })).toThrow(/lidShare = 1/);
  });

  it('fits a region so that its design moves turn no triangle over, keeping the anchor and the support', () => {
    const region: RegionSettings = { radius: 0.03, peak: 1, falloff: 0, side: 'both', avoidLids: false };
    const w = finishRegion(
      geodesicWeights(P, mesh.adjacency, seed, () => true, region, 1, null),
      mesh.adjacency,
      seed,
      region,
    );
    const flips = (weights: Float32Array, m: number) => {
      const delta = new Float32Array(3 * n);
      for (let v = 0; v < n; v++) delta[3 * v + 1] = m * weights[v]!;
      return foldedTriangles({ positions: P, indices: mesh.indices, delta, gain: 1 }).filter(Boolean).length;
    };
    // 22 mm up over a 30 mm region: 1.54 × 22 / 30 > 1, the skin above the anchor turns over.
    expect(flips(w, 0.022)).toBeGreaterThan(0);
    const fitted = Float32Array.from(w);
    const short = fitNoFold({
      positions: P,
      indices: mesh.indices,
      weights: fitted,
      pinned: [seed],
      moves: [{ move: [0, 0.022, 0], background: null }],
      keep: 0.05,
      sweeps: 400,
    });
    expect(short).toBe(0);
    expect(flips(fitted, 0.022)).toBe(0);
    expect(fitted[seed]).toBe(1);
    for (let v = 0; v < n; v++) if (w[v] === 0) expect(fitted[v]).toBe(0);
  });
});

describe('lids.ts', () => {
  // Four vertices: two on the left (x > 0), two on the right; raw upper and lower weights overlap.
  const positions = [0.03, 0.01, 0.02, 0.03, -0.01, 0.02, -0.03, 0.01, 0.02, -0.03, -0.01, 0.02];
  const lids = disjointLids(positions, [0.8, 0.2, 0.4, 0.1], [0.1, 0.5, 0, 0.6]);
  it('makes the lids disjoint, normalised by the largest raw weight and split by the sign of x', () => {
    expect([...lids.upper.left]).toEqual([Math.fround(0.7 / 0.8), 0, 0, 0]);
    expect([...lids.lower.left]).toEqual([0, Math.fround(0.3 / 0.6), 0, 0]);
    expect([...lids.upper.right]).toEqual([0, 0, Math.fround(0.4 / 0.8), 0]);
    expect([...lids.lower.right]).toEqual([0, 0, 0, Math.fround(0.5 / 0.6)]);
  });
  it('rotateLids lifts the upper lid and lowers the lower lid about the eye centre, keeping the distance', () => {
    const P = Float64Array.from(positions);
    const centre: Vec3 = [0.03, 0, 0];
    rotateLids(P, lids, { left: centre, right: [-0.03, 0, 0] }, { upper: 0.1, lower: 0.1 });
    expect(Math.atan2(P[1]!, P[2]!)).toBeGreaterThan(Math.atan2(0.01, 0.02));
    expect(Math.atan2(P[4]!, P[5]!)).toBeLessThan(Math.atan2(-0.01, 0.02));
    expect(Math.hypot(P[1]!, P[2]!)).toBeCloseTo(Math.hypot(0.01, 0.02), 12);
  });
});

describe('blink.ts', () => {
  const centre: Vec3 = [0, 0, 0];
  const upper: Vec3 = [0, Math.sin(0.3) * 0.017, Math.cos(0.3) * 0.017],
    lower: Vec3 = [0, Math.sin(-0.2) * 0.017, Math.cos(-0.2) * 0.017];
  it('closes 80 % of the gap with the upper lid and 20 % with the lower, each 0.03 rad past the meeting point', () => {
    const a = blinkAngles(upper, lower, centre);
    expect(a.upperAngle).toBeCloseTo(0.8 * 0.5 + 0.03, 12);
    expect(a.lowerAngle).toBeCloseTo(-(0.2 * 0.5 + 0.03), 12);
    const half = blinkAngles(upper, lower, centre, { upper: 0.5, lower: 1 });
    expect(half.upperAngle).toBeCloseTo(2 * a.upperAngle, 12);
  });
  it('rotates the anchors to the meeting point and keeps the path outside the cornea', () => {
    const a = blinkAngles(upper, lower, centre);
    const d = blinkDeltas(
      [...upper, ...lower],
      [1, 0],
      [0, 1],
      { centre, radius: 0.012, corneaRadius: 0.0165 },
      a,
    );
    const end = (k: number, p: Vec3) => [p[0] + d[3 * k]!, p[1] + d[3 * k + 1]!, p[2] + d[3 * k + 2]!];
    const eu = end(0, upper),
      el = end(1, lower);
    expect(Math.atan2(eu[1]!, eu[2]!)).toBeCloseTo(0.3 - a.upperAngle, 6);
    expect(Math.atan2(el[1]!, el[2]!)).toBeCloseTo(-0.2 - a.lowerAngle, 6);
    for (const [p, e] of [
      [upper, eu],
      [lower, el],
    ] as const) {
      const mid = p.map((x, k) => (x + e[k]!) / 2);
      expect(Math.hypot(...mid)).toBeGreaterThanOrEqual(0.0165 + 0.0004 - 1e-9);
    }
  });
});

describe('targets.ts combineTargets', () => {
  it('sums coefficient × basis in float64 and rounds once to float32', () => {
    const basis = [Float32Array.of(1, 0, 0.1), Float32Array.of(0, 2, 0.1)];
    expect([...combineTargets(basis, [0.5, 0.25])]).toEqual([0.5, 0.5, Math.fround(0.75 * Math.fround(0.1))]);
    expect(() => combineTargets(basis, [1])).toThrow(/2 basis targets but 1 coefficients/);
  });
});
