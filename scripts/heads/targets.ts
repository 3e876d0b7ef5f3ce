/**
 * Morph targets of the `Face` mesh: 54 basis targets (`<Feature>.<x|y|z>`, the displacement field of a
 * 1 m move of the anchor along that renderer axis: weight × unit axis), 10 expressions at intensity 1
 * (Σ displacement × basis, with the engine's vectors), and Blink.Left / Blink.Right.
 */
import type { HeadBase, Part } from './base.js';
import type { HairPart } from './hair.js';
import type { Rig } from './rig.js';

/** A named displacement field per primitive: xyz per vertex, metres. */
export type TargetSet = Map<string, { skin: Float32Array; hair: Float32Array; mouth: Float32Array }>;

/** The renderer-frame axes in basis-target order. */
export const AXES = ['x', 'y', 'z'] as const;

/** Engine API the build needs (passed in, so this module does not depend on the engine's location). */
export interface ExpressionSource {
  readonly features: readonly string[];
  readonly ids: readonly string[];
  /** Table 1 vectors [z, x, y] (m) per feature at intensity 1. */
  vectors(id: string): Record<string, readonly [number, number, number]>;
  /** [z, x, y] → renderer [x, y, z]. */
  toRenderer(v: readonly [number, number, number]): readonly [number, number, number];
}

/** Moves hair vertices with the skin under their roots. */
function hairFromSkin(hair: HairPart, skin: Float32Array): Float32Array {
  const n = hair.source.length;
  const out = new Float32Array(3 * n);
  for (let v = 0; v < n; v++) {
    for (let k = 0; k < 3; k++) {
      const s = hair.bindVertices[3 * v + k]!,
        w = hair.bindWeights[3 * v + k]!;
      for (let d = 0; d < 3; d++) out[3 * v + d]! += w * skin[3 * s + d]!;
    }
  }
  return out;
}

/** Mouth primitive order: upper teeth, lower teeth, tongue. */
export function mouthParts(head: HeadBase): readonly Part[] {
  return [head.upperTeeth, head.lowerTeeth, head.tongue];
}

/** Builds the 54 basis targets. */
export function basisTargets(head: HeadBase, rig: Rig, hair: HairPart): TargetSet {
  const set: TargetSet = new Map();
  const nSkin = head.skin.source.length;
  const nUpper = head.upperTeeth.source.length,
    nLower = head.lowerTeeth.source.length,
    nTongue = head.tongue.source.length;
  for (const anchor of rig.anchors) {
    AXES.forEach((axis, d) => {
      const skin = new Float32Array(3 * nSkin);
      for (let v = 0; v < nSkin; v++) skin[3 * v + d] = anchor.skinWeights[v]!;
      const mouth = new Float32Array(3 * (nUpper + nLower + nTongue));
      for (let v = 0; v < nLower; v++) mouth[3 * (nUpper + v) + d] = anchor.lowerTeethWeights[v]!;
      for (let v = 0; v < nTongue; v++) mouth[3 * (nUpper + nLower + v) + d] = anchor.tongueWeights[v]!;
      set.set(`${anchor.feature}.${axis}`, { skin, hair: hairFromSkin(hair, skin), mouth });
    });
  }
  return set;
}

/** Expression targets at intensity 1: Σ_feature Σ_axis displacement × basis. */
export function expressionTargets(basis: TargetSet, source: ExpressionSource): TargetSet {
  const set: TargetSet = new Map();
  for (const id of source.ids) {
    const vectors = source.vectors(id);
    const first = basis.values().next().value!;
    const acc = {
      skin: new Float64Array(first.skin.length),
      hair: new Float64Array(first.hair.length),
      mouth: new Float64Array(first.mouth.length),
    };
    for (const f of source.features) {
      const v = vectors[f];
      if (!v) throw new Error(`expression ${id} has no vector for ${f}`);
      const r = source.toRenderer(v);
      AXES.forEach((axis, d) => {
        const k = r[d]!;
        if (k === 0) return;
        const b = basis.get(`${f}.${axis}`);
        if (!b) throw new Error(`missing basis target ${f}.${axis}`);
        for (const part of ['skin', 'hair', 'mouth'] as const) {
          const dst = acc[part],
            src = b[part];
          for (let i = 0; i < src.length; i++) dst[i]! += k * src[i]!;
        }
      });
    }
    set.set(id, {
      skin: Float32Array.from(acc.skin),
      hair: Float32Array.from(acc.hair),
      mouth: Float32Array.from(acc.mouth),
    });
  }
  return set;
}

/** Blink parameters recorded in the rig JSON. */
export interface BlinkInfo {
  /** Upper and lower lid rotation about the eye's x axis at the lid margin (radians). */
  readonly upperAngle: number;
  readonly lowerAngle: number;
}

/**
 * Blink.Left / Blink.Right: the lid vertices rotate about the horizontal axis through the eyeball
 * centre (upper down, lower up) by angle × lid weight, so the margins meet over the cornea; vertices in
 * front of the eye are pushed out a little so the straight-line morph path never cuts into the cornea.
 */
export function blinkTargets(
  head: HeadBase,
  rig: Rig,
  hair: HairPart,
  info: { left?: BlinkInfo; right?: BlinkInfo } = {},
): { set: TargetSet; info: { left: BlinkInfo; right: BlinkInfo } } {
  const set: TargetSet = new Map();
  const P = head.skin.positions;
  const n = head.skin.source.length;
  const nMouth = mouthParts(head).reduce((s, p) => s + p.source.length, 0);
  const result: { left: BlinkInfo; right: BlinkInfo } = {
    left: { upperAngle: 0, lowerAngle: 0 },
    right: { upperAngle: 0, lowerAngle: 0 },
  };
  for (const side of ['left', 'right'] as const) {
    const c = head.eyeCentres[side];
    const up = rig.lids.upper[side],
      lo = rig.lids.lower[side];
    const elevation = (v: number) => Math.atan2(P[3 * v + 1]! - c[1], P[3 * v + 2]! - c[2]);
    // Margin elevations at the lid anchors (mid-lid margin vertices); the angles are for weight 1.
    const Side = side === 'left' ? 'Left' : 'Right';
    const anchor = (f: string) => rig.anchors.find((a) => a.feature === f)!;
    const upA = anchor(`LidUpper${Side}`),
      loA = anchor(`LidLower${Side}`);
    const gap = elevation(upA.skinVertex) - elevation(loA.skinVertex);
    // The margins meet a fifth of the way down from the upper one, overlapping by 0.03 rad each.
    const given = info[side];
    const upperAngle = given?.upperAngle ?? (0.8 * gap + 0.03) / up[upA.skinVertex]!;
    const lowerAngle = given?.lowerAngle ?? -(0.2 * gap + 0.03) / lo[loA.skinVertex]!;
    result[side] = { upperAngle, lowerAngle };
    const clear = head.corneaRadius + 0.0004;
    const skin = new Float32Array(3 * n);
    for (let v = 0; v < n; v++) {
      const w = up[v]! > 0 ? up[v]! : lo[v]!;
      if (w === 0) continue;
      const angle = (up[v]! > 0 ? upperAngle : lowerAngle) * w;
      const py = P[3 * v + 1]! - c[1],
        pz = P[3 * v + 2]! - c[2];
      const cos = Math.cos(angle),
        sin = Math.sin(angle);
      let ny = py * cos - pz * sin,
        nz = py * sin + pz * cos;
      const r = Math.hypot(P[3 * v]! - c[0], py, pz);
      if (pz > 0 && r > head.eyeRadius) {
        // Keep the chord's midpoint outside the cornea: scale the end point by s ≥ 1.
        const q = Math.min(1, clear / r);
        const s = Math.max(1, -Math.cos(angle) + Math.sqrt(Math.cos(angle) ** 2 - 1 + 4 * q * q));
        ny *= s;
        nz *= s;
        skin[3 * v] = (P[3 * v]! - c[0]) * (s - 1);
      }
      skin[3 * v + 1] = ny - py;
      skin[3 * v + 2] = nz - pz;
    }
    set.set(`Blink.${side === 'left' ? 'Left' : 'Right'}`, {
      skin,
      hair: hairFromSkin(hair, skin),
      mouth: new Float32Array(3 * nMouth),
    });
  }
  return { set, info: result };
}
