/**
 * Automatic first guess of the 18 anchors for a head in the standard orientation (looking along +z, +y
 * up, the midline at the centre of its x range), from the front midline profile:
 * nose tip (the front-most point near the midline) → subnasale (deepest point of the profile 4–25 mm
 * below it) → upper lip (front-most below that) → lower lip → mouth slit (deepest between the lips) →
 * chin (front-most 15–45 mm below the lower lip). The subnasale–chin distance gives the scale of the
 * bundled male head's anchor template (params.ts `ANCHOR_TEMPLATE`), which places eyes, cheeks and
 * brows; every anchor is then dropped onto the front surface and snapped to the nearest vertex.
 * Pure: no three.js, no DOM.
 */
import { FEATURES, type FeatureName } from '../engine/index.js';
import { castFromFront } from '../../scripts/heads/geometry.js';
import { bounds, nearestVertex, type WeldedMesh } from './mesh.js';
import { ANCHOR_TEMPLATE, mirrorFeature } from './params.js';
import type { AnchorPositions, Vec3 } from './weights.js';

/** Result of {@link autoPlace}. */
export interface AutoPlacement {
  readonly anchors: AnchorPositions;
  /** Size relative to the template head (1 = the bundled male head). */
  readonly scale: number;
  /** The midline x used (m). */
  readonly midlineX: number;
}

/** Snaps a point to the nearest welded vertex. */
export function snapToVertex(mesh: WeldedMesh, p: readonly number[]): Vec3 {
  const v = nearestVertex(mesh, p);
  return [mesh.positions[3 * v]!, mesh.positions[3 * v + 1]!, mesh.positions[3 * v + 2]!];
}

/**
 * The mirror image of an anchor across the plane x = `midlineX`, snapped to the surface.
 */
export function mirrorAnchor(mesh: WeldedMesh, p: Vec3, midlineX = 0): Vec3 {
  return snapToVertex(mesh, [2 * midlineX - p[0], p[1], p[2]]);
}

/** Mirrors all left anchors to the right (and centres midline anchors' x is left alone). */
export function mirrorLeftToRight(mesh: WeldedMesh, anchors: AnchorPositions, midlineX = 0): AnchorPositions {
  const out = { ...anchors } as Record<FeatureName, Vec3>;
  for (const f of FEATURES)
    if (f.endsWith('Left')) out[mirrorFeature(f)] = mirrorAnchor(mesh, anchors[f], midlineX);
  return out;
}

/**
 * Guesses all 18 anchors.
 * @throws Error when the front midline profile cannot be found (the head is not in standard orientation)
 */
export function autoPlace(mesh: WeldedMesh): AutoPlacement {
  const P = mesh.positions;
  const n = P.length / 3;
  const { min, max } = bounds(P);
  const height = max[1] - min[1];
  const cx = (min[0] + max[0]) / 2;
  const near = 0.04 * height;
  let tip = -1;
  for (let v = 0; v < n; v++)
    if (Math.abs(P[3 * v]! - cx) < near && (tip < 0 || P[3 * v + 2]! > P[3 * tip + 2]!)) tip = v;
  if (tip < 0) throw new Error('auto-place: no vertices near the midline; is the head centred on x?');
  const tipY = P[3 * tip + 1]!;
  const s0 = height / 0.25;
  const step = 0.0005 * s0;
  // Front profile along the midline, from the nose tip downwards.
  const profile: { y: number; z: number }[] = [];
  for (let y = tipY; y > tipY - 0.14 * s0 && y > min[1]; y -= step) {
    const hit = castFromFront(P, mesh.indices, cx, y);
    if (hit) profile.push({ y, z: hit.point[2] });
  }
  if (profile.length < 20)
    throw new Error('auto-place: no front surface below the nose tip along the midline');
  const pick = (lo: number, hi: number, best: 'max' | 'min') => {
    let out: { y: number; z: number } | null = null;
    for (const p of profile)
      if (p.y >= lo && p.y <= hi && (!out || (best === 'max' ? p.z > out.z : p.z < out.z))) out = p;
    if (!out) throw new Error(`auto-place: no profile between y=${lo.toFixed(3)} and ${hi.toFixed(3)} m`);
    return out;
  };
  const sub = pick(tipY - 0.025 * s0, tipY - 0.004 * s0, 'min');
  const ls = pick(sub.y - 0.02 * s0, sub.y - 0.002 * s0, 'max');
  const li = pick(ls.y - 0.025 * s0, ls.y - 0.006 * s0, 'max');
  const sto = pick(li.y, ls.y, 'min');
  const chin = pick(li.y - 0.045 * s0, li.y - 0.015 * s0, 'max');
  const T = ANCHOR_TEMPLATE;
  const scale = (sub.y - chin.y) / (T.Nostrils[1] - T.Jaw[1]);
  const eyeY = sub.y - T.Nostrils[1] * scale;

  const front = (x: number, y: number): Vec3 => {
    const hit = castFromFront(P, mesh.indices, x, y);
    return snapToVertex(mesh, hit ? [x, y, hit.point[2]] : [x, y, max[2]]);
  };
  const out = {} as Record<FeatureName, Vec3>;
  for (const f of FEATURES) {
    const t = T[f];
    out[f] = front(cx + t[0] * scale, eyeY + t[1] * scale);
  }
  out.Nostrils = front(cx, sub.y);
  out.Jaw = front(cx, chin.y);
  for (const side of [1, -1] as const) {
    const L = side > 0 ? 'Left' : 'Right';
    out[`LipUpper${L}`] = front(cx + side * 0.0116 * scale, (ls.y + sto.y) / 2 + 0.25 * (ls.y - sto.y));
    out[`LipLower${L}`] = front(cx + side * 0.0116 * scale, (li.y + sto.y) / 2 + 0.25 * (li.y - sto.y));
    out[`LipCorner${L}`] = front(cx + side * T.LipCornerLeft[0] * scale, sto.y);
  }
  return { anchors: out, scale, midlineX: cx };
}
