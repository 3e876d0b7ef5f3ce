/**
 * Profiles of a head's front surface, for the automatic anchor placement (src/rig/autoplace.ts): a
 * vertical profile is the depth (z) of the front-most surface along a vertical line, sampled by rays
 * from the front; its bumps and dips are the face's midline landmarks (subnasale, lips, mouth slit,
 * chin), and the mouth slit traced sideways ends at the lip corners. Pure: no three.js, no DOM.
 */
import { castFromFront } from './geometry.js';

/** One sample of a vertical profile: height y and the front surface's depth z there (m). */
export interface ProfileSample {
  readonly y: number;
  readonly z: number;
}

/**
 * The front surface's depth along the vertical line at `x`, from `yTop` down to `yBottom` every `step`
 * (m); heights where no triangle lies in front are left out.
 */
export function frontProfile(
  positions: Float64Array,
  indices: Uint32Array,
  x: number,
  yTop: number,
  yBottom: number,
  step: number,
): ProfileSample[] {
  const out: ProfileSample[] = [];
  for (let k = 0, y = yTop; y >= yBottom; k++, y = yTop - k * step) {
    const hit = castFromFront(positions, indices, x, y);
    if (hit) out.push({ y, z: hit.point[2] });
  }
  return out;
}

/**
 * Walks down `profile` (samples ordered from top to bottom) from index `from` to the first local
 * maximum (`'max'`) or minimum (`'min'`) of `score` (default: z): the walk ends where the score has
 * turned back by more than `turn` (m), so noise smaller than that does not stop it.
 * @returns the index of the extreme, or −1 when the profile ends first
 */
export function nextExtreme(
  profile: readonly ProfileSample[],
  from: number,
  kind: 'max' | 'min',
  turn: number,
  score: (p: ProfileSample) => number = (p) => p.z,
): number {
  const sign = kind === 'max' ? 1 : -1;
  let best = -1;
  for (let i = from; i < profile.length; i++) {
    const s = sign * score(profile[i]!);
    if (best < 0 || s > sign * score(profile[best]!)) best = i;
    else if (sign * score(profile[best]!) - s > turn) return best;
  }
  return -1;
}

/** The mouth slit at one x: its height, the depth of its notch below the lips around it (m). */
export interface SlitSample {
  readonly x: number;
  readonly y: number;
  readonly z: number;
  /** How far the slit lies behind the lower of the two lips' fronts within `reach` above and below it. */
  readonly notch: number;
}

/**
 * The mouth slit at `x`: the deepest point of the vertical profile within `window` (m) of `yNear`, and how
 * deep its notch is (the lower of the highest front above it and below it, within `reach`, minus its
 * depth). Null when no surface lies in front there.
 */
export function slitAt(
  positions: Float64Array,
  indices: Uint32Array,
  x: number,
  yNear: number,
  window: number,
  reach: number,
  step: number,
): SlitSample | null {
  const p = frontProfile(positions, indices, x, yNear + window + reach, yNear - window - reach, step);
  let deepest = -1;
  for (let i = 0; i < p.length; i++)
    if (Math.abs(p[i]!.y - yNear) <= window && (deepest < 0 || p[i]!.z < p[deepest]!.z)) deepest = i;
  if (deepest < 0) return null;
  const d = p[deepest]!;
  let above = -Infinity,
    below = -Infinity;
  for (const s of p) {
    if (s.y > d.y && s.y - d.y <= reach) above = Math.max(above, s.z);
    if (s.y < d.y && d.y - s.y <= reach) below = Math.max(below, s.z);
  }
  return { x, y: d.y, z: d.z, notch: Math.min(above, below) - d.z };
}

/**
 * Traces the mouth slit sideways from near the midline (`x0`, at height `y0`) towards `side` (+1: +x,
 * −1: −x) in steps of `step`, following its height, while its notch stays at least `minNotch` deep.
 * @returns the slit samples from the midline outwards; the last is the lip corner's (the commissure's)
 *   lateral end of the slit
 */
export function traceSlit(
  positions: Float64Array,
  indices: Uint32Array,
  x0: number,
  y0: number,
  side: 1 | -1,
  opts: {
    readonly step: number;
    readonly maxWidth: number;
    readonly window: number;
    readonly reach: number;
    readonly minNotch: number;
  },
): SlitSample[] {
  const out: SlitSample[] = [];
  let y = y0;
  for (let dx = opts.step; dx <= opts.maxWidth; dx += opts.step) {
    const s = slitAt(positions, indices, x0 + side * dx, y, opts.window, opts.reach, opts.step / 2);
    if (!s || s.notch < opts.minNotch) break;
    out.push(s);
    y = s.y;
  }
  return out;
}

/**
 * The triangles of `indices` whose bounding box meets the box [x0, x1] × [y0, y1] (m): the front casts
 * of a region need only these. With `follow` (src/rig/mesh.ts `WeldedMesh.follow`), triangles with a
 * vertex that follows another part (hairs, lashes) are left out.
 */
export function trianglesIn(
  positions: Float64Array,
  indices: Uint32Array,
  x0: number,
  x1: number,
  y0: number,
  y1: number,
  follow?: Int32Array,
): Uint32Array {
  const out: number[] = [];
  for (let t = 0; t < indices.length; t += 3) {
    if (
      follow &&
      (follow[indices[t]!]! >= 0 || follow[indices[t + 1]!]! >= 0 || follow[indices[t + 2]!]! >= 0)
    )
      continue;
    let xa = Infinity,
      xb = -Infinity,
      ya = Infinity,
      yb = -Infinity;
    for (let k = 0; k < 3; k++) {
      const i = 3 * indices[t + k]!;
      xa = Math.min(xa, positions[i]!);
      xb = Math.max(xb, positions[i]!);
      ya = Math.min(ya, positions[i + 1]!);
      yb = Math.max(yb, positions[i + 1]!);
    }
    if (xb >= x0 && xa <= x1 && yb >= y0 && ya <= y1) out.push(indices[t]!, indices[t + 1]!, indices[t + 2]!);
  }
  return Uint32Array.from(out);
}

/** Where to look for the commissure (m, at the template's size; see {@link commissure}). */
export const COMMISSURE = Object.freeze({ band: 0.002, depth: 0.012, facing: 0.55, beyond: 0.004 });

/**
 * The lip corner's vertex: the commissure, where the surfaces between the lips (facing up or down:
 * |normal y| ≥ `facing`) end sideways. Among the vertices within `band` of the traced slit's height,
 * hidden from the front (skin at least 1 mm in front of them), at most `depth` behind the slit's front
 * and between half the slit's width and `beyond` past its end, the one farthest out. `normals` are the
 * mesh's unit vertex normals; `follow` marks vertices to skip (≥ 0: hairs, teeth).
 * @returns the vertex index, or −1 when none qualifies
 */
export function commissure(
  positions: Float64Array,
  indices: Uint32Array,
  normals: Float64Array,
  follow: Int32Array,
  slit: readonly SlitSample[],
  midlineX: number,
  side: 1 | -1,
  scale: number,
): number {
  const end = slit[slit.length - 1]!;
  const width = side * (end.x - midlineX);
  const c = COMMISSURE;
  const nearest = (x: number) =>
    slit.reduce((b, s) => (Math.abs(s.x - x) < Math.abs(b.x - x) ? s : b), slit[0]!);
  let best = -1;
  for (let v = 0; v < positions.length / 3; v++) {
    if (follow[v]! >= 0) continue;
    const x = positions[3 * v]!,
      y = positions[3 * v + 1]!,
      z = positions[3 * v + 2]!;
    const out = side * (x - midlineX);
    if (out < width / 2 || out > width + c.beyond * scale) continue;
    if (best >= 0 && out <= side * (positions[3 * best]! - midlineX)) continue;
    const s = nearest(x);
    if (Math.abs(y - s.y) > c.band * scale || z < s.z - c.depth * scale) continue;
    if (Math.abs(normals[3 * v + 1]!) < c.facing) continue;
    const hit = castFromFront(positions, indices, x, y);
    if (!hit || hit.point[2] - z < 0.001 * scale) continue;
    best = v;
  }
  return best;
}

/**
 * A lip's front on a vertical profile through the lips: going from the slit at `slitY` up (`dir` +1) or
 * down (−1), the first sample within `drop` (m) of the front-most sample on that side.
 * @returns null when the profile has nothing on that side
 */
export function lipFront(
  profile: readonly ProfileSample[],
  slitY: number,
  dir: 1 | -1,
  drop: number,
): ProfileSample | null {
  const side = profile.filter((p) => dir * (p.y - slitY) > 0).sort((a, b) => dir * (a.y - b.y));
  if (side.length === 0) return null;
  const top = Math.max(...side.map((p) => p.z));
  return side.find((p) => p.z >= top - drop)!;
}
