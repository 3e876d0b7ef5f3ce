/** The bundled head's rig JSON (schemas/rig.schema.json, the bundled variant). */
import { BASIS_AXES, BLINK_TARGETS } from '../../src/render/names.js';
import type { LidAngles } from '../../src/rig/blink.js';
import { WEIGHT_EPSILON } from '../../src/rig/falloff.js';
import type { LidOpening } from '../../src/rig/lids.js';
import type { RegionSettings } from '../../src/rig/params.js';
import { NECK_CUT_Y, type HeadBase, type MacroTarget } from './base.js';
import type { Anchor, Rig } from './rig.js';
import { FILES_USED, WHEEL } from './source.js';

/** Rounds to `digits` decimals (default 6). */
export const round = (v: readonly number[], digits = 6): number[] => v.map((x) => Number(x.toFixed(digits)));

/** The `pivots` of the glb extras and the rig JSON (m, rounded to µm). */
export function headPivots(head: HeadBase) {
  return {
    origin: 'midpoint between the two eyeball centres',
    neck: round(head.neckPivot),
    eyeLeft: round(head.eyeCentres.left),
    eyeRight: round(head.eyeCentres.right),
  };
}

/**
 * A region as the rig JSON records it: its parameters (radius, side, avoidLids, midlineFade and falloff for
 * geodesic regions only), how many outer-skin vertices it moves and how far from the anchor they reach.
 */
function regionJson(a: Anchor, p: RegionSettings, head: HeadBase, onOuter: (v: number) => boolean) {
  let moved = 0,
    maxDist = 0;
  const P = head.skin.positions;
  a.skinWeights.forEach((w, v) => {
    if (w === 0 || !onOuter(v)) return;
    moved++;
    maxDist = Math.max(
      maxDist,
      Math.hypot(P[3 * v]! - a.position[0], P[3 * v + 1]! - a.position[1], P[3 * v + 2]! - a.position[2]),
    );
  });
  const geodesic = p.kind === undefined || p.kind === 'geodesic';
  return {
    kind: p.kind ?? 'geodesic',
    peak: p.peak,
    ...(geodesic ? { radius: p.radius, side: p.side, avoidLids: p.avoidLids } : {}),
    ...(geodesic && p.midlineFade !== undefined ? { midlineFade: p.midlineFade } : {}),
    ...(geodesic && p.midlineShare ? { midlineShare: true } : {}),
    ...(geodesic && p.lidRamp ? { lidRamp: true } : {}),
    ...(geodesic && p.falloff > 0 ? { falloff: p.falloff } : {}),
    ...(p.smoothRounds ? { smoothRounds: p.smoothRounds } : {}),
    ...(geodesic && p.lidFadeScale !== undefined ? { lidFadeScale: p.lidFadeScale } : {}),
    ...(geodesic && p.lateralStretch ? { lateralStretch: p.lateralStretch } : {}),
    ...(geodesic && p.lidShare !== undefined ? { lidShare: Number(p.lidShare.toFixed(6)) } : {}),
    ...(p.fitMoves?.length ? { fitMoves: p.fitMoves.map((m) => Number(m.toFixed(6))) } : {}),
    ...(p.fitTogether ? { fitTogether: true } : {}),
    skinVertexCount: moved,
    extent: Number(maxDist.toFixed(6)),
  };
}

/** Inputs of {@link rigJson}. */
export interface RigJsonInput {
  readonly name: string;
  readonly description: string;
  readonly macroTargets: readonly MacroTarget[];
  /** The lid rotation that gave the neutral its resting aperture (rad at lid weight 1). */
  readonly eyeOpening: LidOpening;
  readonly head: HeadBase;
  readonly rig: Rig;
  /** Index in the outer skin primitive per skin vertex (the glb's numbering). */
  readonly outerIndex: ReadonlyMap<number, number>;
  readonly expressionIds: readonly string[];
  readonly blink: { readonly left: LidAngles; readonly right: LidAngles };
  readonly targetNames: readonly string[];
}

const angles = (a: LidAngles): LidAngles => ({
  upperAngle: Number(a.upperAngle.toFixed(6)),
  lowerAngle: Number(a.lowerAngle.toFixed(6)),
});

/** Builds the rig JSON object of one bundled head. */
export function rigJson(o: RigJsonInput): object {
  const { head, rig, outerIndex } = o;
  const anchorVertex = (v: number) => {
    const k = outerIndex.get(v);
    if (k === undefined) throw new Error(`${o.name}: anchor vertex ${v} is not on the outer skin`);
    return k;
  };
  return {
    $schema: '../../schemas/rig.schema.json',
    head: o.name,
    description: o.description,
    units: 'm',
    frame:
      "renderer: head looking along +z, +y up, +x the character's left; origin midway between the eyeball centres",
    glb: `${o.name}.glb`,
    pivots: headPivots(head),
    eyeRadius: Number(head.eyeRadius.toFixed(6)),
    corneaRadius: Number(head.corneaRadius.toFixed(6)),
    neckCutY: NECK_CUT_Y,
    eyeOpening: { upper: o.eyeOpening.upper, lower: o.eyeOpening.lower },
    source: {
      wheel: WHEEL.name,
      version: WHEEL.version,
      sha256: WHEEL.sha256,
      licence: 'CC0-1.0',
      // The build reads FILES_USED for every head; a head of the set also reads its own macro targets.
      files: [
        ...FILES_USED,
        ...o.macroTargets.map((t) => t.file).filter((f) => !(FILES_USED as readonly string[]).includes(f)),
      ],
      macroTargets: o.macroTargets.map((t) => ({ file: t.file, weight: t.weight })),
    },
    method:
      'Geodesic falloff regions (weight = peak·(1−(d/R)²)², d = distance along the skin) confined to the upper or lower face by the CC0 jaw-hierarchy skin weights; eyelids from the CC0 orbicularis03/04 weights made disjoint; jaw from the CC0 jaw-hierarchy weights. See docs/heads.md.',
    weightEpsilon: WEIGHT_EPSILON,
    anchors: rig.anchors.map((a) => ({
      feature: a.feature,
      position: round(a.position),
      skinVertex: anchorVertex(a.skinVertex),
      hm08Vertex: a.hm08Vertex,
      region: regionJson(a, a.params, head, (v) => outerIndex.has(v)),
      targets: BASIS_AXES.map((x) => `${a.feature}.${x}`),
    })),
    expressions: [...o.expressionIds],
    blink: {
      targets: [BLINK_TARGETS.left, BLINK_TARGETS.right],
      left: angles(o.blink.left),
      right: angles(o.blink.right),
    },
    targetNames: [...o.targetNames],
  };
}
