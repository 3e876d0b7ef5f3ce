/**
 * Step 1 of the paper for any mesh: the weighted vertex region of each of the 18 anchors.
 *
 * Each region is a geodesic falloff around its anchor (distance d along mesh edges, Dijkstra, as the
 * bundled heads: scripts/heads/geometry.ts `surfaceDistance`), confined to one side of a split line:
 * the mouth line (through the lip corners and the middle of the lips) for every feature but the lids,
 * the eye line (midway between the two lid anchors of that eye) for the lids. So upper- and lower-lip
 * regions, and upper- and lower-lid regions, never overlap. Regions with `avoidLids` fade to 0 over the
 * lid regions: 1 − smoothstep(0, 0.5, upper + lower lid weight). Unconnected parts that come within 4 mm of
 * the largest part (brow hairs, lashes, teeth) copy the weights of the vertex where they come closest, so
 * they move rigidly with the skin there (mesh.ts `follow`). Pure: no three.js, no DOM.
 */
import { FEATURES, type FeatureName } from '../engine/index.js';
import { surfaceDistance } from '../../scripts/heads/geometry.js';
import { nearestVertex, type WeldedMesh } from './mesh.js';
import { isLid, WEIGHT_EPSILON, type RegionSettings } from './params.js';

/** A point in the head frame (m). */
export type Vec3 = readonly [number, number, number];

/** Anchor positions of all 18 features (m, head frame). */
export type AnchorPositions = Readonly<Record<FeatureName, Vec3>>;

/** Region settings of all 18 features. */
export type RegionMap = Readonly<Record<FeatureName, RegionSettings>>;

/** Per feature, one weight in [0, 1] per welded vertex. */
export type WeightMap = Record<FeatureName, Float32Array>;

/**
 * The falloff curve: `peak` up to `falloff·R`, then peak·(1 − t²)², t = (d − falloff·R)/(R − falloff·R),
 * and 0 from R on. Weights below {@link WEIGHT_EPSILON} are 0.
 * @param d surface distance from the anchor (m)
 */
export function falloffWeight(
  d: number,
  region: Pick<RegionSettings, 'radius' | 'peak' | 'falloff'>,
): number {
  const R = region.radius;
  if (!(d < R)) return 0;
  const inner = Math.min(0.95, Math.max(0, region.falloff)) * R;
  const t = d <= inner ? 0 : (d - inner) / (R - inner);
  const w = Math.min(1, Math.max(0, region.peak)) * (1 - t * t) ** 2;
  return w < WEIGHT_EPSILON ? 0 : w;
}

/** The split lines: mouth line y(x), and the eye line y of each eye (m). */
export interface SplitLines {
  mouthY(x: number): number;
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

const smoothstep = (a: number, b: number, x: number) => {
  const t = Math.min(1, Math.max(0, (x - a) / (b - a)));
  return t * t * (3 - 2 * t);
};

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
  const d = surfaceDistance(P, mesh.adjacency, [seed], allowed, region.radius);
  const fade = region.avoidLids && lidSum && !isLid(feature);
  const w = Float32Array.from(d, (dist, v) => {
    const x = falloffWeight(dist, region) * (fade ? 1 - smoothstep(0, 0.5, lidSum[v]!) : 1);
    return x < WEIGHT_EPSILON ? 0 : x;
  });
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
  for (const f of FEATURES.filter(isLid)) {
    const w = regionWeights(input, f, lines, null);
    for (let v = 0; v < n; v++) lidSum[v]! += w[v]!;
    if (features.includes(f)) out[f] = w;
  }
  for (const f of features) if (!isLid(f)) out[f] = regionWeights(input, f, lines, lidSum);
  return out;
}

/** Spreads welded weights back onto one primitive's vertices. */
export function toPrimitive(welded: Float32Array, map: Uint32Array): Float32Array {
  return Float32Array.from(map, (w) => welded[w]!);
}
