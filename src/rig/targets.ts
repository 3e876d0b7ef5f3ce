/**
 * Morph target deltas of a rigged head, for the bundled heads' build and the rig editor alike
 * (docs/heads.md): 54 basis targets `<Feature>.<x|y|z>` = weight × unit axis; 10 expressions at
 * intensity 1 = Σ basis × the engine's renderer-frame vectors ({@link combineTargets}); `Blink.Left/Right`
 * (blink.ts). The names and their order are src/render/names.ts `REQUIRED_TARGETS`. Pure: no three.js,
 * no DOM.
 */
import { EXPRESSION_IDS, FEATURES, expressionVectors, toRendererFrame } from '../engine/index.js';
import { BASIS_AXES } from '../render/names.js';
import type { AnchorPositions, Vec3 } from './weights.js';

/** The renderer-frame displacement (m) of every feature for one expression, 18 × xyz. */
export function expressionDisplacements(id: string, intensity = 1): Float64Array {
  const vec = expressionVectors(id, intensity);
  const out = new Float64Array(3 * FEATURES.length);
  FEATURES.forEach((f, i) => out.set(toRendererFrame(vec[f]), 3 * i));
  return out;
}

/**
 * Σ_j coefficients[j] × basis[j], accumulated in float64 in basis order (zero coefficients skipped), then
 * rounded to float32: an expression target from the 54 basis targets and the expression's 18 × xyz
 * displacements ({@link expressionDisplacements}).
 * @param basis the basis targets in `REQUIRED_TARGETS` order (xyz per vertex, m per m), all the same length
 */
export function combineTargets(
  basis: readonly ArrayLike<number>[],
  coefficients: ArrayLike<number>,
): Float32Array {
  if (basis.length !== coefficients.length)
    throw new Error(`combineTargets: ${basis.length} basis targets but ${coefficients.length} coefficients`);
  const acc = new Float64Array(basis[0]?.length ?? 0);
  basis.forEach((b, j) => {
    const k = coefficients[j]!;
    if (k === 0) return;
    for (let i = 0; i < b.length; i++) acc[i]! += k * b[i]!;
  });
  return Float32Array.from(acc);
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

/**
 * The 54 basis targets of one primitive: for each feature (Table 1 order) and axis, weight × unit axis,
 * or the given targets of that feature (`given[i]`: its x, y, z targets, e.g. a file's, kept as they are).
 * @param vertexCount vertices of the primitive (each weight array has this length)
 */
export function basisTargets(
  weights: FeatureWeights,
  vertexCount: number,
  given?: readonly (readonly Float32Array[] | null)[],
): Float32Array[] {
  return FEATURES.flatMap((_f, i) =>
    BASIS_AXES.map((_a, d) => {
      const kept = given?.[i]?.[d];
      if (kept) return Float32Array.from(kept);
      const t = new Float32Array(3 * vertexCount);
      const w = weights[i]!;
      for (let v = 0; v < vertexCount; v++) t[3 * v + d] = w[v]!;
      return t;
    }),
  );
}

/**
 * All 66 target deltas of one primitive (xyz per vertex, m), in src/render/names.ts `REQUIRED_TARGETS`
 * order.
 * @param blink the two blink deltas (already computed or read from the file)
 * @param given per feature, basis targets to keep as they are ({@link basisTargets})
 */
export function primitiveTargets(
  weights: FeatureWeights,
  blink: { readonly left: Float32Array; readonly right: Float32Array },
  given?: readonly (readonly Float32Array[] | null)[],
): Float32Array[] {
  const n = blink.left.length / 3;
  const basis = basisTargets(weights, n, given);
  const out: Float32Array[] = [...basis];
  for (const id of EXPRESSION_IDS) out.push(combineTargets(basis, expressionDisplacements(id)));
  out.push(blink.left, blink.right);
  return out;
}
