/**
 * The blink, for the bundled heads' build and the rig editor alike: `Blink.Left` / `Blink.Right` rotate
 * the lid vertices about the horizontal axis through the eyeball centre (upper down, lower up) by
 * angle × lid weight, so the margins meet over the cornea; vertices in front of the eye are pushed out a
 * little so the straight-line morph path never cuts into the cornea. Pure: no three.js, no DOM.
 */
import type { Vec3 } from './weights.js';

/** Blink rotation angles of one eye (rad, at lid weight 1): upper > 0 closes downwards, lower < 0 upwards. */
export interface LidAngles {
  readonly upperAngle: number;
  readonly lowerAngle: number;
}

/** An eyeball for the blink (m). */
export interface Eyeball {
  readonly centre: Vec3;
  /** Vertices in front of the eye farther than this from the centre are pushed out. */
  readonly radius: number;
  /** The morph path keeps 0.4 mm outside this radius. */
  readonly corneaRadius: number;
}

/** Shares of the gap between the lid margins that the upper and the lower lid close. */
export const BLINK_SHARES = Object.freeze({ upper: 0.8, lower: 0.2 } as const);
/** How far each margin rotates past the meeting point (rad), so the closed lids overlap. */
export const BLINK_OVERLAP = 0.03;
/** Clearance of the morph path outside the cornea (m). */
export const CORNEA_CLEARANCE = 0.0004;

/**
 * Angles that bring the lid anchors together a fifth of the way from the lower margin to the upper ({@link BLINK_SHARES}), each overlapping by {@link BLINK_OVERLAP}, about
 * the horizontal axis through `centre`; divided by the lid weight at each anchor, so the anchor vertex
 * turns by the full angle. Clamped to ≥ 1e-4 (upper) and ≤ −1e-4 (lower).
 * @param weightAt the lid weights at the upper and lower anchor vertices (default 1, 1)
 */
export function blinkAngles(
  upper: Vec3,
  lower: Vec3,
  centre: Vec3,
  weightAt: { readonly upper: number; readonly lower: number } = { upper: 1, lower: 1 },
): LidAngles {
  const elevation = (p: Vec3) => Math.atan2(p[1] - centre[1], p[2] - centre[2]);
  const gap = elevation(upper) - elevation(lower);
  return {
    upperAngle: Math.max(1e-4, (BLINK_SHARES.upper * gap + BLINK_OVERLAP) / weightAt.upper),
    lowerAngle: Math.min(-1e-4, -(BLINK_SHARES.lower * gap + BLINK_OVERLAP) / weightAt.lower),
  };
}

/**
 * Blink deltas of one eye (xyz per vertex, m): each lid vertex (upper weight > 0, else lower weight > 0)
 * rotates about +x through the eye centre by angle × weight; a vertex in front of the eye (z > centre)
 * and farther than `eye.radius` from it is scaled out from the centre by s ≥ 1 so that the chord's
 * midpoint stays {@link CORNEA_CLEARANCE} outside the cornea.
 * @param out written (not added to) at the lid vertices only; default a new zero array
 */
export function blinkDeltas(
  positions: ArrayLike<number>,
  upper: ArrayLike<number>,
  lower: ArrayLike<number>,
  eye: Eyeball,
  angles: LidAngles,
  out: Float32Array = new Float32Array(positions.length),
): Float32Array {
  const P = positions;
  const c = eye.centre;
  const clear = eye.corneaRadius + CORNEA_CLEARANCE;
  const n = Math.floor(positions.length / 3);
  for (let v = 0; v < n; v++) {
    const w = upper[v]! > 0 ? upper[v]! : lower[v]!;
    if (w === 0) continue;
    const angle = (upper[v]! > 0 ? angles.upperAngle : angles.lowerAngle) * w;
    const py = P[3 * v + 1]! - c[1],
      pz = P[3 * v + 2]! - c[2];
    const cos = Math.cos(angle),
      sin = Math.sin(angle);
    let ny = py * cos - pz * sin,
      nz = py * sin + pz * cos;
    const r = Math.hypot(P[3 * v]! - c[0], py, pz);
    if (pz > 0 && r > eye.radius) {
      // Keep the chord's midpoint outside the cornea: scale the end point by s ≥ 1.
      const q = Math.min(1, clear / r);
      const s = Math.max(1, -Math.cos(angle) + Math.sqrt(Math.cos(angle) ** 2 - 1 + 4 * q * q));
      ny *= s;
      nz *= s;
      out[3 * v] = (P[3 * v]! - c[0]) * (s - 1);
    }
    out[3 * v + 1] = ny - py;
    out[3 * v + 2] = nz - pz;
  }
  return out;
}
