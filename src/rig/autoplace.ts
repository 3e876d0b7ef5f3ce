/**
 * Automatic first guess of the 18 anchors for a head in the standard orientation (looking along +z, +y
 * up, the midline at the centre of its x range), from the front midline profile:
 * nose tip (the front-most point near the midline), then walking down to each next local extreme:
 * subnasale (dip) → upper lip (bump) → mouth slit (dip) → lower lip (bump) → mentolabial sulcus (dip) →
 * chin (bump). The subnasale–chin distance gives the scale of the
 * bundled male head's anchor template (params.ts `ANCHOR_TEMPLATE`), which places eyes, cheeks and
 * brows; every anchor is then dropped onto the front surface and snapped to the nearest vertex.
 * Pure: no three.js, no DOM.
 */
import { FEATURES, type FeatureName } from '../engine/index.js';
import { castFromFront } from './geometry.js';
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
  // Walks down the profile from y0 to the first local extreme: it ends where the profile has turned back
  // by more than 0.5 mm (so small noise does not stop it).
  const turn = 0.0005 * s0;
  const next = (y0: number, kind: 'max' | 'min') => {
    const sign = kind === 'max' ? 1 : -1;
    let best: { y: number; z: number } | null = null;
    for (const p of profile) {
      if (p.y >= y0) continue;
      if (!best || sign * p.z > sign * best.z) best = p;
      else if (sign * (best.z - p.z) > turn) return best;
    }
    throw new Error(
      `auto-place: the midline profile has no ${kind === 'max' ? 'bump' : 'dip'} below y=${y0.toFixed(3)} m`,
    );
  };
  const sub = next(tipY, 'min');
  const ls = next(sub.y, 'max');
  const sto = next(ls.y, 'min');
  const li = next(sto.y, 'max');
  const sulcus = next(li.y, 'min');
  const chin = next(sulcus.y, 'max');
  const T = ANCHOR_TEMPLATE;
  const scale = (sub.y - chin.y) / (T.Nostrils[1] - T.Jaw[1]);
  const eyeY = sub.y - T.Nostrils[1] * scale;

  const front = (x: number, y: number): Vec3 => {
    const hit = castFromFront(P, mesh.indices, x, y);
    return snapToVertex(mesh, hit ? [x, y, hit.point[2]] : [x, y, max[2]]);
  };
  const zAt = (x: number, y: number) => castFromFront(P, mesh.indices, x, y)?.point[2] ?? -Infinity;
  // A lid anchor must be on the lid, not through the eye opening: from the template position, move away
  // from the eye line until the surface is within 6 mm of the lid skin 1.1 cm above (below) the eye line,
  // then (if it moved) 1 mm more.
  const lid = (x: number, y: number, dir: 1 | -1): Vec3 => {
    const ref = zAt(x, eyeY + dir * 0.011 * scale) - 0.006 * scale;
    let yy = y;
    while (zAt(x, yy) < ref && Math.abs(yy - eyeY) < 0.011 * scale) yy += dir * 0.0005 * scale;
    // If it had to move, 1 mm further, onto the front of the lid (the margin faces into the opening).
    return front(x, yy === y ? y : yy + dir * 0.001 * scale);
  };
  const out = {} as Record<FeatureName, Vec3>;
  for (const f of FEATURES) {
    const t = T[f];
    const x = cx + t[0] * scale,
      y = eyeY + t[1] * scale;
    out[f] = f.startsWith('LidUpper') ? lid(x, y, 1) : f.startsWith('LidLower') ? lid(x, y, -1) : front(x, y);
  }
  out.Nostrils = front(cx, sub.y);
  out.Jaw = front(cx, chin.y);
  for (const side of [1, -1] as const) {
    const L = side > 0 ? 'Left' : 'Right';
    out[`LipUpper${L}`] = front(cx + side * 0.0116 * scale, ls.y);
    out[`LipLower${L}`] = front(cx + side * 0.0116 * scale, li.y);
    out[`LipCorner${L}`] = front(cx + side * T.LipCornerLeft[0] * scale, sto.y);
  }
  return { anchors: out, scale, midlineX: cx };
}
