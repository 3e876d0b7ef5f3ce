/**
 * The skin's texture coordinates: a cylindrical projection about the head's vertical axis, so the
 * generated skin maps (skin-maps.ts, wrinkle-maps.ts) need no unwrapping and stay nearly isometric over
 * the face. The hm08 uvs are not used: the skin is welded by position (one uv per vertex), the face is a
 * small part of hm08's body atlas, and its seams would tear the maps.
 *
 * `u = 0.5 + θ / 2π` with θ = atan2(x, z − {@link SKIN_UV.axisZ}) (u > 0.5 on the character's left, +x);
 * `v = 0.5 + (axisY − y) / metresPerUv` (v grows downwards). Arc length over the face ≈ metres per uv
 * unit × Δu at radius {@link SKIN_UV.radius}. The seam (u = 0 | 1) is at the back of the head, where no
 * view looks. The maps cover the window {@link SKIN_UV.window} of uv space.
 */

/** Constants of the projection (all in the renderer's head frame, metres). */
export const SKIN_UV = Object.freeze({
  /** z of the vertical projection axis (m; the eyes' centres are at z = 0). */
  axisZ: -0.06,
  /** y of uv v = 0.5 (m). */
  axisY: -0.015,
  /** Nominal radius at which u is isometric (m): the face's mean distance from the axis. */
  radius: 0.09,
  /** Metres per uv unit along v, and along u at {@link SKIN_UV.radius}: 2π · radius. */
  metresPerUv: 2 * Math.PI * 0.09,
  /** The maps' window in uv space: `[u0, v0]` and its size (uv units, square). */
  window: { u0: 0.3, v0: 0.3, size: 0.4 },
});

/** Projects a head-frame point (m) to uv. */
export function projectUv(x: number, y: number, z: number): [number, number] {
  const theta = Math.atan2(x, z - SKIN_UV.axisZ);
  return [0.5 + theta / (2 * Math.PI), 0.5 + (SKIN_UV.axisY - y) / SKIN_UV.metresPerUv];
}

/**
 * The point of the maps' window at uv, as window metres `[s, t]`: s along u (arc at the nominal radius,
 * 0 at the midline, > 0 the character's left), t along v (0 at y = axisY, > 0 downwards).
 */
export function uvToWindowMetres(u: number, v: number): [number, number] {
  return [(u - 0.5) * SKIN_UV.metresPerUv, (v - 0.5) * SKIN_UV.metresPerUv];
}

/** A head-frame point (m) in window metres (see {@link uvToWindowMetres}). */
export function windowMetres(p: readonly number[]): [number, number] {
  const [u, v] = projectUv(p[0]!, p[1]!, p[2]!);
  return uvToWindowMetres(u, v);
}

/** uv per vertex (two per vertex) of xyz positions. */
export function skinUvs(positions: ArrayLike<number>): Float32Array {
  const n = positions.length / 3;
  const out = new Float32Array(2 * n);
  for (let i = 0; i < n; i++) {
    const [u, v] = projectUv(positions[3 * i]!, positions[3 * i + 1]!, positions[3 * i + 2]!);
    out[2 * i] = u;
    out[2 * i + 1] = v;
  }
  return out;
}

/** Window metres `[s, t]` of texel (i, j) of an n × n map over the window (texel centres). */
export function texelMetres(i: number, j: number, n: number): [number, number] {
  const w = SKIN_UV.window;
  return uvToWindowMetres(w.u0 + ((i + 0.5) / n) * w.size, w.v0 + ((j + 0.5) / n) * w.size);
}
