/**
 * Step 1 of the paper for any mesh: the weighted vertex region of each of the 18 anchors.
 *
 * {@link geodesicWeights} is the one region formula, used by the bundled heads' build (scripts/heads/
 * rig.ts) and by the editor's {@link computeWeights}: a falloff (falloff.ts) over the distance d along
 * mesh edges (Dijkstra, geometry.ts `surfaceDistance`), × the lid fade for `avoidLids` regions, × the
 * midline fade for regions with `midlineFade`. The editor confines each walk to one side of a split line:
 * the mouth line (through the lip corners and the middle of the lips) for every feature but the lids, the
 * eye line (midway between the two lid anchors of that eye) for the lids. So upper- and lower-lip
 * regions, and upper- and lower-lid regions, never overlap. Its `avoidLids` regions fade over the sum of
 * its four lid regions. Unconnected parts that come within 4 mm of the largest part (brow hairs, lashes,
 * teeth) copy the weights of the vertex where they come closest, so they move rigidly with the skin there
 * (mesh.ts `follow`). Pure: no three.js, no DOM.
 */
import { FEATURES, type FeatureName } from '../engine/index.js';
import { cleanWeight, exactAtAnchor, falloffWeight, lidFade, midlineFactor, smoothstep } from './falloff.js';
import { surfaceDistance, type Adjacency } from './geometry.js';
import { nearestVertex, type WeldedMesh } from './mesh.js';
import { SMOOTH_STEP, isLid, type RegionSettings } from './params.js';
import { smoothWeights } from './smooth.js';
import { capWeights, fitRegion, fitTogether, lidColumnCap } from './cheek.js';

/** A point in the head frame (m). */
export type Vec3 = readonly [number, number, number];

/** Anchor positions of all 18 features (m, head frame). */
export type AnchorPositions = Readonly<Record<FeatureName, Vec3>>;

/** Region settings of all 18 features. */
export type RegionMap = Readonly<Record<FeatureName, RegionSettings>>;

/** Per feature, one weight in [0, 1] per welded vertex. */
export type WeightMap = Record<FeatureName, Float32Array>;

/** +1 for a feature on the character's left (x > 0), −1 otherwise (the side its midline fade keeps). */
export const sideOf = (f: FeatureName): 1 | -1 => (f.endsWith('Left') ? 1 : -1);

/**
 * The last steps of every region, for the bundled heads and the editor alike: the anchor vertex at
 * exactly the region's peak (so it moves exactly peak × its Table 1 vector), then `smoothRounds` of
 * smoothing with the anchor pinned (src/rig/smooth.ts).
 */
export function finishRegion(
  weights: Float32Array,
  adj: Adjacency,
  anchor: number,
  region: RegionSettings,
  cap: ArrayLike<number> | null = null,
): Float32Array {
  const capped = (w: Float32Array) => (cap ? capWeights(w, cap, anchor) : w);
  return capped(
    smoothWeights(capped(exactAtAnchor(weights, anchor, region.peak)), adj, [anchor], {
      rounds: region.smoothRounds ?? 0,
      step: SMOOTH_STEP,
    }),
  );
}

/**
 * One geodesic region: per vertex, falloff(d) × lid fade × midline fade, cleaned (falloff.ts), where d is
 * the surface distance from `seed` walking only through `allowed` vertices.
 * @param positions xyz per vertex (m)
 * @param side the feature's side ({@link sideOf}), for `midlineFade`
 * @param lidWeight per vertex, the upper + lower lid weight to fade `avoidLids` regions over; null = no
 *   fading
 * @param midlineX x of the midline (m; default 0, the head frame's)
 */
export function geodesicWeights(
  positions: Float64Array,
  adj: Adjacency,
  seed: number,
  allowed: (v: number) => boolean,
  region: RegionSettings,
  side: 1 | -1,
  lidWeight: ((v: number) => number) | null,
  midlineX = 0,
): Float32Array {
  const stretch = region.lateralStretch ?? 0;
  const walked = surfaceDistance(positions, adj, [seed], allowed, region.radius * (1 + stretch));
  const d = stretch > 0 ? lateralDistance(positions, seed, side, stretch, walked) : walked;
  // The column ramp (cheek.ts) takes the place of the lid fade.
  const fade = region.avoidLids && region.lidShare === undefined ? lidWeight : null;
  const mid = region.midlineFade;
  // lidRamp: the distance to the skin the lid fade zeroes, for a linear ramp from the anchor to it.
  let toLids: Float64Array | null = null;
  if (region.lidRamp && fade) {
    const n = d.length;
    const seeds: number[] = [];
    for (let v = 0; v < n; v++) if (d[v]! < region.radius && lidFade(fade(v)) === 0) seeds.push(v);
    if (seeds.length) toLids = surfaceDistance(positions, adj, seeds, allowed, 2 * region.radius);
  }
  return Float32Array.from(d, (dist, v) => {
    let w = falloffWeight(dist, region);
    if (w === 0) return 0;
    if (toLids) {
      const m = toLids[v]!;
      if (Number.isFinite(m)) w = Math.min(w, m / (m + dist));
    }
    const f = fade ? lidFade(fade(v)) : 1;
    const m =
      mid !== undefined
        ? midlineFactor(positions[3 * v]! - midlineX, side, mid, region.midlineShare === true)
        : 1;
    return cleanWeight(w * f * m);
  });
}

/**
 * The surface distance of a region with `lateralStretch` k, as its falloff sees it: d ÷ (1 + k ·
 * smoothstep(0, 1, cos θ)), θ the angle between the straight line from the anchor to the vertex and the
 * feature's outward x axis (`side`). So the region reaches R·(1 + k) straight outward, R towards the
 * midline and straight up or down, in between smoothly. The bundled lip corners' rise uses it
 * (scripts/heads/rig.ts `LIP_COUPLING.riseStretch`): joy's pull up and back spreads over the cheek beside
 * the mouth instead of turning the skin over at the nasolabial line, and reaches no further towards the
 * nose or the eye.
 * @param walked the surface distances (m), walked to R·(1 + k)
 */
export function lateralDistance(
  positions: Float64Array,
  seed: number,
  side: 1 | -1,
  k: number,
  walked: Float64Array,
): Float64Array {
  const sx = positions[3 * seed]!,
    sy = positions[3 * seed + 1]!,
    sz = positions[3 * seed + 2]!;
  return Float64Array.from(walked, (dist, v) => {
    if (!Number.isFinite(dist) || dist === 0) return dist;
    const ex = positions[3 * v]! - sx,
      ey = positions[3 * v + 1]! - sy,
      ez = positions[3 * v + 2]! - sz;
    const r = Math.hypot(ex, ey, ez);
    return r > 0 ? dist / (1 + k * smoothstep(0, 1, (side * ex) / r)) : dist;
  });
}

/** The split lines: mouth line y(x), the eye line y of each eye, and the midline x (m). */
export interface SplitLines {
  mouthY(x: number): number;
  /** x of the midline: midway between the Nostrils and Jaw anchors. */
  readonly midlineX: number;
  readonly eyeY: { readonly left: number; readonly right: number };
}

/** Split lines from the anchors (see the module comment). */
export function splitLines(a: AnchorPositions): SplitLines {
  const yMid = (a.LipUpperLeft[1] + a.LipUpperRight[1] + a.LipLowerLeft[1] + a.LipLowerRight[1]) / 4;
  const xl = a.LipCornerLeft[0],
    yl = a.LipCornerLeft[1],
    xr = a.LipCornerRight[0],
    yr = a.LipCornerRight[1];
  return {
    midlineX: (a.Nostrils[0] + a.Jaw[0]) / 2,
    mouthY(x) {
      if (x >= 0) return xl > 0 ? yMid + (yl - yMid) * Math.min(1, x / xl) : yMid;
      return xr < 0 ? yMid + (yr - yMid) * Math.min(1, x / xr) : yMid;
    },
    eyeY: {
      left: (a.LidUpperLeft[1] + a.LidLowerLeft[1]) / 2,
      right: (a.LidUpperRight[1] + a.LidLowerRight[1]) / 2,
    },
  };
}

/** What {@link regionWeights} fits a region against (cheek.ts): the anchors and the lower lids. */
export interface RegionFit {
  /** The anchor vertices of all features (their weights stay). */
  readonly pinned: readonly number[];
  readonly lowerLidLeft: Float32Array | null;
  readonly lowerLidRight: Float32Array | null;
}

/** Inputs of {@link computeWeights}. */
export interface WeightInput {
  readonly mesh: WeldedMesh;
  readonly anchors: AnchorPositions;
  readonly regions: RegionMap;
}

/**
 * One feature's region weights over the welded mesh.
 * @param lidSum per vertex, the sum of the four lid weights (for `avoidLids`); null = no fading
 */
export function regionWeights(
  input: WeightInput,
  feature: FeatureName,
  lines: SplitLines,
  lidSum: Float32Array | null,
  fit: RegionFit | null = null,
): Float32Array {
  const { mesh, anchors, regions } = input;
  const region = regions[feature];
  const P = mesh.positions;
  const anchor = anchors[feature];
  const seed = nearestVertex(mesh, anchor);
  let splitY: (v: number) => number;
  if (isLid(feature)) {
    const y = feature.endsWith('Left') ? lines.eyeY.left : lines.eyeY.right;
    splitY = () => y;
  } else splitY = (v) => lines.mouthY(P[3 * v]!);
  const side = region.side;
  const allowed =
    side === 'both'
      ? () => true
      : (v: number) =>
          v === seed || (side === 'upper' ? P[3 * v + 1]! >= splitY(v) : P[3 * v + 1]! < splitY(v));
  const scale = region.lidFadeScale ?? 1;
  const fade = lidSum && !isLid(feature) ? (v: number) => scale * lidSum[v]! : null;
  // The column ramp and the fit to the design moves (cheek.ts), against the lower lid of the region's eye.
  const lowerLid = fit ? (sideOf(feature) > 0 ? fit.lowerLidLeft : fit.lowerLidRight) : null;
  const cap =
    region.lidShare !== undefined && lowerLid
      ? lidColumnCap({ positions: P, anchor: seed, lid: lowerLid, share: region.lidShare })
      : null;
  let w = finishRegion(
    geodesicWeights(P, mesh.adjacency, seed, allowed, region, sideOf(feature), fade, lines.midlineX),
    mesh.adjacency,
    seed,
    region,
    cap,
  );
  if (fit) {
    w = fitRegion(w, {
      positions: P,
      indices: mesh.indices,
      pinned: fit.pinned,
      region,
      lowerLid: region.lidShare !== undefined ? lowerLid : null,
    });
  }
  // Unconnected parts near the skin (brows, lashes, teeth) move with the skin vertex under them.
  const follow = mesh.follow;
  for (let v = 0; v < follow.length; v++) if (follow[v]! >= 0) w[v] = w[follow[v]!]!;
  return w;
}

/**
 * Weights of the given features (default all 18), each in [0, 1] per welded vertex. The lid regions are
 * always computed first (the others fade over them).
 */
export function computeWeights(
  input: WeightInput,
  features: readonly FeatureName[] = FEATURES,
): Partial<WeightMap> {
  const lines = splitLines(input.anchors);
  const out: Partial<WeightMap> = {};
  const n = input.mesh.positions.length / 3;
  const lidSum = new Float32Array(n);
  const pinned = FEATURES.map((f) => nearestVertex(input.mesh, input.anchors[f]));
  const lidFit: RegionFit = { pinned, lowerLidLeft: null, lowerLidRight: null };
  const lids: Partial<WeightMap> = {};
  for (const f of FEATURES.filter(isLid)) {
    const w = regionWeights(input, f, lines, null, lidFit);
    lids[f] = w;
    for (let v = 0; v < n; v++) lidSum[v]! += w[v]!;
    if (features.includes(f)) out[f] = w;
  }
  const fit: RegionFit = {
    pinned,
    lowerLidLeft: lids.LidLowerLeft ?? null,
    lowerLidRight: lids.LidLowerRight ?? null,
  };
  for (const f of features) if (!isLid(f)) out[f] = regionWeights(input, f, lines, lidSum, fit);
  // Regions fitted together with the others (cheek.ts `fitTogether`), after all the others.
  const together = features.filter((f) => input.regions[f].fitTogether);
  if (together.length) {
    const all: Partial<WeightMap> = { ...lids, ...out };
    for (const f of FEATURES)
      if (!all[f] && !input.regions[f].fitTogether) all[f] = regionWeights(input, f, lines, lidSum, fit);
    for (const f of together) {
      const others = Object.fromEntries(
        FEATURES.filter((g) => g !== f && !input.regions[g].fitTogether).map((g) => [g, all[g]!]),
      );
      const w = fitTogether(out[f]!, {
        positions: input.mesh.positions,
        indices: input.mesh.indices,
        pinned,
        feature: f,
        others,
      });
      const follow = input.mesh.follow;
      for (let v = 0; v < follow.length; v++) if (follow[v]! >= 0) w[v] = w[follow[v]!]!;
      out[f] = w;
    }
  }
  return out;
}

/** Spreads welded weights back onto one primitive's vertices. */
export function toPrimitive(welded: Float32Array, map: Uint32Array): Float32Array {
  return Float32Array.from(map, (w) => welded[w]!);
}
