/**
 * Writing engine output into a {@link HeadRig}: feature displacements → basis influences, idle → blink,
 * gaze and head pose. Hot path: no allocation.
 */
import { blend, type FeatureField } from '../engine/index.js';
import { applyArkitMap } from './arkit.js';
import { poseArkitHead, turnBone, type ArkitBinding } from './arkit-head.js';
import type { HeadRig } from './head.js';
import type { SculptedBinding } from './sculpted.js';

/** Sculpted deformation: the map's weights written into the sculpted shapes' influences. */
function writeSculpted(s: SculptedBinding, inf: number[], field: FeatureField | ArrayLike<number>): void {
  applyArkitMap(s.map, field, s.weights);
  for (let k = 0; k < s.weights.length; k++) inf[s.index[k]!] = s.weights[k]!;
}

/** ARKit avatars: the map's weights written into every mesh that has the shape. */
function writeArkit(a: ArkitBinding, field: FeatureField | ArrayLike<number>): void {
  applyArkitMap(a.map, field, a.weights);
  for (const m of a.meshes)
    for (let k = 0; k < a.weights.length; k++) {
      const i = m.index[k]!;
      if (i >= 0) m.influences[i] = a.weights[k]!;
    }
}

/**
 * Writes the 54 basis influences from a field of feature displacements.
 *
 * `field` is the engine's packed {@link FeatureField}: 18 features × `[z, x, y]` in Table 1's frame
 * (metres; +z front, +x the character's left, +y down). Each is converted as `toRendererFrame` does,
 * `(x, −y, z)`, inlined here so nothing is allocated; the basis targets are 1 m moves, so the influence
 * is the displacement in metres. The same field sets the skin's expression wrinkles (`head.skin`).
 */
export function applyFeatureDisplacements(head: HeadRig, field: FeatureField | ArrayLike<number>): void {
  if (head.arkit) {
    writeArkit(head.arkit, field);
    return;
  }
  const inf = head.influences;
  if (head.sculpted) {
    writeSculpted(head.sculpted, inf, field);
    head.skin?.update(field);
    return;
  }
  const idx = head.basisIndex;
  for (let f = 0; f < 18; f++) {
    const z = field[3 * f] ?? 0,
      x = field[3 * f + 1] ?? 0,
      y = field[3 * f + 2] ?? 0;
    inf[idx[3 * f]!] = x;
    inf[idx[3 * f + 1]!] = -y;
    inf[idx[3 * f + 2]!] = z;
  }
  head.skin?.update(field);
}

/**
 * Sets the baked expression targets (intensity-1 shapes) directly, e.g. `{ joy: 2.4 }`.
 * An alternative to {@link applyFeatureDisplacements} for simple viewers; do not use both at once
 * (they add up). Ids not given are set to 0.
 * @throws Error naming an unknown expression id
 */
export function applyExpressionWeights(head: HeadRig, weights: Readonly<Record<string, number>>): void {
  if (head.arkit) {
    // An ARKit avatar has no baked expression targets: the same weights through the blender and the map.
    writeArkit(head.arkit, blend(weights));
    return;
  }
  for (const [, i] of head.expressionIndex) head.influences[i] = 0;
  if (head.sculpted) {
    // The sculpted path has no baked expressions: the same weights through the blender and the map.
    writeSculpted(head.sculpted, head.influences, blend(weights));
    return;
  }
  for (const id in weights) {
    const i = head.expressionIndex.get(id);
    if (i === undefined)
      throw new Error(`unknown expression "${id}"; known: ${[...head.expressionIndex.keys()].join(', ')}`);
    head.influences[i] = weights[id]!;
  }
}

const NO_FIELD: readonly number[] = [];

/** Idle state as plain numbers (radians, renderer frame), matching the engine's `IdleState`. */
export interface IdleInput {
  /** Eyelid closure, 0 open … 1 closed (both eyes). */
  readonly blink: number;
  /** Eye rotation about +y; > 0 looks to the character's left. */
  readonly eyeYaw: number;
  /** Eye rotation about +x; > 0 looks down. */
  readonly eyePitch: number;
  /** Head rotation about +y at the neck pivot; > 0 turns to the character's left. */
  readonly headYaw: number;
  /** Head rotation about +z; > 0 tilts the top of the head to the character's right. */
  readonly headRoll: number;
  /** Head rotation about +x; > 0 nods down. */
  readonly headPitch: number;
}

/** Applies blink (clamped to 0…1), gaze (both eyes) and head pose (Euler order YXZ: yaw, then pitch, then roll). */
export function applyIdle(head: HeadRig, idle: IdleInput): void {
  const b = Math.min(1, Math.max(0, idle.blink));
  if (head.arkit) {
    for (const m of head.arkit.meshes) {
      if (m.blink.left >= 0) m.influences[m.blink.left] = b;
      if (m.blink.right >= 0) m.influences[m.blink.right] = b;
    }
    turnBone(head.arkit.eyeBones.left, idle.eyePitch, idle.eyeYaw, 0);
    turnBone(head.arkit.eyeBones.right, idle.eyePitch, idle.eyeYaw, 0);
    if (head.arkit.poseBones.length > 0)
      poseArkitHead(head.arkit, idle.headPitch, idle.headYaw, idle.headRoll);
    else head.root.rotation.set(idle.headPitch, idle.headYaw, idle.headRoll, 'YXZ');
    return;
  }
  head.influences[head.blinkIndex.left] = b;
  head.influences[head.blinkIndex.right] = b;
  head.eyes.left.rotation.set(idle.eyePitch, idle.eyeYaw, 0, 'YXZ');
  head.eyes.right.rotation.set(idle.eyePitch, idle.eyeYaw, 0, 'YXZ');
  head.root.rotation.set(idle.headPitch, idle.headYaw, idle.headRoll, 'YXZ');
}

/** Sets every influence and wrinkle to 0 and the eyes and head to rest. */
export function resetHead(head: HeadRig): void {
  if (head.arkit) {
    for (const m of head.arkit.meshes) m.influences.fill(0);
    turnBone(head.arkit.eyeBones.left, 0, 0, 0);
    turnBone(head.arkit.eyeBones.right, 0, 0, 0);
    poseArkitHead(head.arkit, 0, 0, 0);
    head.root.rotation.set(0, 0, 0);
    return;
  }
  head.influences.fill(0);
  head.skin?.update(NO_FIELD);
  head.eyes.left.rotation.set(0, 0, 0);
  head.eyes.right.rotation.set(0, 0, 0);
  head.root.rotation.set(0, 0, 0);
}
