/**
 * Eyelid weights and lid rotation, shared by the bundled heads' build and any head with two lid weight
 * sets (the bundled heads: the CC0 orbicularis03 and orbicularis04 skin weights). Lids move by rotating
 * about the horizontal (x) axis through the eyeball centre. Pure: no three.js, no DOM.
 */
import { cleanWeight } from './falloff.js';
import type { Vec3 } from './weights.js';

/** Per eye, one weight per vertex for the upper and the lower lid; a vertex is in at most one of them. */
export interface LidWeights {
  readonly upper: { readonly left: Float32Array; readonly right: Float32Array };
  readonly lower: { readonly left: Float32Array; readonly right: Float32Array };
}

/** Lid rotations (rad at lid weight 1): `upper` > 0 lifts the upper lid, `lower` > 0 lowers the lower lid. */
export interface LidOpening {
  readonly upper: number;
  readonly lower: number;
}

const maxOf = (a: ArrayLike<number>) => {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, a[i]!);
  return m;
};

/**
 * Disjoint, normalised eyelid weights per eye from two overlapping raw weight sets:
 * upper = max(0, u − l) / max u, lower = max(0, l − u) / max l (cleaned, falloff.ts `cleanWeight`),
 * split between the eyes by the sign of x (+x = the character's left).
 * @param positions xyz per vertex (m, head frame)
 * @param upperRaw, lowerRaw one raw weight per vertex
 */
export function disjointLids(
  positions: ArrayLike<number>,
  upperRaw: ArrayLike<number>,
  lowerRaw: ArrayLike<number>,
): LidWeights {
  const n = upperRaw.length;
  const upMax = maxOf(upperRaw),
    loMax = maxOf(lowerRaw);
  const make = (upper: boolean, side: 1 | -1) =>
    Float32Array.from({ length: n }, (_, v) => {
      if (Math.sign(positions[3 * v]!) !== side) return 0;
      const u = upperRaw[v]!,
        l = lowerRaw[v]!;
      return cleanWeight(upper ? (u - l) / upMax : (l - u) / loMax);
    });
  return {
    upper: { left: make(true, 1), right: make(true, -1) },
    lower: { left: make(false, 1), right: make(false, -1) },
  };
}

/**
 * Opens (or closes) the eyes of a mesh in place: upper-lid vertices rotate up by `opening.upper` × weight
 * and lower-lid vertices down by `opening.lower` × weight, about the horizontal axis through each eye's
 * centre.
 * @param positions xyz per vertex (m), changed in place
 */
export function rotateLids(
  positions: Float64Array,
  lids: LidWeights,
  centres: { readonly left: Vec3; readonly right: Vec3 },
  opening: LidOpening,
): void {
  const P = positions;
  for (const side of ['left', 'right'] as const) {
    const c = centres[side];
    const up = lids.upper[side],
      lo = lids.lower[side];
    for (let v = 0; v < up.length; v++) {
      const angle = up[v]! > 0 ? -opening.upper * up[v]! : lo[v]! > 0 ? opening.lower * lo[v]! : 0;
      if (angle === 0) continue;
      const py = P[3 * v + 1]! - c[1],
        pz = P[3 * v + 2]! - c[2];
      const cos = Math.cos(angle),
        sin = Math.sin(angle);
      P[3 * v + 1] = c[1] + py * cos - pz * sin;
      P[3 * v + 2] = c[2] + py * sin + pz * cos;
    }
  }
}
