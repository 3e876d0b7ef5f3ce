/**
 * Scale and orientation checks of a head before rigging (Table 1 is in metres; the renderer expects the
 * face to look along +z with +y up). Pure: no three.js, no DOM.
 */
import { bounds } from './mesh.js';

/** Result of {@link checkScale}. */
export interface ScaleCheck {
  /** Height (y extent) in file units as read (m if the file is in metres). */
  readonly height: number;
  readonly ok: boolean;
  /** Factor that makes the head 0.25 m tall. */
  readonly rescale: number;
  readonly message: string;
}

/** Heads should be about 0.2–0.3 m tall (with some neck: up to 0.35 m). */
export function checkScale(positions: ArrayLike<number>): ScaleCheck {
  const { min, max } = bounds(positions);
  const height = max[1] - min[1];
  const ok = height >= 0.18 && height <= 0.35;
  const rescale = height > 0 ? 0.25 / height : 1;
  const unit = height > 100 ? ' (millimetres?)' : height > 10 ? ' (centimetres?)' : '';
  return {
    height,
    ok,
    rescale,
    message: ok
      ? `height ${(height * 100).toFixed(1)} cm: fine (Table 1 is in metres)`
      : `height ${height.toPrecision(3)} units${unit}: a head should be about 0.2–0.3 m tall for Table 1's vectors; rescale by ${rescale.toPrecision(3)}`,
  };
}

/** Result of {@link checkOrientation}. */
export interface OrientationCheck {
  readonly ok: boolean;
  readonly message: string;
}

/**
 * Heuristic: in the standard orientation the front-most point (+z; the nose tip) lies near the middle of
 * the x range, in the middle 70 % of the height, well in front of the centre, and the head is taller
 * than it is deep.
 */
export function checkOrientation(positions: ArrayLike<number>): OrientationCheck {
  const { min, max } = bounds(positions);
  const size = [max[0] - min[0], max[1] - min[1], max[2] - min[2]];
  let tip = 0;
  for (let i = 0; i + 2 < positions.length; i += 3) if (positions[i + 2]! > positions[tip + 2]!) tip = i;
  const tx = (positions[tip]! - min[0]) / (size[0] || 1);
  const ty = (positions[tip + 1]! - min[1]) / (size[1] || 1);
  const problems: string[] = [];
  if (Math.abs(tx - 0.5) > 0.12)
    problems.push('the front-most point is not on the midline (face not along +z?)');
  if (ty < 0.15 || ty > 0.85) problems.push('the front-most point is at the top or bottom (y not up?)');
  if (size[1]! < 0.8 * size[2]!) problems.push('the head is deeper than tall (lying down?)');
  return problems.length === 0
    ? { ok: true, message: 'orientation looks standard: face along +z, +y up' }
    : { ok: false, message: `check the orientation: ${problems.join('; ')}. Use the rotate buttons.` };
}
