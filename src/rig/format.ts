/**
 * The rig editor's rig JSON (schemas/rig.schema.json, the editor variant) and reading either it or a bundled head's
 * rig (schemas/rig.schema.json) back into anchors and regions. Pure: no three.js, no DOM.
 */
import { EXPRESSION_IDS, FEATURES, isFeatureName, type FeatureName } from '../engine/index.js';
import type { RigEditor } from '../generated/schema-types.js';
import type { Affine } from './affine.js';
import { DEFAULT_REGIONS, asGeodesic, type RegionSettings, type RegionSide } from './params.js';
import { BASIS_AXES, BLINK_TARGETS, REQUIRED_TARGETS } from '../render/names.js';
import type { LidAngles } from './blink.js';
import { WEIGHT_EPSILON } from './falloff.js';
import type { AnchorPositions, Vec3 } from './weights.js';

/** `format` of an editor rig file. */
export const RIG_EDITOR_FORMAT = 'emoface-rig-editor/1';

/** An editor rig file (all positions in the exported head frame, m): the generated type of the schema's editor variant. */
export type EditorRigJson = RigEditor;

const r6 = (x: number) => Math.round(x * 1e6) / 1e6;
const v6 = (p: Vec3): [number, number, number] => [r6(p[0]), r6(p[1]), r6(p[2])];

/** Builds the editor rig JSON. Anchors and pivots are given in the head frame. */
export function editorRigJson(o: {
  head: string;
  glb: string;
  sourceTransform: Affine;
  anchors: AnchorPositions;
  regions: Readonly<Record<FeatureName, RegionSettings>>;
  fromFile: ReadonlySet<FeatureName>;
  pivots: { neck: Vec3; eyeLeft: Vec3; eyeRight: Vec3 };
  eyeRadius: number;
  lidAngles: { left: LidAngles; right: LidAngles };
}): EditorRigJson {
  const ang = (a: LidAngles): LidAngles => ({ upperAngle: r6(a.upperAngle), lowerAngle: r6(a.lowerAngle) });
  return {
    $schema: 'https://emoface.dev/schemas/rig.schema.json',
    format: RIG_EDITOR_FORMAT,
    head: o.head,
    units: 'm',
    frame:
      'renderer: head looking along +z, +y up, +x the character\u2019s left; origin midway between the eye pivots',
    glb: o.glb,
    sourceTransform: o.sourceTransform.map((x) => Math.round(x * 1e9) / 1e9),
    pivots: { neck: v6(o.pivots.neck), eyeLeft: v6(o.pivots.eyeLeft), eyeRight: v6(o.pivots.eyeRight) },
    eyeRadius: r6(o.eyeRadius),
    weightEpsilon: WEIGHT_EPSILON,
    anchors: FEATURES.map((f) => ({
      feature: f,
      position: v6(o.anchors[f]),
      region: asGeodesic(o.regions[f]),
      weights: o.fromFile.has(f) ? 'file' : 'geodesic',
      targets: [`${f}.${BASIS_AXES[0]}`, `${f}.${BASIS_AXES[1]}`, `${f}.${BASIS_AXES[2]}`],
    })),
    expressions: [...EXPRESSION_IDS],
    blink: {
      targets: [BLINK_TARGETS.left, BLINK_TARGETS.right],
      left: ang(o.lidAngles.left),
      right: ang(o.lidAngles.right),
    },
    targetNames: [...REQUIRED_TARGETS],
  };
}

/** A region's smoothing settings as the rig JSON records them (absent: none, full lid fade). */
function smoothing(
  r: Record<string, unknown>,
  i: number,
): Pick<RegionSettings, 'smoothRounds' | 'lidFadeScale'> {
  const rounds = r['smoothRounds'];
  const scale = r['lidFadeScale'];
  if (rounds !== undefined && !(Number.isInteger(rounds) && (rounds as number) >= 0))
    throw new RigFormatError(
      `rig JSON: anchors[${i}].region.smoothRounds = ${JSON.stringify(rounds)}, expected an integer ≥ 0`,
    );
  if (scale !== undefined && !(typeof scale === 'number' && scale > 0 && scale <= 1))
    throw new RigFormatError(
      `rig JSON: anchors[${i}].region.lidFadeScale = ${JSON.stringify(scale)}, expected 0 < x ≤ 1`,
    );
  return {
    ...(typeof rounds === 'number' && rounds > 0 ? { smoothRounds: rounds } : {}),
    ...(typeof scale === 'number' ? { lidFadeScale: scale } : {}),
  };
}

/** A region's `lateralStretch` as the rig JSON records it (absent: 0). */
function stretch(r: Record<string, unknown>, i: number): Pick<RegionSettings, 'lateralStretch'> {
  const k = r['lateralStretch'];
  if (k !== undefined && !(typeof k === 'number' && k >= 0 && k <= 4))
    throw new RigFormatError(
      `rig JSON: anchors[${i}].region.lateralStretch = ${JSON.stringify(k)}, expected 0 ≤ x ≤ 4`,
    );
  return typeof k === 'number' && k > 0 ? { lateralStretch: k } : {};
}

/** A region's column ramp and design moves (cheek.ts) as the rig JSON records them (absent: none). */
function fitting(
  r: Record<string, unknown>,
  i: number,
): Pick<RegionSettings, 'lidShare' | 'fitMoves' | 'fitTogether'> {
  const share = r['lidShare'];
  const together = r['fitTogether'];
  if (together !== undefined && typeof together !== 'boolean')
    throw new RigFormatError(
      `rig JSON: anchors[${i}].region.fitTogether = ${JSON.stringify(together)}, expected true or false`,
    );
  const moves = r['fitMoves'];
  if (share !== undefined && !(typeof share === 'number' && share >= 0 && share < 1))
    throw new RigFormatError(
      `rig JSON: anchors[${i}].region.lidShare = ${JSON.stringify(share)}, expected 0 ≤ x < 1`,
    );
  if (
    moves !== undefined &&
    !(
      Array.isArray(moves) &&
      moves.length <= 8 &&
      moves.every((m) => typeof m === 'number' && Number.isFinite(m) && Math.abs(m) <= 1)
    )
  )
    throw new RigFormatError(
      `rig JSON: anchors[${i}].region.fitMoves = ${JSON.stringify(moves)}, expected up to 8 moves in metres, −1…1`,
    );
  return {
    ...(typeof share === 'number' ? { lidShare: share } : {}),
    ...(Array.isArray(moves) && moves.length ? { fitMoves: moves as number[] } : {}),
    ...(together === true ? { fitTogether: true } : {}),
  };
}

/** A rig read back for editing. */
export interface ImportedRig {
  readonly anchors: AnchorPositions;
  readonly regions: Record<FeatureName, RegionSettings>;
  /** Features whose weights should stay the glb's. */
  readonly fromFile: ReadonlySet<FeatureName>;
  /** The editor file's sourceTransform, or null (bundled rigs are already in the head frame). */
  readonly sourceTransform: Affine | null;
  readonly kind: 'editor' | 'bundled';
}

/** Thrown for a rig JSON that cannot be read; the message names the field. */
export class RigFormatError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'RigFormatError';
  }
}

/** A region's `midlineShare` and `lidRamp`: booleans, kept only when true. */
function share(r: Record<string, unknown>, i: number): Pick<RegionSettings, 'midlineShare' | 'lidRamp'> {
  for (const k of ['midlineShare', 'lidRamp']) {
    const x = r[k];
    if (x !== undefined && typeof x !== 'boolean')
      throw new RigFormatError(
        `rig JSON: anchors[${i}].region.${k} = ${JSON.stringify(x)}, expected true or false`,
      );
  }
  return {
    ...(r['midlineShare'] === true ? { midlineShare: true } : {}),
    ...(r['lidRamp'] === true ? { lidRamp: true } : {}),
  };
}

const isVec3 = (v: unknown): v is [number, number, number] =>
  Array.isArray(v) && v.length === 3 && v.every((x) => typeof x === 'number' && Number.isFinite(x));

const SIDES: readonly RegionSide[] = ['upper', 'lower', 'both'];

/**
 * Reads an editor rig JSON or a bundled head's rig JSON.
 * @throws {RigFormatError} naming the bad field and what is allowed
 */
export function importRig(json: unknown): ImportedRig {
  if (typeof json !== 'object' || json === null) throw new RigFormatError('rig JSON: expected an object');
  const o = json as Record<string, unknown>;
  const editor = o['format'] === RIG_EDITOR_FORMAT;
  if (!editor && o['format'] !== undefined)
    throw new RigFormatError(`rig JSON: format ${JSON.stringify(o['format'])} is not ${RIG_EDITOR_FORMAT}`);
  const list = o['anchors'];
  if (!Array.isArray(list)) throw new RigFormatError('rig JSON: "anchors" must be an array of 18 anchors');
  const anchors = {} as Record<FeatureName, Vec3>;
  const regions = { ...DEFAULT_REGIONS } as Record<FeatureName, RegionSettings>;
  const fromFile = new Set<FeatureName>();
  list.forEach((a: unknown, i) => {
    const e = a as Record<string, unknown>;
    const f = e['feature'];
    if (typeof f !== 'string' || !isFeatureName(f))
      throw new RigFormatError(
        `rig JSON: anchors[${i}].feature ${JSON.stringify(f)} is not one of ${FEATURES.join(', ')}`,
      );
    if (!isVec3(e['position']))
      throw new RigFormatError(`rig JSON: anchors[${i}].position must be [x, y, z] in metres`);
    anchors[f] = e['position'];
    const r = (e['region'] ?? {}) as Record<string, unknown>;
    if (editor) {
      const num = (k: string, lo: number, hi: number) => {
        const x = r[k];
        if (typeof x !== 'number' || !(x >= lo && x <= hi))
          throw new RigFormatError(
            `rig JSON: anchors[${i}].region.${k} = ${JSON.stringify(x)}, expected ${lo}…${hi}`,
          );
        return x;
      };
      const side = r['side'] as RegionSide;
      if (!SIDES.includes(side))
        throw new RigFormatError(`rig JSON: anchors[${i}].region.side must be one of ${SIDES.join(', ')}`);
      const fade = r['midlineFade'];
      regions[f] = {
        radius: num('radius', 1e-4, 1),
        peak: num('peak', 0, 1),
        falloff: num('falloff', 0, 0.95),
        side,
        avoidLids: r['avoidLids'] === true,
        ...(fade !== undefined ? { midlineFade: num('midlineFade', 1e-6, 1) } : {}),
        ...share(r, i),
        ...smoothing(r, i),
        ...stretch(r, i),
        ...fitting(r, i),
      };
      if (e['weights'] === 'file') fromFile.add(f);
    } else {
      // Bundled rig: geodesic regions carry their parameters; bone-derived ones stay the glb's.
      if (r['kind'] === 'geodesic' && typeof r['radius'] === 'number' && typeof r['peak'] === 'number')
        regions[f] = {
          radius: r['radius'],
          peak: r['peak'],
          falloff: typeof r['falloff'] === 'number' ? r['falloff'] : 0,
          side: SIDES.includes(r['side'] as RegionSide) ? (r['side'] as RegionSide) : 'both',
          avoidLids: r['avoidLids'] === true,
          ...(typeof r['midlineFade'] === 'number' ? { midlineFade: r['midlineFade'] } : {}),
          ...share(r, i),
          ...smoothing(r, i),
          ...stretch(r, i),
          ...fitting(r, i),
        };
      fromFile.add(f);
    }
  });
  const missing = FEATURES.filter((f) => !anchors[f]);
  if (missing.length) throw new RigFormatError(`rig JSON: no anchor for ${missing.join(', ')}`);
  let sourceTransform: Affine | null = null;
  if (editor) {
    const t = o['sourceTransform'];
    if (!Array.isArray(t) || t.length !== 12 || !t.every((x) => typeof x === 'number' && Number.isFinite(x)))
      throw new RigFormatError('rig JSON: sourceTransform must be 12 numbers (row-major 3 × 4 affine)');
    sourceTransform = t as number[];
  }
  return { anchors, regions, fromFile, sourceTransform, kind: editor ? 'editor' : 'bundled' };
}
