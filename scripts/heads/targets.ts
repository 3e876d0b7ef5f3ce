/**
 * Morph targets of the `Face` mesh: 54 basis targets (`<Feature>.<x|y|z>`, the displacement field of a
 * 1 m move of the anchor along that renderer axis: weight × unit axis), 10 expressions at intensity 1
 * (Σ displacement × basis, with the engine's vectors), and Blink.Left / Blink.Right.
 */
import { EXPRESSION_IDS, FEATURES, expressionVectors, toRendererFrame } from '../../src/engine/index.js';
import { BASIS_AXES, BLINK_TARGETS } from '../../src/render/names.js';
import { blinkAngles, blinkDeltas, type LidAngles } from '../../src/rig/blink.js';
import { addCouplings, type Axis } from '../../src/rig/response.js';
import { combineTargets } from '../../src/rig/targets.js';
import type { HeadBase, Part } from './base.js';
import type { HairPart } from './hair.js';
import type { Rig } from './rig.js';

/** A named displacement field per primitive: xyz per vertex, metres. */
export type TargetSet = Map<string, { skin: Float32Array; hair: Float32Array; mouth: Float32Array }>;

/** Engine API the build needs (passed in, so tests can hand in other expressions). */
export interface ExpressionSource {
  readonly features: readonly string[];
  readonly ids: readonly string[];
  /** Table 1 vectors [z, x, y] (m) per feature at intensity 1. */
  vectors(id: string): Record<string, readonly [number, number, number]>;
  /** [z, x, y] → renderer [x, y, z]. */
  toRenderer(v: readonly [number, number, number]): readonly [number, number, number];
}

/** The engine's features, expression ids and Table 1 vectors at intensity 1: what `npm run heads` bakes. */
export const ENGINE_EXPRESSIONS: ExpressionSource = {
  features: FEATURES,
  ids: EXPRESSION_IDS,
  vectors: (id) => expressionVectors(id, 1),
  toRenderer: (v) => toRendererFrame(v),
};

/** Moves hair vertices (or their normals) with the skin under their roots: the barycentric blend of the skin values. */
export function hairFromSkin(hair: HairPart, skin: Float32Array): Float32Array {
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
    BASIS_AXES.forEach((axis, d) => {
      const skin = new Float32Array(3 * nSkin);
      for (let v = 0; v < nSkin; v++) skin[3 * v + d] = anchor.skinWeights[v]!;
      addCouplings(skin, anchor.couplings, d as Axis);
      const mouth = new Float32Array(3 * (nUpper + nLower + nTongue));
      for (let v = 0; v < nLower; v++) mouth[3 * (nUpper + v) + d] = anchor.lowerTeethWeights[v]!;
      for (let v = 0; v < nTongue; v++) mouth[3 * (nUpper + nLower + v) + d] = anchor.tongueWeights[v]!;
      set.set(`${anchor.feature}.${axis}`, { skin, hair: hairFromSkin(hair, skin), mouth });
    });
  }
  return set;
}

/** Expression targets at intensity 1: Σ_feature Σ_axis displacement × basis (src/rig `combineTargets`). */
export function expressionTargets(basis: TargetSet, source: ExpressionSource): TargetSet {
  const set: TargetSet = new Map();
  const names = source.features.flatMap((f) => BASIS_AXES.map((axis) => `${f}.${axis}`));
  const parts = (['skin', 'hair', 'mouth'] as const).map((part) =>
    names.map((name) => {
      const b = basis.get(name);
      if (!b) throw new Error(`missing basis target ${name}`);
      return b[part];
    }),
  );
  for (const id of source.ids) {
    const vectors = source.vectors(id);
    const coefficients = source.features.flatMap((f) => {
      const v = vectors[f];
      if (!v) throw new Error(`expression ${id} has no vector for ${f}`);
      return [...source.toRenderer(v)];
    });
    const [skin, hair, mouth] = parts.map((b) => combineTargets(b, coefficients)) as [
      Float32Array,
      Float32Array,
      Float32Array,
    ];
    set.set(id, { skin, hair, mouth });
  }
  return set;
}

/**
 * Blink.Left / Blink.Right (src/rig/blink.ts): the lid vertices rotate about the horizontal axis through
 * the eyeball centre, the angles bringing the lid anchors' margins together (divided by the lid weight at
 * each anchor), unless `info` gives them.
 */
export function blinkTargets(
  head: HeadBase,
  rig: Rig,
  hair: HairPart,
  info: { left?: LidAngles; right?: LidAngles } = {},
): { set: TargetSet; info: { left: LidAngles; right: LidAngles } } {
  const set: TargetSet = new Map();
  const P = head.skin.positions;
  const nMouth = mouthParts(head).reduce((s, p) => s + p.source.length, 0);
  const result = {} as { left: LidAngles; right: LidAngles };
  for (const side of ['left', 'right'] as const) {
    const centre = head.eyeCentres[side];
    const up = rig.lids.upper[side],
      lo = rig.lids.lower[side];
    const Side = side === 'left' ? 'Left' : 'Right';
    const anchor = (f: string) => rig.anchors.find((a) => a.feature === f)!;
    const upA = anchor(`LidUpper${Side}`),
      loA = anchor(`LidLower${Side}`);
    const angles =
      info[side] ??
      blinkAngles(upA.position, loA.position, centre, {
        upper: up[upA.skinVertex]!,
        lower: lo[loA.skinVertex]!,
      });
    result[side] = angles;
    const eye = { centre, radius: head.eyeRadius, corneaRadius: head.corneaRadius };
    const skin = blinkDeltas(P, up, lo, eye, angles);
    set.set(BLINK_TARGETS[side], {
      skin,
      hair: hairFromSkin(hair, skin),
      mouth: new Float32Array(3 * nMouth),
    });
  }
  return { set, info: result };
}
