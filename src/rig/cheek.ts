/**
 * The cheek's column ramp: a cap on a region's weight that rises towards the lower lid (the cheeks in
 * joy), so that on every vertical line of the face the skin between the region's anchor and the lower-lid
 * margin is compressed evenly and keeps its order (no triangle turns over) when the anchor rises by as
 * much as it can and the lid with it.
 *
 * Moved up by M with weight w, and the lower lid up by k·M with its weight l, a skin vertex at height y
 * ends at y + M·w + k·M·l; the skin keeps its order along the vertical where that grows with y. The cap
 *
 *   C(v) = (1 − k)·(y_m(x) − y)/H + k·(l_m(x) − l(v)),
 *
 * with y_m(x) the lower-lid margin's height in the vertex's column and l_m(x) the lid's weight there,
 * makes it grow at the same rate 1 − (1 − k)·M/H everywhere it applies, whatever the lid's weight: the
 * lid's own rise is counted and the cheek makes up the rest. H is set so that the anchor's cap is 1 (its
 * Table 1 move stays exact), about the anchor's height below the margin. At the margin the cap is 0; above
 * it (beside the eye) it falls on at the same rate. Linear in the weights, so in the feature field: any
 * blend, intensity or mood gets it; nothing knows the expressions. Pure: no three.js, no DOM.
 */
import { FEATURES, TABLE1, TABLE1_PROTOTYPES, toRendererFrame, type FeatureName } from '../engine/index.js';
import { cleanWeight } from './falloff.js';
import { FIT_GAIN, type RegionSettings } from './params.js';

/** Inputs of {@link lidColumnCap}. */
export interface LidColumnInput {
  /** xyz per vertex (m, head frame; +y up). */
  readonly positions: ArrayLike<number>;
  /** The region's anchor vertex. */
  readonly anchor: number;
  /** The lower lid's weights of the anchor's eye, per vertex: how far each vertex moves with the lid. */
  readonly lid: ArrayLike<number>;
  /**
   * Where the margin is, per vertex (default `lid`): the margin in a column is the highest vertex whose
   * value is at least {@link MARGIN_WEIGHT} (the bundled heads pass the lid's weights before the fade
   * towards the eye corners, so the margin is found out to the canthi).
   */
  readonly marginOf?: ArrayLike<number>;
  /** k, the lid's rise per unit of the cheek's (the region parameter `lidShare`), in [0, 1). */
  readonly share: number;
}

/** Lid weight from which a vertex counts as the lower lid when its margin is looked for. */
export const MARGIN_WEIGHT = 0.5;

/** Width of the columns the margin is sampled in (m). */
export const COLUMN_WIDTH = 0.002;

/**
 * The margin's height y_m(x) and lid weight l_m(x) per column: the highest `marginOf` ≥ {@link MARGIN_WEIGHT}
 * vertex of each {@link COLUMN_WIDTH} column, linearly interpolated between the columns' centres and held
 * at the end values beyond the eye's corners. Null when no vertex qualifies.
 */
export function marginProfile(
  positions: ArrayLike<number>,
  marginOf: ArrayLike<number>,
  lid: ArrayLike<number>,
): ((x: number) => { y: number; l: number }) | null {
  const cols = new Map<number, { y: number; l: number }>();
  const n = marginOf.length;
  for (let v = 0; v < n; v++) {
    if (!(marginOf[v]! >= MARGIN_WEIGHT)) continue;
    const c = Math.round(positions[3 * v]! / COLUMN_WIDTH);
    const y = positions[3 * v + 1]!;
    const cur = cols.get(c);
    if (!cur || y > cur.y) cols.set(c, { y, l: lid[v]! });
  }
  if (cols.size === 0) return null;
  const keys = [...cols.keys()].sort((a, b) => a - b);
  const xs = keys.map((c) => c * COLUMN_WIDTH);
  const ps = keys.map((c) => cols.get(c)!);
  return (x) => {
    if (x <= xs[0]!) return ps[0]!;
    const last = xs.length - 1;
    if (x >= xs[last]!) return ps[last]!;
    let i = 0;
    while (xs[i + 1]! < x) i++;
    const t = (x - xs[i]!) / (xs[i + 1]! - xs[i]!);
    const a = ps[i]!,
      b = ps[i + 1]!;
    return { y: a.y + t * (b.y - a.y), l: a.l + t * (b.l - a.l) };
  };
}

/**
 * The column-ramp cap per vertex (see the module comment), ≥ 0; 1 at the anchor. Vertices below the
 * anchor's level get caps above 1 (no cap). Returns null when the lid has no margin (no cap).
 */
export function lidColumnCap(input: LidColumnInput): Float64Array | null {
  const { positions: P, anchor, lid, share: k } = input;
  if (!(k >= 0 && k < 1)) throw new Error(`lidShare = ${k}, expected a number in [0, 1)`);
  const profile = marginProfile(P, input.marginOf ?? lid, lid);
  if (!profile) return null;
  const xa = P[3 * anchor]!,
    ya = P[3 * anchor + 1]!;
  const m = profile(xa);
  // H so that C(anchor) = 1: (1 − k)(y_m − y_a)/H + k(l_m − l_a) = 1.
  const rest = 1 - k * (m.l - lid[anchor]!);
  if (!(m.y > ya) || !(rest > 0)) return null;
  const H = ((1 - k) * (m.y - ya)) / rest;
  const n = P.length / 3;
  return Float64Array.from({ length: n }, (_, v) => {
    const c = profile(P[3 * v]!);
    return Math.max(0, ((1 - k) * (c.y - P[3 * v + 1]!)) / H + k * (c.l - lid[v]!));
  });
}

/** min(weight, cap) per vertex, cleaned (falloff.ts `cleanWeight`); the anchor keeps its weight. */
export function capWeights(weights: Float32Array, cap: ArrayLike<number>, anchor: number): Float32Array {
  const out = Float32Array.from(weights, (w, v) => cleanWeight(Math.min(w, cap[v]!)));
  out[anchor] = weights[anchor]!;
  return out;
}

/** One design move of {@link fitNoFold}. */
export interface DesignMove {
  /** The anchor's move (m): the region moves weight × this. */
  readonly move: readonly [number, number, number];
  /** The fixed move of the rest of the skin at the same time (xyz per vertex, m; the lid's), or null. */
  readonly background: ArrayLike<number> | null;
}

/** Over-relaxation of the averaged corrections of a {@link fitNoFold} sweep. */
export const FIT_RELAX = 1.5;

/** Inputs of {@link fitNoFold}. */
export interface NoFoldInput {
  /** xyz per vertex (m). */
  readonly positions: ArrayLike<number>;
  /** Triangle vertex indices. */
  readonly indices: ArrayLike<number>;
  /** The region's weights, changed in place. */
  readonly weights: Float32Array;
  /** Vertices whose weight stays (the anchors). */
  readonly pinned: readonly number[];
  /** The moves the region must take without a triangle turning over. */
  readonly moves: readonly DesignMove[];
  /** Least deformed ÷ neutral area along the neutral normal a triangle must keep (e.g. 0.05). */
  readonly keep: number;
  /** Sweeps over the triangles. */
  readonly sweeps: number;
}

const cross = (a: readonly number[], b: readonly number[]) => [
  a[1]! * b[2]! - a[2]! * b[1]!,
  a[2]! * b[0]! - a[0]! * b[2]!,
  a[0]! * b[1]! - a[1]! * b[0]!,
];
const dot = (a: readonly number[], b: readonly number[]) => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;

/**
 * Makes a region's weights keep every triangle from turning over under each design move: per triangle,
 * the deformed cross product along the neutral normal is linear in the three weights (one move vector for
 * all), so a triangle that keeps less than `keep` of its area is projected back onto that half-space,
 * sweep after sweep (alternating projections, the weights clamped to [0, 1], the pinned ones fixed).
 * Returns the number of constraints still short after the last sweep.
 */
export function fitNoFold(input: NoFoldInput): number {
  const { positions: P, indices: I, weights: w, keep, sweeps } = input;
  const pinned = new Set(input.pinned);
  const nt = Math.floor(I.length / 3);
  // Only the region's own vertices move (it never grows), all corrections of a sweep from the same
  // weights and averaged per vertex (order-independent, so mirrored regions stay mirror images).
  const isFree = Uint8Array.from({ length: w.length }, (_, u) => (!pinned.has(u) && w[u]! > 0 ? 1 : 0));
  const rows: { v: [number, number, number]; a0: number; g: [number, number, number]; need: number }[] = [];
  for (const { move: m, background: B } of input.moves) {
    const q = (v: number, d: number) => P[3 * v + d]! + (B ? B[3 * v + d]! : 0);
    const p = (v: number, d: number) => P[3 * v + d]!;
    for (let t = 0; t < nt; t++) {
      const v: [number, number, number] = [I[3 * t]!, I[3 * t + 1]!, I[3 * t + 2]!];
      if (!isFree[v[0]] && !isFree[v[1]] && !isFree[v[2]]) continue;
      const e = (k: number, src: (v: number, d: number) => number) =>
        [0, 1, 2].map((d) => src(v[k]!, d) - src(v[0], d));
      const n0 = cross(e(1, p), e(2, p));
      const e1 = e(1, q),
        e2 = e(2, q);
      const g1 = dot(n0, cross(m, e2)),
        g2 = dot(n0, cross(e1, m));
      if (g1 === 0 && g2 === 0) continue;
      rows.push({ v, a0: dot(n0, cross(e1, e2)), g: [-g1 - g2, g1, g2], need: keep * dot(n0, n0) });
    }
  }
  const delta = new Float64Array(w.length);
  const count = new Uint16Array(w.length);
  let short = 0;
  for (let s = 0; s < sweeps; s++) {
    short = 0;
    delta.fill(0);
    count.fill(0);
    for (const t of rows) {
      const a = t.a0 + t.g[0] * w[t.v[0]]! + t.g[1] * w[t.v[1]]! + t.g[2] * w[t.v[2]]!;
      if (a >= t.need) continue;
      // Short by more than rounding (a projected triangle lands on its bound).
      if (a < t.need * (1 - 1e-3)) short++;
      let gg = 0;
      for (let k = 0; k < 3; k++) if (isFree[t.v[k]!]) gg += t.g[k]! * t.g[k]!;
      if (gg === 0) continue;
      const step = (t.need - a) / gg;
      for (let k = 0; k < 3; k++) {
        const u = t.v[k]!;
        if (!isFree[u]) continue;
        delta[u]! += step * t.g[k]!;
        count[u]!++;
      }
    }
    if (short === 0 && s > 0) break;
    for (let u = 0; u < w.length; u++)
      if (count[u]) w[u] = Math.min(1, Math.max(0, w[u]! + (FIT_RELAX * delta[u]!) / count[u]!));
  }
  return short;
}

/** Least share of its neutral area (along the neutral normal) a triangle keeps under a design move. */
export const FIT_KEEP = 0.05;

/** Sweeps of {@link fitNoFold} for a region's design moves. */
export const FIT_SWEEPS = 400;

/** Inputs of {@link fitRegion}. */
export interface FitRegionInput {
  readonly positions: ArrayLike<number>;
  readonly indices: ArrayLike<number>;
  /** The anchor vertices of all features (their weights stay). */
  readonly pinned: readonly number[];
  readonly region: RegionSettings;
  /**
   * The lower lid's weights of the region's eye, for a region with `lidShare`: during each design move
   * the lid moves `lidShare` × the move with them (the cheek rises with the lid, as in joy).
   */
  readonly lowerLid?: ArrayLike<number> | null;
}

/**
 * A region fitted to its design moves (`fitMoves`: vertical moves of the anchor, m, + up): the weights
 * {@link fitNoFold} leaves so that no triangle turns over under any of them, cleaned. Unchanged without
 * `fitMoves`.
 */
export function fitRegion(weights: Float32Array, input: FitRegionInput): Float32Array {
  const { region, lowerLid, positions } = input;
  const moves = region.fitMoves;
  if (!moves?.length) return weights;
  const n = positions.length / 3;
  const w = Float32Array.from(weights);
  const share = region.lidShare;
  fitNoFold({
    positions,
    indices: input.indices,
    weights: w,
    pinned: input.pinned,
    moves: moves.map((m) => {
      let background: Float32Array | null = null;
      if (share !== undefined && lowerLid) {
        background = new Float32Array(3 * n);
        for (let v = 0; v < n; v++) background[3 * v + 1] = share * m * lowerLid[v]!;
      }
      return { move: [0, m, 0] as const, background };
    }),
    keep: FIT_KEEP,
    sweeps: FIT_SWEEPS,
  });
  return w.map((x) => cleanWeight(x));
}

/** Inputs of {@link fitTogether}. */
export interface FitTogetherInput {
  readonly positions: ArrayLike<number>;
  readonly indices: ArrayLike<number>;
  /** The anchor vertices of all features (their weights stay). */
  readonly pinned: readonly number[];
  readonly feature: FeatureName;
  /** The other features' finished skin weights (welded), which move with it. */
  readonly others: Partial<Readonly<Record<FeatureName, ArrayLike<number>>>>;
}

/**
 * A region fitted to Table 1's columns at {@link FIT_GAIN} that move its feature, with the other regions
 * moving too ({@link RegionSettings.fitTogether}): in each such column the anchor moves its Table 1
 * vector and every other region its own (the background), and {@link fitNoFold} moves this region's
 * weights the least that keeps every triangle. Only geometry and Table 1; no expression is named.
 */
export function fitTogether(weights: Float32Array, input: FitTogetherInput): Float32Array {
  const { positions, feature, others } = input;
  const n = positions.length / 3;
  const scaled = (v: readonly [number, number, number]) =>
    toRendererFrame(v).map((x) => x * FIT_GAIN) as [number, number, number];
  const moves = TABLE1_PROTOTYPES.filter((p) => TABLE1[p][feature].some((x) => x !== 0)).map((p) => {
    const background = new Float32Array(3 * n);
    for (const f of FEATURES) {
      const w = others[f];
      if (f === feature || !w) continue;
      const m = scaled(TABLE1[p][f]);
      if (m.every((x) => x === 0)) continue;
      for (let v = 0; v < n; v++) for (let d = 0; d < 3; d++) background[3 * v + d]! += w[v]! * m[d]!;
    }
    return { move: scaled(TABLE1[p][feature]), background };
  });
  if (!moves.length) return weights;
  const w = Float32Array.from(weights);
  fitNoFold({
    positions,
    indices: input.indices,
    weights: w,
    pinned: input.pinned,
    moves,
    keep: FIT_KEEP,
    sweeps: FIT_SWEEPS,
  });
  return w.map((x) => cleanWeight(x));
}
