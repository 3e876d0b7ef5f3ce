/**
 * Names a head file must carry (the contract between scripts/build-heads.ts and the renderer).
 * Pure data: no three.js here.
 */
import { EXPRESSION_IDS, FEATURES } from '../engine/index.js';

/** Renderer-frame axes of the basis targets, in order. */
export const BASIS_AXES = ['x', 'y', 'z'] as const;

/** The 54 basis target names `<Feature>.<axis>`, feature-major in Table 1 order. */
export const BASIS_TARGETS: readonly string[] = Object.freeze(
  FEATURES.flatMap((f) => BASIS_AXES.map((a) => `${f}.${a}`)),
);

/** The 10 baked expression targets (intensity 1), named by expression id. */
export const EXPRESSION_TARGETS: readonly string[] = Object.freeze([...EXPRESSION_IDS]);

/** Blink targets: influence 1 closes that eye. */
export const BLINK_TARGETS = Object.freeze({ left: 'Blink.Left', right: 'Blink.Right' } as const);

/** Every target a head must have, in the order the glb stores them. */
export const REQUIRED_TARGETS: readonly string[] = Object.freeze([
  ...BASIS_TARGETS,
  ...EXPRESSION_TARGETS,
  BLINK_TARGETS.left,
  BLINK_TARGETS.right,
]);

/** Node names in a head file. */
export const NODE_NAMES = Object.freeze({
  head: 'Head',
  face: 'Face',
  eyeLeft: 'EyeLeft',
  eyeRight: 'EyeRight',
} as const);
