/**
 * The resting eye aperture of a head in the set, found instead of hand-tuned: the lid rotation
 * (`LidOpening`, rad at lid weight 1) that puts the lid anchors (scripts/heads/rig.ts) at the same height
 * above and below the eyeball centre as on the bundled head of the same sex, whose openings were tuned on
 * 1 m frontal renders (MRD1 4 mm, MRD2 5.5 mm; scripts/heads/head.ts `eyeOpening`). hm08's lids differ a
 * lot between the macro targets (the old targets close them by up to 3 mm), so without this an old head
 * looks sleepy or sad at rest.
 */
import type { LidOpening } from '../../src/rig/lids.js';
import { buildHeadBase, type HeadBase, type MacroTarget } from './base.js';
import { buildRig, openEyes, type Rig } from './rig.js';
import type { SourceFiles } from './source.js';

/** Lid anchor heights relative to the eyeball centre (m, mean of both eyes): upper > 0, lower < 0. */
export interface LidMargins {
  readonly upper: number;
  readonly lower: number;
}

/** The lid anchors' heights above (upper) and below (lower) the eye centres, averaged over both eyes. */
export function lidMargins(head: HeadBase, rig: Rig): LidMargins {
  const y = (f: string) => rig.anchors.find((a) => a.feature === f)!.position[1];
  const eyeY = (head.eyeCentres.left[1] + head.eyeCentres.right[1]) / 2;
  return {
    upper: (y('LidUpperLeft') + y('LidUpperRight')) / 2 - eyeY,
    lower: (y('LidLowerLeft') + y('LidLowerRight')) / 2 - eyeY,
  };
}

/** The margins of a head built from `targets` with the eyes opened by `opening`. */
export function marginsAt(
  files: SourceFiles,
  targets: readonly MacroTarget[],
  opening: LidOpening,
): LidMargins {
  const head = buildHeadBase(files, targets);
  openEyes(head, opening);
  return lidMargins(head, buildRig(head));
}

/** Largest lid rotation the fit may use (rad): beyond it the lids shear visibly. */
export const MAX_OPENING = 0.4;

/**
 * The opening (rounded to 0.001 rad, within ±{@link MAX_OPENING}) whose lid margins best match `goal`
 * (the lower lid only when it sits below the goal):
 * a secant search per lid (the two lids are independent: disjoint weights), 6 steps at most, stopping
 * within 0.05 mm.
 */
export function fitEyeOpening(
  files: SourceFiles,
  targets: readonly MacroTarget[],
  goal: LidMargins,
): LidOpening {
  const clamp = (a: number) => Math.min(MAX_OPENING, Math.max(-MAX_OPENING, a));
  let a: LidOpening = { upper: 0, lower: 0 };
  let ma = marginsAt(files, targets, a);
  // The lower lid is only raised, never lowered: a lower lid that sits low shows sclera under the iris
  // (read as fear or surprise); one that sits higher than the goal is left as hm08 has it.
  goal = { upper: goal.upper, lower: Math.max(goal.lower, ma.lower) };
  let b: LidOpening = { upper: 0.1, lower: -0.1 };
  let mb = marginsAt(files, targets, b);
  for (let step = 0; step < 6; step++) {
    const next = (k: 'upper' | 'lower') => {
      const da = ma[k] - goal[k],
        db = mb[k] - goal[k];
      if (Math.abs(db) < 5e-5 || db === da) return b[k];
      return clamp(b[k] - (db * (b[k] - a[k])) / (db - da));
    };
    const c: LidOpening = {
      upper: Number(next('upper').toFixed(3)),
      lower: Number(next('lower').toFixed(3)),
    };
    if (c.upper === b.upper && c.lower === b.lower) break;
    a = b;
    ma = mb;
    b = c;
    mb = marginsAt(files, targets, b);
    if (Math.abs(mb.upper - goal.upper) < 5e-5 && Math.abs(mb.lower - goal.lower) < 5e-5) break;
  }
  return b;
}
