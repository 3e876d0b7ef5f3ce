/**
 * Morph target deltas of a rigged head, as the bundled heads (docs/heads.md): 54 basis targets
 * `<Feature>.<x|y|z>` = weight × unit axis; 10 expressions at intensity 1 = Σ basis × the engine's
 * renderer-frame vectors; `Blink.Left/Right` = the lid regions rotated about the eye's horizontal axis.
 * Pure: no three.js, no DOM.
 */
import {
  EXPRESSION_IDS,
  FEATURES,
  expressionVectors,
  toRendererFrame,
  type FeatureName,
} from '../engine/index.js';
import type { AnchorPositions, Vec3 } from './weights.js';

/** The renderer-frame displacement (m) of every feature for one expression, 18 × xyz. */
export function expressionDisplacements(id: string, intensity = 1): Float64Array {
  const vec = expressionVectors(id, intensity);
  const out = new Float64Array(3 * FEATURES.length);
  FEATURES.forEach((f, i) => out.set(toRendererFrame(vec[f]), 3 * i));
  return out;
}

/** Per feature (Table 1 order), one weight per vertex of one primitive. */
export type FeatureWeights = readonly Float32Array[];

/**
 * Writes `base + Σ_f weights[f] × disp[f]` into `out` (xyz per vertex, m).
 * @param disp 18 × xyz renderer-frame displacements (m), as {@link expressionDisplacements}
 */
export function deform(
  out: Float32Array,
  base: ArrayLike<number>,
  weights: FeatureWeights,
  disp: ArrayLike<number>,
): void {
  const n = out.length / 3;
  for (let i = 0; i < out.length; i++) out[i] = base[i]!;
  weights.forEach((w, f) => {
    const dx = disp[3 * f]!,
      dy = disp[3 * f + 1]!,
      dz = disp[3 * f + 2]!;
    if (dx === 0 && dy === 0 && dz === 0) return;
    for (let v = 0; v < n; v++) {
      const k = w[v]!;
      if (k === 0) continue;
      out[3 * v]! += k * dx;
      out[3 * v + 1]! += k * dy;
      out[3 * v + 2]! += k * dz;
    }
  });
}

/** Eye centres and radius estimated from the lid anchors (m). */
export interface EyeEstimate {
  readonly left: Vec3;
  readonly right: Vec3;
  readonly radius: number;
}

/**
 * Eye centres: x, y midway between the lid anchors of that eye; z the lid anchors' mean z minus the
 * bundled male head's lid-to-centre depth (17 mm), scaled by the distance between the eyes (template
 * 59.7 mm). Radius 16 mm at the same scale.
 */
export function estimateEyes(a: AnchorPositions): EyeEstimate {
  const centre = (u: Vec3, l: Vec3): [number, number, number] => [
    (u[0] + l[0]) / 2,
    (u[1] + l[1]) / 2,
    (u[2] + l[2]) / 2,
  ];
  const L = centre(a.LidUpperLeft, a.LidLowerLeft),
    R = centre(a.LidUpperRight, a.LidLowerRight);
  const scale = Math.max(0.1, (L[0] - R[0]) / 0.0597);
  L[2] -= 0.017 * scale;
  R[2] -= 0.017 * scale;
  return { left: L, right: R, radius: 0.016 * scale };
}

/** Blink rotation angles of one eye (rad): upper > 0 closes downwards, lower < 0 closes upwards. */
export interface LidAngles {
  readonly upperAngle: number;
  readonly lowerAngle: number;
}

/**
 * Angles that bring both lid anchors to a meeting point a fifth of the way from the lower anchor to the
 * upper (as the bundled heads), about the horizontal axis through the eye centre.
 */
export function lidAngles(upper: Vec3, lower: Vec3, centre: Vec3): LidAngles {
  const phi = (p: Vec3) => Math.atan2(p[1] - centre[1], p[2] - centre[2]);
  const pu = phi(upper),
    pl = phi(lower);
  const pm = pl + 0.2 * (pu - pl);
  return { upperAngle: Math.max(1e-4, pu - pm), lowerAngle: Math.min(-1e-4, pl - pm) };
}

/**
 * Blink deltas of one eye for one primitive: each lid vertex rotates about +x through the eye centre by
 * angle × weight, and is pushed outwards by 1/cos(θ/2) so the straight morph path stays out of the
 * eyeball.
 */
export function blinkDeltas(
  positions: ArrayLike<number>,
  upper: Float32Array,
  lower: Float32Array,
  centre: Vec3,
  angles: LidAngles,
  out: Float32Array = new Float32Array(positions.length),
): Float32Array {
  for (let v = 0; v < positions.length / 3; v++) {
    const wu = upper[v]!,
      wl = lower[v]!;
    if (wu === 0 && wl === 0) continue;
    const th = wu * angles.upperAngle + wl * angles.lowerAngle;
    const y = positions[3 * v + 1]! - centre[1],
      z = positions[3 * v + 2]! - centre[2];
    const c = Math.cos(th),
      s = Math.sin(th);
    const k = 1 / Math.cos(th / 2);
    const ny = (y * c - z * s) * k,
      nz = (y * s + z * c) * k;
    out[3 * v + 1]! += ny - y;
    out[3 * v + 2]! += nz - z;
  }
  return out;
}

/** Names of every target of an exported head, in file order (as src/render/names.ts REQUIRED_TARGETS). */
export const TARGET_NAMES: readonly string[] = Object.freeze([
  ...FEATURES.flatMap((f) => ['x', 'y', 'z'].map((a) => `${f}.${a}`)),
  ...EXPRESSION_IDS,
  'Blink.Left',
  'Blink.Right',
]);

/**
 * All 66 target deltas of one primitive (xyz per vertex, m), in {@link TARGET_NAMES} order.
 * @param blink the two blink deltas (already computed or read from the file)
 */
export function primitiveTargets(
  weights: FeatureWeights,
  blink: { readonly left: Float32Array; readonly right: Float32Array },
): Float32Array[] {
  const n = blink.left.length / 3;
  const out: Float32Array[] = [];
  FEATURES.forEach((_f: FeatureName, i) => {
    for (let a = 0; a < 3; a++) {
      const t = new Float32Array(3 * n);
      const w = weights[i]!;
      for (let v = 0; v < n; v++) t[3 * v + a] = w[v]!;
      out.push(t);
    }
  });
  const zero = new Float32Array(3 * n);
  for (const id of EXPRESSION_IDS) {
    const t = new Float32Array(3 * n);
    deform(t, zero, weights, expressionDisplacements(id));
    out.push(t);
  }
  out.push(blink.left, blink.right);
  return out;
}
