/**
 * The 52 ARKit blendshape names and the per-frame half of the ARKit retargeting: a fitted linear map
 * (src/engine/retarget.ts solves it once per avatar) turns the engine's 54 feature displacements into
 * ARKit weights with one small matrix–vector product. Pure data and maths: no three.js here.
 */
import { FIELD_LENGTH, type FeatureField } from './features.js';

/** Apple ARKit's 52 face blendshape names (`ARFaceAnchor.BlendShapeLocation`), in Apple's grouping. */
export const ARKIT_SHAPES: readonly string[] = Object.freeze([
  'eyeBlinkLeft',
  'eyeLookDownLeft',
  'eyeLookInLeft',
  'eyeLookOutLeft',
  'eyeLookUpLeft',
  'eyeSquintLeft',
  'eyeWideLeft',
  'eyeBlinkRight',
  'eyeLookDownRight',
  'eyeLookInRight',
  'eyeLookOutRight',
  'eyeLookUpRight',
  'eyeSquintRight',
  'eyeWideRight',
  'jawForward',
  'jawLeft',
  'jawRight',
  'jawOpen',
  'mouthClose',
  'mouthFunnel',
  'mouthPucker',
  'mouthLeft',
  'mouthRight',
  'mouthSmileLeft',
  'mouthSmileRight',
  'mouthFrownLeft',
  'mouthFrownRight',
  'mouthDimpleLeft',
  'mouthDimpleRight',
  'mouthStretchLeft',
  'mouthStretchRight',
  'mouthRollLower',
  'mouthRollUpper',
  'mouthShrugLower',
  'mouthShrugUpper',
  'mouthPressLeft',
  'mouthPressRight',
  'mouthLowerDownLeft',
  'mouthLowerDownRight',
  'mouthUpperUpLeft',
  'mouthUpperUpRight',
  'browDownLeft',
  'browDownRight',
  'browInnerUp',
  'browOuterUpLeft',
  'browOuterUpRight',
  'cheekPuff',
  'cheekSquintLeft',
  'cheekSquintRight',
  'noseSneerLeft',
  'noseSneerRight',
  'tongueOut',
]);

/**
 * Shapes the retargeting never drives: the eyes' gaze and the blink belong to the idle layer
 * (`applyIdle`); no Table 1 feature is the tongue; `mouthClose` is a corrective that only makes sense
 * on top of `jawOpen` (alone it would close the lips the jaw opened); `cheekPuff` is air in the
 * cheeks, part of no emotional expression.
 */
export const ARKIT_IDLE_SHAPES: readonly string[] = Object.freeze([
  'eyeBlinkLeft',
  'eyeBlinkRight',
  'eyeLookDownLeft',
  'eyeLookInLeft',
  'eyeLookOutLeft',
  'eyeLookUpLeft',
  'eyeLookDownRight',
  'eyeLookInRight',
  'eyeLookOutRight',
  'eyeLookUpRight',
  'tongueOut',
  'mouthClose',
  'cheekPuff',
]);

const ARKIT_LOWER = new Map(ARKIT_SHAPES.map((n) => [n.toLowerCase(), n]));

/**
 * The ARKit name a morph target name stands for, or undefined. Accepts the exporters' usual
 * spellings: exact, any case, and with a prefix such as `blendShape1.` or `ARKit_`
 * (e.g. `blendShape1.mouthSmileLeft`, `MouthSmileLeft`).
 */
export function arkitName(targetName: string): string | undefined {
  const bare = targetName.replace(/^.*[.:|]/, '').replace(/^arkit_/i, '');
  return ARKIT_LOWER.get(bare.toLowerCase());
}

/** A fitted map from the 54 feature displacements to ARKit weights (see src/engine/retarget.ts). */
export interface ArkitMap {
  /** The shapes the map drives, in row order. */
  readonly shapes: readonly string[];
  /** `shapes.length` × 54, row-major: weight per metre of each feature component (Table 1 frame). */
  readonly matrix: Float64Array;
}

/**
 * Per frame: `out[k] = clamp(Σⱼ matrix[k][j] · field[j], 0, 1)` for each shape k. No allocation.
 * @param out one weight per `map.shapes` entry (written)
 */
export function applyArkitMap(
  map: ArkitMap,
  field: FeatureField | ArrayLike<number>,
  out: Float64Array | number[],
): void {
  const m = map.matrix;
  const n = map.shapes.length;
  for (let k = 0; k < n; k++) {
    let s = 0;
    const row = k * FIELD_LENGTH;
    for (let j = 0; j < FIELD_LENGTH; j++) s += m[row + j]! * (field[j] ?? 0);
    out[k] = s < 0 ? 0 : s > 1 ? 1 : s;
  }
}

/** The `format` of a map file written by `npm run retarget` (src/rig/arkit-fit.ts `arkitMapJson`). */
export const ARKIT_MAP_FORMAT = 'emoface-arkit-map/1';

/**
 * Reads a map file (or the `extras.emoface.arkitMap` of an avatar).
 * @throws Error naming the first bad field and what is allowed
 */
export function parseArkitMap(json: unknown): ArkitMap {
  const o = json as { format?: unknown; shapes?: unknown; matrix?: unknown };
  if (typeof json !== 'object' || json === null || o.format !== ARKIT_MAP_FORMAT)
    throw new Error(`ARKit map: format must be "${ARKIT_MAP_FORMAT}", got ${JSON.stringify(o?.format)}`);
  if (!Array.isArray(o.shapes) || !o.shapes.every((s) => typeof s === 'string' && arkitName(s) === s))
    throw new Error('ARKit map: shapes must be an array of ARKit shape names (e.g. "mouthSmileLeft")');
  const shapes = o.shapes as string[];
  if (!Array.isArray(o.matrix) || o.matrix.length !== shapes.length)
    throw new Error(`ARKit map: matrix must have one row per shape (${shapes.length})`);
  const matrix = new Float64Array(shapes.length * FIELD_LENGTH);
  (o.matrix as unknown[]).forEach((row, k) => {
    if (
      !Array.isArray(row) ||
      row.length !== FIELD_LENGTH ||
      !row.every((x) => typeof x === 'number' && Number.isFinite(x))
    )
      throw new Error(`ARKit map: matrix row ${k} (${shapes[k]}) must be ${FIELD_LENGTH} finite numbers`);
    matrix.set(row as number[], k * FIELD_LENGTH);
  });
  return { shapes, matrix };
}
