/**
 * Fitted (secant) normal deltas of the basis targets. The first-order delta of a basis target (its
 * tangent, src/rig/normals.ts `normalDerivative`) is exact for small moves of one feature, but a face at
 * gain 2.4 moves several overlapping regions by centimetres at once, and the area-weighted normal of the
 * deformed skin is quadratic in the weights (the cross products of two targets' edge displacements): at
 * the mouth corners and the glabella the tangents alone miss by 15–30°. Here, per vertex, the deltas of
 * the targets that turn it are fitted by least squares so that `N + Σ w·ΔN` matches the recomputed
 * normal over sample fields spanning the operating range, regularised towards the tangents (so a small
 * move of one feature stays first-order right). The result is still one linear delta per metre of
 * displacement, as glTF requires: a secant of the nonlinear normal over the operating range rather than
 * its tangent at rest. Deterministic (seeded samples, fixed summation order). Pure: no three.js, no DOM.
 */
import { EXPRESSION_IDS, createRng } from '../engine/index.js';
import { expressionDisplacements } from './targets.js';
import { faceCross } from './geometry.js';

/** Options of {@link operatingFields}. */
export interface OperatingFieldOptions {
  /** Seed of the random blends; default 14. */
  readonly seed?: number;
  /** Number of random blends of two or three expressions; default 120. */
  readonly blends?: number;
  /** Largest gain (the paper's stimuli go to 2.4); default 2.4. */
  readonly maxGain?: number;
  /** Each sample weighs (gain / maxGain) to this power; default 2. */
  readonly emphasis?: number;
  /** Weight factors per kind of sample (expressions, single features, blends); default 3, 1, 1. */
  readonly kindWeights?: readonly [number, number, number];
}

/** Sample fields and their weights, for {@link secantNormalDeltas}. */
export interface OperatingFields {
  readonly fields: Float64Array[];
  readonly weights: Float64Array;
}

/**
 * Sample fields spanning the operating range, for {@link secantNormalDeltas}: every expression at
 * 0.25, 0.5, 0.75 and 1 × `maxGain`; every feature of every expression alone at `maxGain` and half of
 * it; and seeded random blends of two or three expressions (proportions uniform, summing to 1) at gains
 * uniform in [0.1, 1) × `maxGain`. Each sample weighs its kind's weight × (gain / `maxGain`)^`emphasis`
 * (the far end of the range is where the normals are least linear). Knows no expression names: it only
 * scales and sums the given fields.
 * @param expressions per expression, its basis weights at intensity 1 (m; the 54 basis targets in
 *   src/render/names.ts `BASIS_TARGETS` order: feature-major, renderer x, y, z), e.g. src/rig/targets.ts
 *   `expressionDisplacements`
 * @returns one field (basis weights, m) per sample, and its weight
 * @throws Error when there are no expressions or their lengths differ
 */
export function operatingFields(
  expressions: readonly ArrayLike<number>[],
  options: OperatingFieldOptions = {},
): OperatingFields {
  const { seed = 14, blends = 120, maxGain = 2.4, emphasis = 2 } = options;
  const kw = options.kindWeights ?? [3, 1, 1];
  const n = expressions[0]?.length ?? 0;
  if (n === 0 || expressions.some((e) => e.length !== n))
    throw new Error(`operatingFields: need expressions of one non-zero length, got ${expressions.length}`);
  const out: Float64Array[] = [];
  const weights: number[] = [];
  const push = (field: Float64Array, f: number, kind: number) => {
    out.push(field);
    weights.push(kw[kind]! * f ** emphasis);
  };
  const scaled = (e: ArrayLike<number>, g: number) => Float64Array.from(e as ArrayLike<number>, (x) => g * x);
  for (const e of expressions) for (const f of [0.25, 0.5, 0.75, 1]) push(scaled(e, f * maxGain), f, 0);
  for (const e of expressions)
    for (let feature = 0; 3 * feature < n; feature++) {
      if (e[3 * feature] === 0 && e[3 * feature + 1] === 0 && e[3 * feature + 2] === 0) continue;
      for (const f of [0.5, 1]) {
        const one = new Float64Array(n);
        for (let k = 0; k < 3; k++) one[3 * feature + k] = f * maxGain * e[3 * feature + k]!;
        push(one, f, 1);
      }
    }
  const rng = createRng(seed);
  for (let b = 0; b < blends && expressions.length > 1; b++) {
    const k = Math.min(expressions.length, rng() < 0.5 ? 2 : 3);
    const picked: number[] = [];
    while (picked.length < k) {
      const i = Math.floor(rng() * expressions.length);
      if (!picked.includes(i)) picked.push(i);
    }
    const p = picked.map(() => 0.1 + rng());
    const sum = p.reduce((a, x) => a + x, 0);
    const f = 0.1 + 0.9 * rng();
    const gain = f * maxGain;
    const field = new Float64Array(n);
    picked.forEach((i, j) => {
      const e = expressions[i]!;
      for (let c = 0; c < n; c++) field[c]! += ((gain * p[j]!) / sum) * e[c]!;
    });
    push(field, f, 2);
  }
  return { fields: out, weights: Float64Array.from(weights) };
}

/** {@link operatingFields} of the engine's expressions (the rig editor's exports; `npm run heads` bakes the same). */
export function engineOperatingFields(options: OperatingFieldOptions = {}): OperatingFields {
  return operatingFields(
    EXPRESSION_IDS.map((id) => expressionDisplacements(id, 1)),
    options,
  );
}

/** Options of {@link secantNormalDeltas}. */
export interface SecantOptions {
  /** Sample fields: per sample one weight per target (the targets' unit, m for the basis), e.g. {@link operatingFields}. */
  readonly fields: readonly ArrayLike<number>[];
  /**
   * Pull towards the tangent, relative to each target's mean squared weight over the samples; default
   * 0.1 (0 = plain least squares; large = the tangent).
   */
  readonly regularisation?: number;
  /**
   * A target is fitted at a vertex only where its tangent has a component of at least this magnitude
   * there (per unit of weight); elsewhere the delta is the tangent (so the deltas stay as sparse as the
   * tangents). Default 0.05 (per metre: 0.14° at a 5 cm move).
   */
  readonly floor?: number;
  /** Rounds of fitting: the first to the normal sums, each further one to their directions only; default 10. */
  readonly iterations?: number;
  /** A weight per sample field; default 1 each. */
  readonly weights?: ArrayLike<number>;
  /** Over-relaxation of the direction-only rounds (1 = none); default 1.8. */
  readonly relaxation?: number;
}

/**
 * Fitted normal deltas: per vertex, the deltas X of the targets whose tangent turns it minimise
 * Σ_samples s·c·|n₀ + Σ w·X − y|² + λ Σ_targets σ²|X − tangent|², where s is the sample's weight, λ the
 * `regularisation` and σ² the target's mean squared weight over the samples. In the first round y =
 * m(w)/|m₀|, m the area-weighted normal sum of the deformed mesh (so y = n₀ + Σ w·tangent + O(w²)), and
 * c = 1/max(|y|, ¼)² weighs the residual as an angle; in each later round only the direction counts: y is
 * the recomputed normal's direction at the length ℓ the current fit has along it, c = 1/max(ℓ, ¼)², and
 * the new X is over-relaxed by `relaxation`. Samples where the vertex touches a folded-over triangle
 * (whose normal is no surface's) are left out. Deterministic: fixed orders of summation.
 * @param positions xyz per vertex (m)
 * @param indices three vertex indices per triangle
 * @param deltas per target, the position deltas (xyz per vertex, m per unit of weight)
 * @param tangents per target, its first-order normal delta (src/rig/normals.ts `normalDerivative`)
 * @returns per target, its fitted normal delta (xyz per vertex, per unit of weight)
 * @throws Error when a field's length is not the number of targets
 */
export function secantNormalDeltas(
  positions: ArrayLike<number>,
  indices: ArrayLike<number>,
  deltas: readonly ArrayLike<number>[],
  tangents: readonly ArrayLike<number>[],
  options: SecantOptions,
): Float64Array[] {
  const { fields, regularisation = 0.1, floor = 0.05, iterations = 10, weights, relaxation = 1.8 } = options;
  const J = deltas.length,
    V = positions.length / 3,
    T = Math.floor(indices.length / 3);
  for (const f of fields)
    if (f.length !== J) throw new Error(`secantNormalDeltas: a field has ${f.length} weights, not ${J}`);

  // Which targets are fitted at each vertex (compressed rows), and where their blocks live.
  const actStart = new Uint32Array(V + 1);
  const act: number[] = [];
  for (let v = 0; v < V; v++) {
    for (let j = 0; j < J; j++) {
      const t = tangents[j]!;
      if (Math.max(Math.abs(t[3 * v]!), Math.abs(t[3 * v + 1]!), Math.abs(t[3 * v + 2]!)) >= floor)
        act.push(j);
    }
    actStart[v + 1] = act.length;
  }
  const aStart = new Uint32Array(V + 1);
  for (let v = 0; v < V; v++) aStart[v + 1] = aStart[v]! + (actStart[v + 1]! - actStart[v]!) ** 2;
  const A = new Float64Array(aStart[V]!),
    B = new Float64Array(3 * act.length);

  // Each target's moving components, for deforming sparsely.
  const moving = deltas.map((d) => {
    const nz: number[] = [];
    for (let i = 0; i < d.length; i++) if (d[i] !== 0) nz.push(i);
    return Uint32Array.from(nz);
  });

  const cross = (P: ArrayLike<number>, t: number, out: Float64Array, o: number) =>
    faceCross(P, indices, t, out, o);
  const c0 = new Float64Array(3 * T);
  for (let t = 0; t < T; t++) cross(positions, t, c0, 3 * t);
  const sums = (crosses: Float64Array, out: Float64Array) => {
    out.fill(0);
    for (let t = 0; t < T; t++)
      for (let k = 0; k < 3; k++) {
        const i = 3 * indices[3 * t + k]!;
        out[i]! += crosses[3 * t]!;
        out[i + 1]! += crosses[3 * t + 1]!;
        out[i + 2]! += crosses[3 * t + 2]!;
      }
  };
  const m0 = new Float64Array(3 * V);
  sums(c0, m0);
  const len0 = new Float64Array(V);
  for (let v = 0; v < V; v++) len0[v] = Math.hypot(m0[3 * v]!, m0[3 * v + 1]!, m0[3 * v + 2]!);

  // The recomputed normal sums at the fitted vertices, per sample (NaN where the vertex is folded over
  // or the sample moves none of its targets), over |m₀|.
  const fitted: number[] = [];
  for (let v = 0; v < V; v++) if (actStart[v + 1]! > actStart[v]! && len0[v]! > 0) fitted.push(v);
  const S = fields.length,
    F = fitted.length;
  const truth = new Float32Array(3 * F * S);
  const moved = new Float64Array(3 * V),
    cs = new Float64Array(3 * T),
    m = new Float64Array(3 * V),
    folded = new Uint8Array(V);
  const sigma2 = new Float64Array(J);
  fields.forEach((w, si) => {
    for (let j = 0; j < J; j++) sigma2[j]! += (w[j]! * w[j]!) / S;
    for (let i = 0; i < 3 * V; i++) moved[i] = positions[i]!;
    for (let j = 0; j < J; j++) {
      const wj = w[j]!;
      if (wj === 0) continue;
      const d = deltas[j]!;
      for (const i of moving[j]!) moved[i]! += wj * d[i]!;
    }
    folded.fill(0);
    for (let t = 0; t < T; t++) {
      cross(moved, t, cs, 3 * t);
      const dot = cs[3 * t]! * c0[3 * t]! + cs[3 * t + 1]! * c0[3 * t + 1]! + cs[3 * t + 2]! * c0[3 * t + 2]!;
      if (dot <= 0) for (let k = 0; k < 3; k++) folded[indices[3 * t + k]!] = 1;
    }
    sums(cs, m);
    fitted.forEach((v, f) => {
      const s = actStart[v]!,
        e = actStart[v + 1]!;
      let any = false;
      for (let a = s; a < e; a++) if (w[act[a]!] !== 0) any = true;
      const o = 3 * (si * F + f);
      for (let k = 0; k < 3; k++) truth[o + k] = any && !folded[v] ? m[3 * v + k]! / len0[v]! : NaN;
    });
  });

  const out = tangents.map((t) => Float64Array.from(t as ArrayLike<number>));
  const X = new Float64Array(3 * act.length);
  fitted.forEach((v) => {
    for (let a = actStart[v]!; a < actStart[v + 1]!; a++)
      for (let k = 0; k < 3; k++) X[3 * a + k] = tangents[act[a]!]![3 * v + k]!;
  });
  let kMax = 0;
  for (let v = 0; v < V; v++) kMax = Math.max(kMax, actStart[v + 1]! - actStart[v]!);
  const wv = new Float64Array(kMax);
  for (let iteration = 0; iteration < iterations; iteration++) {
    A.fill(0);
    B.fill(0);
    fields.forEach((w, si) => {
      fitted.forEach((v, f) => {
        const o = 3 * (si * F + f);
        if (Number.isNaN(truth[o]!)) return;
        const s = actStart[v]!,
          K = actStart[v + 1]! - s;
        for (let a = 0; a < K; a++) wv[a] = w[act[s + a]!]!;
        const n0x = m0[3 * v]! / len0[v]!,
          n0y = m0[3 * v + 1]! / len0[v]!,
          n0z = m0[3 * v + 2]! / len0[v]!;
        let yx = truth[o]!,
          yy = truth[o + 1]!,
          yz = truth[o + 2]!;
        let c = 1 / Math.max(Math.hypot(yx, yy, yz), 0.25) ** 2;
        if (iteration > 0) {
          // Only the angle counts: aim at the truth's direction, at the length the current fit has
          // along it, and weigh the residual by that length.
          let px = n0x,
            py = n0y,
            pz = n0z;
          for (let a = 0; a < K; a++) {
            const wa = wv[a]!;
            if (wa === 0) continue;
            px += wa * X[3 * (s + a)]!;
            py += wa * X[3 * (s + a) + 1]!;
            pz += wa * X[3 * (s + a) + 2]!;
          }
          const l = Math.hypot(yx, yy, yz);
          const along = Math.max((px * yx + py * yy + pz * yz) / l, 0.25);
          yx *= along / l;
          yy *= along / l;
          yz *= along / l;
          c = 1 / along ** 2;
        }
        const rx = yx - n0x,
          ry = yy - n0y,
          rz = yz - n0z;
        if (weights) c *= weights[si]!;
        const ao = aStart[v]!;
        // The lower triangle only: all choleskySolve reads.
        for (let a = 0; a < K; a++) {
          const wa = c * wv[a]!;
          if (wa === 0) continue;
          for (let b = 0; b <= a; b++) A[ao + a * K + b]! += wa * wv[b]!;
          B[3 * (s + a)]! += wa * rx;
          B[3 * (s + a) + 1]! += wa * ry;
          B[3 * (s + a) + 2]! += wa * rz;
        }
      });
    });
    for (const v of fitted) {
      const s = actStart[v]!,
        K = actStart[v + 1]! - s;
      const M = A.subarray(aStart[v]!, aStart[v + 1]!);
      const R = B.subarray(3 * s, 3 * (s + K));
      for (let a = 0; a < K; a++) {
        const j = act[s + a]!;
        const r = Math.max(regularisation * sigma2[j]!, 1e-12);
        M[a * K + a]! += r;
        for (let k = 0; k < 3; k++) R[3 * a + k]! += r * tangents[j]![3 * v + k]!;
      }
      choleskySolve(M, R, K);
      // Over-relaxed after the first round: the direction-only rounds converge slowly.
      const om = iteration === 0 ? 1 : relaxation;
      for (let i = 0; i < 3 * K; i++) X[3 * s + i] = X[3 * s + i]! + om * (R[i]! - X[3 * s + i]!);
    }
  }
  for (const v of fitted)
    for (let a = actStart[v]!; a < actStart[v + 1]!; a++)
      out[act[a]!]!.set(X.subarray(3 * a, 3 * a + 3), 3 * v);
  return out;
}

/**
 * Solves M X = R in place (M: K × K symmetric positive definite, row-major, of which only the lower
 * triangle is read and overwritten by its Cholesky factor; R: K × 3, overwritten by X).
 */
function choleskySolve(M: Float64Array, R: Float64Array, K: number): void {
  for (let i = 0; i < K; i++) {
    for (let j = 0; j <= i; j++) {
      let s = M[i * K + j]!;
      for (let k = 0; k < j; k++) s -= M[i * K + k]! * M[j * K + k]!;
      M[i * K + j] = i === j ? Math.sqrt(Math.max(s, 1e-300)) : s / M[j * K + j]!;
    }
  }
  for (let c = 0; c < 3; c++) {
    for (let i = 0; i < K; i++) {
      let s = R[3 * i + c]!;
      for (let k = 0; k < i; k++) s -= M[i * K + k]! * R[3 * k + c]!;
      R[3 * i + c] = s / M[i * K + i]!;
    }
    for (let i = K - 1; i >= 0; i--) {
      let s = R[3 * i + c]!;
      for (let k = i + 1; k < K; k++) s -= M[k * K + i]! * R[3 * k + c]!;
      R[3 * i + c] = s / M[i * K + i]!;
    }
  }
}
