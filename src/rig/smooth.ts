/**
 * Laplacian smoothing of a region's weights: a few rounds of moving each weight towards the mean of its
 * edge neighbours, so the skin between a strongly moved anchor and a region's edge (or a neighbouring
 * region) is stretched and compressed evenly instead of squeezed where the falloff or a fade is steep.
 * Linear in the weights (so in the feature field); the anchor vertex keeps its weight exactly and the
 * region never grows (vertices at 0 stay 0). Pure: no three.js, no DOM.
 */
import { cleanWeight } from './falloff.js';
import type { Adjacency } from './geometry.js';

/** Rounds and step of {@link smoothWeights}. */
export interface SmoothSettings {
  /** Rounds of smoothing (0 = none). */
  readonly rounds: number;
  /** Step towards the neighbours' mean per round, (0, 1]. */
  readonly step: number;
}

/**
 * Smoothed weights: `rounds` times, w[v] += step × (mean of w over v's neighbours − w[v]) for every
 * vertex of the region (w > 0) but the pinned ones; the result cleaned (falloff.ts `cleanWeight`).
 * @param pinned vertices whose weight stays as it is (the anchor)
 */
export function smoothWeights(
  weights: Float32Array,
  adj: Adjacency,
  pinned: readonly number[],
  settings: SmoothSettings,
): Float32Array {
  const { rounds, step } = settings;
  if (rounds <= 0) return weights;
  const region = [...weights.keys()].filter((v) => weights[v]! > 0 && !pinned.includes(v));
  let cur = Float64Array.from(weights);
  let next = Float64Array.from(weights);
  for (let r = 0; r < rounds; r++) {
    for (const v of region) {
      const s = adj.start[v]!,
        e = adj.start[v + 1]!;
      if (e === s) continue;
      let sum = 0;
      for (let k = s; k < e; k++) sum += cur[adj.list[k]!]!;
      next[v] = cur[v]! + step * (sum / (e - s) - cur[v]!);
    }
    [cur, next] = [next, cur];
    for (const v of region) next[v] = cur[v]!;
  }
  const out = Float32Array.from(cur, (w) => cleanWeight(w));
  for (const v of pinned) out[v] = weights[v]!;
  return out;
}
