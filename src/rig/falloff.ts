/**
 * The rig's weight curves, shared by the bundled heads' build (scripts/heads/) and the rig editor: the
 * geodesic falloff, the fade over the eyelids, the fade at the midline, and the weight epsilon.
 * Pure: no three.js, no DOM.
 */
import type { RegionSettings } from './params.js';

/** Weights below this are stored as 0, so the morph targets stay sparse (< 0.2 mm at intensity 2.4). */
export const WEIGHT_EPSILON = 0.005;

/** Lid weight (upper + lower) from which `avoidLids` regions are faded to 0 (smoothly from 0). */
export const LID_FADE_WIDTH = 0.5;

/** Hermite smoothstep: 0 at or below `a`, 1 at or above `b`, 3t² − 2t³ in between. */
export function smoothstep(a: number, b: number, x: number): number {
  const t = Math.min(1, Math.max(0, (x - a) / (b - a)));
  return t * t * (3 - 2 * t);
}

/** Clamps a weight to [0, 1] and drops it to 0 below {@link WEIGHT_EPSILON}. */
export function cleanWeight(w: number): number {
  const c = Math.min(1, Math.max(0, w));
  return c < WEIGHT_EPSILON ? 0 : c;
}

/**
 * The falloff curve: `peak` up to `falloff·R`, then peak·(1 − t²)², t = (d − falloff·R)/(R − falloff·R),
 * and 0 from R on. With `falloff` 0 (the bundled heads) this is peak·(1 − (d/R)²)². Weights below
 * {@link WEIGHT_EPSILON} are 0.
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

/**
 * Factor of an `avoidLids` region over the eyelids: 1 − smoothstep(0, {@link LID_FADE_WIDTH}, lid weight),
 * so brows, cheeks and lips never push the lid margins into the eyeballs.
 * @param lidWeight upper + lower lid weight at the vertex
 */
export function lidFade(lidWeight: number): number {
  return 1 - smoothstep(0, LID_FADE_WIDTH, lidWeight);
}

/**
 * Factor of a region with `midlineFade`: 0 at (and across) the midline x = 0, 1 from `width` (m) on, on the
 * region's own side, so left and right regions do not push the midline skin across each other. With
 * `shared` (`midlineShare`) the fade is centred on the midline instead: 0 from `width`/2 on the other
 * side, ½ at the midline, 1 from `width`/2 on its own side, so a region and its mirror partner sum to 1
 * across the midline (smoothstep is odd about its centre): moves they share (both inner brows down)
 * carry the midline skin with them, and opposed ones (both inner brows inwards) cancel there.
 * @param side +1 for a Left feature (x > 0), −1 for a Right one
 */
export function midlineFactor(x: number, side: 1 | -1, width: number, shared = false): number {
  return shared ? smoothstep(-width / 2, width / 2, side * x) : smoothstep(0, width, side * x);
}

/**
 * Scales a region so that its anchor vertex has weight exactly `peak` (× peak ÷ the anchor's weight,
 * clamped to [0, 1], cleaned), whatever the fades (lids, midline) or bone masks left there: with peak 1
 * the anchor moves exactly its Table 1 displacement. A region that is 0 at its anchor is returned
 * unchanged.
 * @param anchor index of the anchor vertex
 * @param peak the anchor's weight, (0, 1]; default 1
 */
export function exactAtAnchor(weights: Float32Array, anchor: number, peak = 1): Float32Array {
  const a = weights[anchor]!;
  if (!(a > 0) || a === peak) return weights;
  const out = Float32Array.from(weights, (w) => cleanWeight((w * peak) / a));
  out[anchor] = peak;
  return out;
}
