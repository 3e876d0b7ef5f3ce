/**
 * Normal deltas of morph targets, for the bundled heads' build (scripts/heads/) and the rig editor's
 * export alike: glTF morph targets may carry NORMAL deltas next to POSITION, and three.js, Blender and
 * Unity shade with `normalize(N + Σ wᵢ ΔNᵢ)`. The normals are area-weighted vertex normals (the sum of
 * the unnormalised face normals around a vertex) over one welded triangle mesh, so a surface split into
 * primitives (skin, lips, mouth interior) has no seam. Derived only from the targets' position deltas,
 * whatever moves them. Pure: no three.js, no DOM.
 */

import { normalSums, normalizeEach } from './geometry.js';
import { weldByPosition, type PrimitiveGeometry } from './mesh.js';
import { secantNormalDeltas, type OperatingFields } from './secant.js';

/**
 * Unit area-weighted vertex normals of an indexed triangle mesh (a vertex on no triangle gets 0, 0, 0).
 * @param positions xyz per vertex (any unit)
 * @param indices three vertex indices per triangle
 */
export function areaNormals(positions: ArrayLike<number>, indices: ArrayLike<number>): Float64Array {
  const m = normalSums(positions, indices);
  for (let i = 0; i < m.length; i += 3) {
    const l = Math.hypot(m[i]!, m[i + 1]!, m[i + 2]!);
    if (l === 0) continue;
    m[i]! /= l;
    m[i + 1]! /= l;
    m[i + 2]! /= l;
  }
  return m;
}

/**
 * Exact normal delta of a morph target at weight 1, with {@link areaNormals}: `λ·n₁ − n₀` per vertex,
 * where n₀ = n(positions), n₁ = n(positions + delta) and λ = 1, except where a vertex turns by more than
 * 60°: there λ < 1 is the largest that keeps every component within ±1, so normalised-integer storage
 * holds it. Either way `normalize(n₀ + Δn) = n₁` exactly — except where no λ ≥ 0.1 does (the vertex
 * flips, on a fold-over): there `n₁ − n₀` clamped to ±1. For the expression and blink targets.
 * @param delta xyz per vertex, same unit as `positions`
 */
export function normalDeltas(
  positions: ArrayLike<number>,
  indices: ArrayLike<number>,
  delta: ArrayLike<number>,
): Float64Array {
  const moved = new Float64Array(positions.length);
  for (let i = 0; i < moved.length; i++) moved[i] = positions[i]! + delta[i]!;
  const n0 = areaNormals(positions, indices),
    n1 = areaNormals(moved, indices);
  for (let i = 0; i < n1.length; i += 3) {
    let lambda = 1;
    for (let k = 0; k < 3; k++) {
      const a = n1[i + k]!,
        b = n0[i + k]!;
      if (a > 0) lambda = Math.min(lambda, (1 + b) / a);
      else if (a < 0) lambda = Math.min(lambda, (1 - b) / -a);
    }
    // λ → 0 where the vertex flips (its normal opposes a component of n₀ at ±1): no delta in ±1
    // reaches n₁ there, so the plain difference, clamped.
    const exact = lambda >= 0.1;
    for (let k = 0; k < 3; k++) {
      const d = (exact ? lambda : 1) * n1[i + k]! - n0[i + k]!;
      n1[i + k] = exact ? d : Math.min(1, Math.max(-1, d));
    }
  }
  return n1;
}

/**
 * First-order normal delta of a morph target per unit of weight: `d/ds n(positions + s·delta)` at
 * s = 0, analytically (the derivative of the unit area-weighted normal, perpendicular to it). For the
 * basis targets, whose weight is a displacement in metres: the delta is per metre.
 * @param delta xyz per vertex, same unit as `positions`; the result is per that unit of weight
 */
export function normalDerivative(
  positions: ArrayLike<number>,
  indices: ArrayLike<number>,
  delta: ArrayLike<number>,
): Float64Array {
  const m = normalSums(positions, indices);
  const dm = new Float64Array(positions.length);
  for (let t = 0; t + 2 < indices.length; t += 3) {
    const a = 3 * indices[t]!,
      b = 3 * indices[t + 1]!,
      c = 3 * indices[t + 2]!;
    const dax = delta[a]!,
      day = delta[a + 1]!,
      daz = delta[a + 2]!;
    // d[(b − a) × (c − a)] = (db − da) × (c − a) + (b − a) × (dc − da)
    const dux = delta[b]! - dax,
      duy = delta[b + 1]! - day,
      duz = delta[b + 2]! - daz;
    const dvx = delta[c]! - dax,
      dvy = delta[c + 1]! - day,
      dvz = delta[c + 2]! - daz;
    if (dux === 0 && duy === 0 && duz === 0 && dvx === 0 && dvy === 0 && dvz === 0) continue;
    const ux = positions[b]! - positions[a]!,
      uy = positions[b + 1]! - positions[a + 1]!,
      uz = positions[b + 2]! - positions[a + 2]!;
    const vx = positions[c]! - positions[a]!,
      vy = positions[c + 1]! - positions[a + 1]!,
      vz = positions[c + 2]! - positions[a + 2]!;
    const nx = duy * vz - duz * vy + (uy * dvz - uz * dvy),
      ny = duz * vx - dux * vz + (uz * dvx - ux * dvz),
      nz = dux * vy - duy * vx + (ux * dvy - uy * dvx);
    for (const i of [a, b, c]) {
      dm[i]! += nx;
      dm[i + 1]! += ny;
      dm[i + 2]! += nz;
    }
  }
  // Scaled by the base sum's length, not projected: the shader normalises n + s·Δn = (m + s·dm) / |m|.
  for (let i = 0; i < dm.length; i += 3) {
    const l = Math.hypot(m[i]!, m[i + 1]!, m[i + 2]!);
    const k = l === 0 ? 0 : 1 / l;
    dm[i]! *= k;
    dm[i + 1]! *= k;
    dm[i + 2]! *= k;
  }
  return dm;
}

/**
 * How a target's normal delta is computed: `exact` at weight 1, `firstOrder` per unit of weight (the
 * tangent), or `secant` per unit of weight, fitted jointly with the other `secant` targets over sample
 * fields ({@link secantDeltas}).
 */
export type NormalDeltaKind = 'exact' | 'firstOrder' | 'secant';

/**
 * Secant normal deltas of targets driven together (the basis targets): their tangents
 * ({@link normalDerivative}) refined by src/rig/secant.ts `secantNormalDeltas` over `fit`'s sample fields.
 * @param deltas per target, the position deltas (xyz per vertex, per unit of weight)
 * @param fit sample fields (one weight per target) and their weights, e.g. secant.ts `operatingFields`
 * @returns per target, its normal delta per unit of weight
 */
export function secantDeltas(
  positions: ArrayLike<number>,
  indices: ArrayLike<number>,
  deltas: readonly ArrayLike<number>[],
  fit: OperatingFields,
): Float64Array[] {
  const tangents = deltas.map((d) => normalDerivative(positions, indices, d));
  return secantNormalDeltas(positions, indices, deltas, tangents, fit);
}

/**
 * The normal delta of one target by kind ({@link normalDeltas} or {@link normalDerivative}; a `secant`
 * target needs the others: {@link secantDeltas}).
 * @throws Error for kind `secant`
 */
export function targetNormals(
  positions: ArrayLike<number>,
  indices: ArrayLike<number>,
  delta: ArrayLike<number>,
  kind: NormalDeltaKind,
): Float64Array {
  if (kind === 'secant')
    throw new Error('targetNormals: a secant delta is fitted with the others (secantDeltas)');
  return kind === 'exact'
    ? normalDeltas(positions, indices, delta)
    : normalDerivative(positions, indices, delta);
}

/**
 * The normal the shader uses: `normalize(base + Σ weights[j] × deltas[j])` per vertex.
 * @returns unit normals, xyz per vertex
 */
export function blendNormals(
  base: ArrayLike<number>,
  deltas: readonly ArrayLike<number>[],
  weights: ArrayLike<number>,
): Float64Array {
  const out = Float64Array.from(base as ArrayLike<number>);
  deltas.forEach((d, j) => {
    const w = weights[j]!;
    if (w === 0) return;
    for (let i = 0; i < out.length; i++) out[i]! += w * d[i]!;
  });
  return normalizeEach(out);
}

/**
 * Prepares normal deltas for a sparse float accessor: components below `floor` in magnitude become 0
 * (so vertices that do not turn are left out), the rest keep `bits` bits of mantissa (default 12: a
 * relative error below 2.5 × 10⁻⁴), which compresses better. Deterministic.
 * @param floor default 1e-4 (per unit of weight)
 */
export function compactNormals(values: ArrayLike<number>, floor = 1e-4, bits = 12): Float32Array {
  const out = Float32Array.from(values as ArrayLike<number>);
  const u = new Uint32Array(out.buffer);
  const mask = (0xffffffff << (23 - bits)) >>> 0;
  const half = 1 << (22 - bits);
  for (let i = 0; i < out.length; i++) {
    if (Math.abs(out[i]!) < floor) {
      out[i] = 0;
      continue;
    }
    u[i] = ((u[i]! + half) & mask) >>> 0;
  }
  return out;
}

/** One primitive's geometry: xyz per vertex; `indices` null = non-indexed triangles. */
export type NormalGeometry = PrimitiveGeometry;

/**
 * Normals and normal deltas of a surface split into primitives (as a glTF file splits a head at
 * material and UV seams): the primitives are welded (vertices closer than `tolerance`, default 1e-6 m,
 * become one), the normals computed once over the welded mesh and handed back per primitive, so there is
 * no seam where primitives meet.
 * @param targets per primitive, per target: the position deltas (xyz per vertex)
 * @param kinds per target: `firstOrder` or `secant` (per unit of weight) or `exact` (at weight 1)
 * @param fit the sample fields of the `secant` targets (one weight per `secant` target, in order);
 *   required when any target is `secant`
 * @returns per primitive: its unit base normals and, per target, its normal deltas
 * @throws Error when a target is `secant` and `fit` is missing
 */
export function weldedNormals(
  primitives: readonly NormalGeometry[],
  targets: readonly (readonly ArrayLike<number>[])[],
  kinds: readonly NormalDeltaKind[],
  tolerance = 1e-6,
  fit?: OperatingFields,
): { normals: Float32Array; deltas: Float32Array[] }[] {
  const { positions, indices, maps } = weldByPosition(primitives, tolerance);
  const scatter = (welded: Float64Array) =>
    maps.map((map) => {
      const out = new Float32Array(3 * map.length);
      map.forEach((w, v) => out.set(welded.subarray(3 * w, 3 * w + 3), 3 * v));
      return out;
    });
  const base = scatter(areaNormals(positions, indices));
  const welded = kinds.map((_kind, j) => {
    const d = new Float64Array(positions.length);
    // A welded vertex takes the delta of the last primitive that has it (they agree on a rigged head).
    maps.forEach((map, i) => {
      const t = targets[i]![j]!;
      map.forEach((w, v) => {
        for (let k = 0; k < 3; k++) d[3 * w + k] = t[3 * v + k]!;
      });
    });
    return d;
  });
  const secant = kinds.flatMap((kind, j) => (kind === 'secant' ? [j] : []));
  if (secant.length > 0 && !fit)
    throw new Error('weldedNormals: secant targets need the sample fields (fit)');
  const fitted = secant.length
    ? secantDeltas(
        positions,
        indices,
        secant.map((j) => welded[j]!),
        fit!,
      )
    : [];
  const deltas = kinds.map((kind, j) =>
    scatter(
      kind === 'secant' ? fitted[secant.indexOf(j)]! : targetNormals(positions, indices, welded[j]!, kind),
    ),
  );
  return base.map((normals, i) => ({ normals, deltas: deltas.map((d) => d[i]!) }));
}
