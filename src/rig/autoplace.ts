/**
 * Automatic placement of the 18 anchors on a head in the standard orientation (looking along +z, +y up,
 * the midline at the centre of its x range, or midway between the eyes when they are known), from the
 * geometry of its front surface (src/rig/profile.ts):
 * - the front midline profile, walking down from the nose tip (the front-most point near the midline)
 *   to each next local extreme: subnasale (dip) → upper lip (bump) → mouth slit (dip) → lower lip (bump);
 * - the chin: the front-most point below the lower lip seen along a direction tilted 17° down
 *   ({@link CHIN_TILT}), the second bump of the profile's score z − tilt · y below the lower lip (the
 *   first is the lip's), after the dip between them, so a receding chin (no mentolabial sulcus, no forward bump) has one too;
 * - the lip corners: the mouth slit traced sideways from the midline until its notch is gone (the
 *   commissure), then the skin vertex there;
 * - the upper and lower lips: the front-most surface above and below the slit between 35 % and 65 % of
 *   the way to the corner;
 * - with the eyeball centres known ({@link AutoPlaceOptions}): the lids at the lid margins straight in
 *   front of the eyes, cheeks and brows at fixed offsets from the eyes (those of the heads build, scaled
 *   by the eyes' distance); without them, eyes, cheeks and brows come from the bundled male head's
 *   anchor template (params.ts `ANCHOR_TEMPLATE`), scaled by the subnasale–chin distance.
 * Every anchor is snapped to the nearest vertex (skipping parts that follow another: hairs, teeth).
 * Pure: no three.js, no DOM.
 */
import { FEATURES, type FeatureName } from '../engine/index.js';
import { castFromFront, vertexNormals } from './geometry.js';
import { bounds, components, nearestVertex, type WeldedMesh } from './mesh.js';
import { ANCHOR_TEMPLATE, mirrorFeature } from './params.js';
import {
  commissure,
  frontProfile,
  lipFront,
  nextExtreme,
  traceSlit,
  trianglesIn,
  type ProfileSample,
} from './profile.js';
import type { AnchorPositions, Vec3 } from './weights.js';

/** Result of {@link autoPlace}. */
export interface AutoPlacement {
  readonly anchors: AnchorPositions;
  /** Size relative to the template head (1 = the bundled male head). */
  readonly scale: number;
  /** The midline x used (m). */
  readonly midlineX: number;
}

/** What {@link autoPlace} may know besides the surface. */
export interface AutoPlaceOptions {
  /** The eyeball centres (m, same frame as the mesh), e.g. from the file's eye nodes or pivots. */
  readonly eyes?: { readonly left: Vec3; readonly right: Vec3 } | null;
}

/** The bundled male head's eyeball centres' distance from the midline (m): the template's eyes. */
export const TEMPLATE_EYE_X = 0.0293125;

/**
 * Slope (dz/dy) of the direction along which the chin is the front-most point: 0.3, 17° below the
 * horizontal. The soft-tissue chin (pogonion) is where the profile below the lips turns under at that
 * slope; on the twelve heads of the set it lands within a few mm of the bundled heads' chin vertex.
 */
export const CHIN_TILT = 0.3;

/**
 * Where the heads build puts the eye-relative anchors (m, from the eyeball centre, +x lateral, at the
 * bundled male's size): cheek 6 mm lateral and 32 mm below; inner brow 13 mm medial and outer brow
 * 17 mm lateral, 21 mm above (scripts/heads/rig.ts).
 */
export const EYE_OFFSETS = Object.freeze({
  cheek: [0.006, -0.032] as const,
  browInner: [-0.013, 0.021] as const,
  browOuter: [0.017, 0.021] as const,
});

/** What {@link eyeCentres} reads: a head source's pivots and eyeball primitives (src/rig/gltf.ts `HeadSource`). */
export interface EyeSource {
  readonly pivots: { readonly eyeLeft: Vec3; readonly eyeRight: Vec3 } | null;
  readonly eyes: {
    readonly left: readonly { readonly positions: ArrayLike<number> }[];
    readonly right: readonly { readonly positions: ArrayLike<number> }[];
  };
}

/**
 * The eyeball centres of a head for {@link autoPlace}: the file's eye pivots when it has them, else the
 * centres of the eyeball primitives' bounds, else null (no eyes known).
 */
export function eyeCentres(source: EyeSource): { left: Vec3; right: Vec3 } | null {
  if (source.pivots) return { left: source.pivots.eyeLeft, right: source.pivots.eyeRight };
  const centre = (prims: readonly { readonly positions: ArrayLike<number> }[]): Vec3 | null => {
    if (prims.length === 0) return null;
    const lo = [Infinity, Infinity, Infinity],
      hi = [-Infinity, -Infinity, -Infinity];
    for (const p of prims) {
      const b = bounds(p.positions);
      for (let k = 0; k < 3; k++) {
        lo[k] = Math.min(lo[k]!, b.min[k]!);
        hi[k] = Math.max(hi[k]!, b.max[k]!);
      }
    }
    return [(lo[0]! + hi[0]!) / 2, (lo[1]! + hi[1]!) / 2, (lo[2]! + hi[2]!) / 2];
  };
  const left = centre(source.eyes.left),
    right = centre(source.eyes.right);
  return left && right ? { left, right } : null;
}

/** How far above and below the mouth slit a lip's front is looked for (m, at the template's size). */
export const LIP_REACH = 0.008;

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

/** The landmarks of the front midline profile (heights y and depths z, m). */
export interface Midline {
  readonly tip: ProfileSample;
  readonly sub: ProfileSample;
  readonly ls: ProfileSample;
  readonly sto: ProfileSample;
  readonly li: ProfileSample;
  readonly chin: ProfileSample;
}

/**
 * Finds the midline landmarks: nose tip, subnasale, upper lip, mouth slit, lower lip, chin.
 * `size` is the head's size relative to the template (for the search lengths and noise thresholds).
 */
export function midline(
  mesh: WeldedMesh,
  cx: number,
  size: number,
  eyeY: number | null,
  triangles: Uint32Array = mesh.indices,
  skip: Int32Array = mesh.follow,
): Midline {
  const P = mesh.positions;
  const n = P.length / 3;
  const near = 0.01 * size;
  let tip = -1;
  for (let v = 0; v < n; v++) {
    if (skip[v]! >= 0 || Math.abs(P[3 * v]! - cx) > near) continue;
    const y = P[3 * v + 1]!;
    if (eyeY !== null && (y > eyeY - 0.01 * size || y < eyeY - 0.09 * size)) continue;
    if (tip < 0 || P[3 * v + 2]! > P[3 * tip + 2]!) tip = v;
  }
  if (tip < 0) throw new Error('auto-place: no vertices near the midline; is the head centred on x?');
  const tipY = P[3 * tip + 1]!;
  const profile = frontProfile(P, triangles, cx, tipY, tipY - 0.14 * size, 0.00025 * size);
  if (profile.length < 80)
    throw new Error('auto-place: no front surface below the nose tip along the midline');
  const turn = 0.0005 * size;
  const names = ['subnasale (dip)', 'upper lip (bump)', 'mouth slit (dip)', 'lower lip (bump)'];
  const at: number[] = [0];
  (['min', 'max', 'min', 'max'] as const).forEach((kind, k) => {
    const i = nextExtreme(profile, at[k]!, kind, turn);
    if (i < 0)
      throw new Error(
        `auto-place: the midline profile has no ${names[k]} below y=${profile[at[k]!]!.y.toFixed(3)} m`,
      );
    at.push(i);
  });
  // The chin: along the tilted direction, the lower lip's bump, the first dip below it, then the next
  // bump.
  const tilted = (p: ProfileSample) => p.z - CHIN_TILT * p.y;
  const fine = 0.0002 * size;
  const lip = nextExtreme(profile, at[4]!, 'max', fine, tilted);
  const dip = lip < 0 ? -1 : nextExtreme(profile, lip, 'min', fine, tilted);
  const chin = dip < 0 ? -1 : nextExtreme(profile, dip, 'max', fine, tilted);
  if (chin < 0)
    throw new Error(`auto-place: no chin below the lower lip (y=${profile[at[4]!]!.y.toFixed(3)} m)`);
  const s = (i: number) => profile[i]!;
  return { tip: s(0), sub: s(at[1]!), ls: s(at[2]!), sto: s(at[3]!), li: s(at[4]!), chin: s(chin) };
}

/**
 * Guesses all 18 anchors.
 * @throws Error when the front midline profile, the chin or the mouth slit cannot be found (the head is
 *   not in standard orientation, or has no closed mouth)
 */
export function autoPlace(mesh: WeldedMesh, options: AutoPlaceOptions = {}): AutoPlacement {
  const P = mesh.positions;
  const { min, max } = bounds(P);
  const eyes = options.eyes ?? null;
  const cx = eyes ? (eyes.left[0] + eyes.right[0]) / 2 : (min[0] + max[0]) / 2;
  // Size relative to the template: from the eyes' distance when known, else from the head's height.
  const size = eyes
    ? Math.abs(eyes.left[0] - eyes.right[0]) / (2 * TEMPLATE_EYE_X)
    : (max[1] - min[1]) / 0.272;
  const eyeYKnown = eyes ? (eyes.left[1] + eyes.right[1]) / 2 : null;
  // Everything is found on the skin, the largest connected part (not on hairs, lashes, teeth or eyes);
  // front casts need only its triangles across the face's front.
  const skin = Int32Array.from(components(P.length / 3, mesh.adjacency), (c) => (c === 0 ? -1 : 0));
  const face = trianglesIn(P, mesh.indices, cx - 0.07 * size, cx + 0.07 * size, min[1], max[1], skin);
  const onSkin = { positions: P, follow: skin };
  const snap = (p: readonly number[]): Vec3 => {
    const v = nearestVertex(onSkin, p);
    return [P[3 * v]!, P[3 * v + 1]!, P[3 * v + 2]!];
  };
  const m = midline(mesh, cx, size, eyeYKnown, face, skin);
  const T = ANCHOR_TEMPLATE;
  const scale = eyes ? size : (m.sub.y - m.chin.y) / (T.Nostrils[1] - T.Jaw[1]);
  const eyeY = eyeYKnown ?? m.sub.y - T.Nostrils[1] * scale;

  const zAt = (x: number, y: number) => castFromFront(P, face, x, y)?.point[2] ?? -Infinity;
  // The skin vertex under the ray from the front at (x, y): the hit triangle's corner of the largest
  // barycentric weight (as the heads build's landmarks); with no skin there, the vertex nearest the
  // point in front of the head.
  const front = (x: number, y: number): Vec3 => {
    const hit = castFromFront(P, face, x, y);
    if (!hit) return snap([x, y, max[2]]);
    const b = hit.bary;
    const k = b[0] >= b[1] && b[0] >= b[2] ? 0 : b[1] >= b[2] ? 1 : 2;
    const v = face[3 * hit.triangle + k]!;
    return [P[3 * v]!, P[3 * v + 1]!, P[3 * v + 2]!];
  };
  const normals = vertexNormals(P, mesh.indices);
  const out = {} as Record<FeatureName, Vec3>;
  out.Nostrils = front(cx, m.sub.y);
  out.Jaw = front(cx, m.chin.y);

  for (const side of [1, -1] as const) {
    const L = side > 0 ? 'Left' : 'Right';
    // Lip corner: the lateral end of the mouth slit, traced from the midline.
    const slit = traceSlit(P, face, cx, m.sto.y, side, {
      step: 0.0005 * scale,
      maxWidth: 0.04 * scale,
      window: 0.002 * scale,
      reach: 0.003 * scale,
      minNotch: 0.0003 * scale,
    });
    if (slit.length < 4)
      throw new Error(
        `auto-place: no mouth slit to the ${L.toLowerCase()} of the midline at y=${m.sto.y.toFixed(3)} m`,
      );
    const end = slit[slit.length - 1]!;
    const corner = commissure(P, face, normals, skin, slit, cx, side, scale);
    if (corner < 0)
      throw new Error(
        `auto-place: no lip corner at the ${L.toLowerCase()} end of the mouth slit (x=${end.x.toFixed(3)} m)`,
      );
    out[`LipCorner${L}`] = [P[3 * corner]!, P[3 * corner + 1]!, P[3 * corner + 2]!];
    // Upper and lower lip: halfway to the corner, on the front of each lip, where it comes within
    // 0.5 mm of its front-most point (a lip's front is a plateau; this is its edge nearest the slit).
    const width = Math.abs(end.x - cx);
    const mid = slit.reduce((b, s) =>
      Math.abs(Math.abs(s.x - cx) - width / 2) < Math.abs(Math.abs(b.x - cx) - width / 2) ? s : b,
    );
    const prof = frontProfile(
      P,
      face,
      mid.x,
      mid.y + LIP_REACH * scale,
      mid.y - LIP_REACH * scale,
      0.00025 * scale,
    );
    const upper = lipFront(prof, mid.y, 1, 0.0005 * scale);
    const lower = lipFront(prof, mid.y, -1, 0.0005 * scale);
    if (!upper || !lower) throw new Error(`auto-place: no ${L.toLowerCase()} lips above and below the slit`);
    out[`LipUpper${L}`] = snap([mid.x, upper.y, upper.z]);
    out[`LipLower${L}`] = snap([mid.x, lower.y, lower.z]);

    const eye: Vec3 = eyes
      ? side > 0
        ? eyes.left
        : eyes.right
      : [cx + side * TEMPLATE_EYE_X * scale, eyeY, 0];
    const at = (o: readonly [number, number]) => front(eye[0] + side * o[0] * scale, eye[1] + o[1] * scale);
    if (eyes) {
      out[`Cheek${L}`] = at(EYE_OFFSETS.cheek);
      out[`BrowInner${L}`] = at(EYE_OFFSETS.browInner);
      out[`BrowOuter${L}`] = at(EYE_OFFSETS.browOuter);
    } else
      for (const f of ['Cheek', 'BrowInner', 'BrowOuter'] as const) {
        const t = T[`${f}Left`];
        out[`${f}${L}`] = front(cx + side * t[0] * scale, eyeY + t[1] * scale);
      }
    // Lids: straight in front of the eye (or at the template's lid anchors), the first surface above
    // (below) the eye line within 6 mm of the lid skin 1.1 cm away; then 1 mm more, onto the front of
    // the lid (the margin faces into the opening).
    const lid = (dir: 1 | -1, t: Vec3): Vec3 => {
      const x = eyes ? eye[0] : cx + side * t[0] * scale;
      const y0 = eyes ? eye[1] : eyeY + t[1] * scale;
      const ref = zAt(x, eye[1] + dir * 0.011 * scale) - 0.006 * scale;
      let y = y0;
      while (zAt(x, y) < ref && Math.abs(y - eye[1]) < 0.011 * scale) y += dir * 0.00025 * scale;
      return front(x, y === y0 && !eyes ? y : y + dir * 0.001 * scale);
    };
    out[`LidUpper${L}`] = lid(1, T.LidUpperLeft as Vec3);
    out[`LidLower${L}`] = lid(-1, T.LidLowerLeft as Vec3);
  }
  return { anchors: out, scale, midlineX: cx };
}
