/**
 * The preview's geometry, from the editor state: the rigged primitives deformed by the mixed
 * expressions and the blink, and the heat-map weights. Pure (no three.js, no DOM); the view panel
 * (panels/view.ts) hands the results to the editor view.
 */
import { EXPRESSION_IDS, FEATURES, type FeatureName } from '../engine/index.js';
import type { HeadSource } from '../rig/gltf.js';
import type { HeadRigging } from '../rig/rigging.js';
import { deform, expressionDisplacements } from '../rig/targets.js';
import type { HeatMode } from './state.js';

/** Per rigged primitive: the blink deltas of the left and right lids (m, working frame). */
export type BlinkShape = readonly { readonly left: Float32Array; readonly right: Float32Array }[];

/** The anchor displacements (3 per feature, m) of the expressions mixed at `intensities` (0 skipped). */
export function expressionMix(intensities: Readonly<Record<string, number>>): Float64Array {
  const disp = new Float64Array(3 * FEATURES.length);
  for (const e of EXPRESSION_IDS) {
    const k = intensities[e] ?? 0;
    if (k === 0) continue;
    const d = expressionDisplacements(e, k);
    for (let i = 0; i < d.length; i++) disp[i]! += d[i]!;
  }
  return disp;
}

/**
 * The positions to show per rigged primitive: `source`'s own without weights, else deformed by `disp`
 * (see {@link expressionMix}) plus `blink` (0–1) times the blink shape (needed when `blink` > 0).
 */
export function posedPositions(
  source: HeadSource,
  rigging: HeadRigging | null,
  disp: ArrayLike<number>,
  blink: number,
  blinkShape: BlinkShape | null,
): Float32Array[] {
  if (!rigging) return source.primitives.map((p) => p.positions);
  return source.primitives.map((p, i) => {
    const out = new Float32Array(p.positions.length);
    deform(out, p.positions, rigging.perPrimitive[i]!, disp);
    if (blink > 0) {
      const bl = blinkShape![i]!;
      for (let k = 0; k < out.length; k++) out[k]! += blink * (bl.left[k]! + bl.right[k]!);
    }
    return out;
  });
}

/**
 * Heat-map weights per rigged primitive: the `selected` region's, the largest of all regions', or null
 * (off, or no weights yet).
 */
export function heatWeights(
  source: HeadSource,
  rigging: HeadRigging | null,
  mode: HeatMode,
  selected: FeatureName,
): (Float32Array | null)[] {
  return source.primitives.map((_, i) => {
    if (!rigging || mode === 'off') return null;
    const w = rigging.perPrimitive[i]!;
    if (mode === 'selected') return w[FEATURES.indexOf(selected)]!;
    const max = new Float32Array(w[0]!.length);
    for (const arr of w) for (let v = 0; v < max.length; v++) max[v] = Math.max(max[v]!, arr[v]!);
    return max;
  });
}
