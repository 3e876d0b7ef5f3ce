/**
 * Locates the 18 Table 1 anchors on an ARKit avatar's face from its neutral mesh and its ARKit
 * deltas: each anchor is where the shape that acts on it moves the skin most (e.g. the lip corner is
 * where `mouthPressLeft` or `mouthSmileLeft` moves most), or, for the jaw and the nostrils, a point of
 * the front midline profile picked out by `jawOpen` and the lips. The rig editor corrects them.
 * Pure: no three.js, no DOM.
 */
import { FEATURES, FIELD_LENGTH, type FeatureName } from './features.js';

/** An avatar's face for the retargeting: one vertex set, with ARKit deltas on it. */
export interface ArkitFace {
  /** Neutral vertex positions, xyz (m, renderer frame: +z front, +y up, +x the character's left). */
  readonly positions: ArrayLike<number>;
  /** ARKit name → delta per vertex, xyz (m), the same length as `positions`. */
  readonly shapes: ReadonlyMap<string, ArrayLike<number>>;
}

/** One located anchor. */
export interface LocatedAnchor {
  readonly vertex: number;
  /** Neutral position (m). */
  readonly position: readonly [number, number, number];
  /** How it was found: the shape name, or `profile:<shape>` for the midline profile rules. */
  readonly from: string;
}

/** Thrown when an avatar lacks what the anchors are found from; names the missing shapes. */
export class ArkitAnchorError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'ArkitAnchorError';
  }
}

/** Per Left/Right anchor pair: the shapes tried in order (the `Left`/`Right` suffix is added). */
const SIDE_RULES: Readonly<Record<string, readonly string[]>> = {
  LipCorner: ['mouthPress', 'mouthSmile'],
  LipUpper: ['mouthUpperUp'],
  LipLower: ['mouthLowerDown'],
  LidUpper: ['eyeBlink'],
  LidLower: ['eyeLookUp', 'eyeSquint'],
  BrowOuter: ['browOuterUp'],
  BrowInner: ['browInnerUp*', 'browDown'],
};

function magnitude(d: ArrayLike<number>, v: number): number {
  return Math.hypot(d[3 * v]!, d[3 * v + 1]!, d[3 * v + 2]!);
}

/**
 * Locates the 18 anchors.
 * @throws {ArkitAnchorError} naming the shapes an anchor needs when the avatar has none of them
 */
export function locateArkitAnchors(face: ArkitFace): Record<FeatureName, LocatedAnchor> {
  const P = face.positions;
  const n = P.length / 3;
  const at = (v: number, from: string): LocatedAnchor => ({
    vertex: v,
    position: [P[3 * v]!, P[3 * v + 1]!, P[3 * v + 2]!],
    from,
  });
  const shape = (name: string) => face.shapes.get(name);
  /** Vertex moved most by `d` on a side (+1 = +x of cx, −1, 0 = any). */
  const argmax = (d: ArrayLike<number>, side: number, cx: number) => {
    let best = -1,
      bm = 0;
    for (let v = 0; v < n; v++) {
      if (side !== 0 && Math.sign(P[3 * v]! - cx) !== side) continue;
      const m = magnitude(d, v);
      if (m > bm) {
        bm = m;
        best = v;
      }
    }
    return best;
  };
  // The midline: halfway between the two lip corners' smile maxima (or the bounding box centre).
  let cx = 0;
  {
    const l = shape('mouthSmileLeft') ?? shape('mouthPressLeft');
    const r = shape('mouthSmileRight') ?? shape('mouthPressRight');
    if (l && r) {
      const a = argmax(l, 0, 0),
        b = argmax(r, 0, 0);
      if (a >= 0 && b >= 0) cx = (P[3 * a]! + P[3 * b]!) / 2;
    } else {
      let lo = Infinity,
        hi = -Infinity;
      for (let v = 0; v < n; v++) {
        lo = Math.min(lo, P[3 * v]!);
        hi = Math.max(hi, P[3 * v]!);
      }
      cx = (lo + hi) / 2;
    }
  }

  const out = {} as Record<FeatureName, LocatedAnchor>;
  for (const [base, rules] of Object.entries(SIDE_RULES)) {
    for (const [suffix, side] of [
      ['Left', 1],
      ['Right', -1],
    ] as const) {
      const feature = `${base}${suffix}` as FeatureName;
      let found: LocatedAnchor | undefined;
      for (const rule of rules) {
        // `name*`: one shape for both sides (browInnerUp).
        const bothSides = rule === 'browInnerUp*';
        const name = rule.replace('*', '') + (bothSides ? '' : suffix);
        const d = shape(name);
        if (!d) continue;
        const v = argmax(d, side, cx);
        if (v >= 0) {
          found = at(v, name);
          break;
        }
      }
      if (!found)
        throw new ArkitAnchorError(
          `cannot place ${feature}: the avatar has none of ${rules.map((r) => r.replace('*', '') + (r === 'browInnerUp*' ? '' : suffix)).join(', ')}; place it in the rig editor`,
        );
      out[feature] = found;
    }
  }

  const width = Math.abs(out.LipCornerLeft.position[0] - out.LipCornerRight.position[0]);
  const near = 0.08 * width;
  const lipY = (out.LipUpperLeft.position[1] + out.LipUpperRight.position[1]) / 2;

  // Cheeks: the front of the cheek halfway up from the lip corner to the lower lid, out from their
  // mean x by 0.14 mouth widths (the MPEG-4 cheek point); the avatar must have cheekSquint to move it.
  const frontNear = (x: number, y: number, side: number) => {
    let best = -1;
    for (let r = 0.002; best < 0 && r < 0.02; r *= 2)
      for (let v = 0; v < n; v++) {
        if (Math.sign(P[3 * v]! - cx) !== side) continue;
        if (Math.abs(P[3 * v]! - x) > r || Math.abs(P[3 * v + 1]! - y) > r) continue;
        if (best < 0 || P[3 * v + 2]! > P[3 * best + 2]!) best = v;
      }
    return best;
  };
  for (const [suffix, side] of [
    ['Left', 1],
    ['Right', -1],
  ] as const) {
    const name = `cheekSquint${suffix}`;
    if (!shape(name))
      throw new ArkitAnchorError(
        `cannot place Cheek${suffix}: the avatar has no ${name}; place it in the rig editor`,
      );
    const c = out[`LipCorner${suffix}`].position;
    const l = out[`LidLower${suffix}`].position;
    const v = frontNear((c[0] + l[0]) / 2 + side * 0.14 * width, (c[1] + l[1]) / 2, side);
    if (v < 0)
      throw new ArkitAnchorError(
        `cannot place Cheek${suffix}: no skin between the lip corner and the lower lid`,
      );
    out[`Cheek${suffix}`] = at(v, `profile:${name}`);
  }

  // Jaw: the chin, the front-most midline point that jawOpen moves by ≥ 80 % of its largest move,
  // below the lower lip (by a third of the mouth width).
  {
    const d = shape('jawOpen');
    if (!d)
      throw new ArkitAnchorError('cannot place Jaw: the avatar has no jawOpen; place it in the rig editor');
    let peak = 0;
    for (let v = 0; v < n; v++) peak = Math.max(peak, magnitude(d, v));
    const below = (out.LipLowerLeft.position[1] + out.LipLowerRight.position[1]) / 2 - width / 3;
    let best = -1;
    for (let v = 0; v < n; v++) {
      if (Math.abs(P[3 * v]! - cx) > near || magnitude(d, v) < 0.8 * peak || P[3 * v + 1]! > below) continue;
      if (best < 0 || P[3 * v + 2]! > P[3 * best + 2]!) best = v;
    }
    out.Jaw = at(best >= 0 ? best : argmax(d, 0, cx), 'profile:jawOpen');
  }

  // Nostrils: the front of the midline just above the upper lip (0.12–0.18 mouth widths above the
  // upper lip anchors), where mouthUpperUp lifts the philtrum.
  {
    let best = -1;
    for (let v = 0; v < n; v++) {
      const y = P[3 * v + 1]! - lipY;
      if (Math.abs(P[3 * v]! - cx) > near || y < 0.12 * width || y > 0.18 * width) continue;
      if (best < 0 || P[3 * v + 2]! > P[3 * best + 2]!) best = v;
    }
    if (best < 0)
      throw new ArkitAnchorError(
        'cannot place Nostrils: no skin on the midline above the upper lip; place it in the rig editor',
      );
    out.Nostrils = at(best, 'profile:mouthUpperUp');
  }
  return Object.fromEntries(FEATURES.map((f) => [f, out[f]])) as Record<FeatureName, LocatedAnchor>;
}

/**
 * The avatar's own deltas at the anchors: a 54 × shapes row-major matrix, row `3·feature + k` the
 * Table 1 component k (`[z, x, y]`, +y down) of the anchor's displacement (m) at shape weight 1.
 */
export function anchorDeltas(
  face: ArkitFace,
  anchors: Readonly<Record<FeatureName, LocatedAnchor>>,
  shapes: readonly string[],
): Float64Array {
  const n = shapes.length;
  const a = new Float64Array(FIELD_LENGTH * n);
  shapes.forEach((name, k) => {
    const d = face.shapes.get(name);
    if (!d) return;
    FEATURES.forEach((f, i) => {
      const v = anchors[f].vertex;
      a[3 * i * n + k] = d[3 * v + 2]!;
      a[(3 * i + 1) * n + k] = d[3 * v]!;
      a[(3 * i + 2) * n + k] = -d[3 * v + 1]!;
    });
  });
  return a;
}
