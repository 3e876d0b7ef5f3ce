/**
 * Scale and orientation checks of a head before rigging (Table 1 is in metres; the renderer expects the
 * face to look along +z with +y up). Pure: no three.js, no DOM.
 */
import { bodyScale } from './body.js';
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

/**
 * Heads should be about 0.2–0.3 m tall (with some neck: up to 0.35 m). A full standing body (1.0–2.3 m,
 * body.ts) is judged by its unit: a 1.77 m body is in metres already; 177 units is centimetres.
 */
export function checkScale(positions: ArrayLike<number>): ScaleCheck {
  const { min, max } = bounds(positions);
  const height = max[1] - min[1];
  const body = bodyScale(positions);
  if (body) {
    const m = height * body.scale;
    return {
      height,
      ok: body.scale === 1,
      rescale: body.scale,
      message:
        body.scale === 1
          ? `a full body ${m.toFixed(2)} m tall: in metres, fine (its head is the top 0.3 m)`
          : `a full body ${height.toPrecision(3)} units tall (${body.scale === 0.01 ? 'centimetres' : 'millimetres'}?): rescale by ${body.scale} to metres`,
    };
  }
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

/** Mean distance from mirrored sample vertices to their nearest vertex (mirror across axis k's centre). */
function mirrorMisfit(positions: ArrayLike<number>, k: 0 | 2, centre: number): number {
  const n = Math.floor(positions.length / 3);
  const stride = Math.max(1, Math.floor(n / 150));
  let sum = 0,
    count = 0;
  for (let v = 0; v < n; v += stride) {
    const q = [positions[3 * v]!, positions[3 * v + 1]!, positions[3 * v + 2]!];
    q[k] = 2 * centre - q[k]!;
    let best = Infinity;
    for (let u = 0; u < n; u++) {
      const d =
        (positions[3 * u]! - q[0]!) ** 2 +
        (positions[3 * u + 1]! - q[1]!) ** 2 +
        (positions[3 * u + 2]! - q[2]!) ** 2;
      if (d < best) best = d;
    }
    sum += Math.sqrt(best);
    count++;
  }
  return sum / Math.max(1, count);
}

/**
 * Heuristic: in the standard orientation the head is left-right symmetric (mirrored across x it fits
 * itself better than mirrored across z); the front-most point (+z) lies near the middle of the x range
 * and in the middle 70 % of the height; it sticks out at least 15 mm (at a 0.25 m head) from the surface
 * 2–3 cm to its sides, so it is a nose (the bundled male's: 28 mm), not the back of the head (8 mm); and
 * the head is taller than it is deep.
 */
export function checkOrientation(positions: ArrayLike<number>): OrientationCheck {
  const { min, max } = bounds(positions);
  const size = [max[0] - min[0], max[1] - min[1], max[2] - min[2]];
  const s = (size[1] || 1) / 0.25;
  let tip = 0;
  for (let i = 0; i + 2 < positions.length; i += 3) if (positions[i + 2]! > positions[tip + 2]!) tip = i;
  const tx = (positions[tip]! - min[0]) / (size[0] || 1);
  const ty = (positions[tip + 1]! - min[1]) / (size[1] || 1);
  let side = -Infinity;
  for (let i = 0; i + 2 < positions.length; i += 3) {
    const dx = Math.abs(positions[i]! - positions[tip]!),
      dy = Math.abs(positions[i + 1]! - positions[tip + 1]!);
    if (dx >= 0.02 * s && dx <= 0.03 * s && dy < 0.01 * s) side = Math.max(side, positions[i + 2]!);
  }
  const problems: string[] = [];
  const symX = mirrorMisfit(positions, 0, (min[0] + max[0]) / 2),
    symZ = mirrorMisfit(positions, 2, (min[2] + max[2]) / 2);
  if (symZ < 0.7 * symX)
    problems.push('the head is symmetric front to back, not left to right (face along ±x?)');
  if (Math.abs(tx - 0.5) > 0.12)
    problems.push('the front-most point is not on the midline (face not along +z?)');
  if (ty < 0.15 || ty > 0.85) problems.push('the front-most point is at the top or bottom (y not up?)');
  if (positions[tip + 2]! - side < 0.015 * s) problems.push('no nose at the front (face along −z?)');
  if (size[1]! < 0.8 * size[2]!) problems.push('the head is deeper than tall (lying down?)');
  return problems.length === 0
    ? { ok: true, message: 'orientation looks standard: face along +z, +y up' }
    : { ok: false, message: `check the orientation: ${problems.join('; ')}. Use the rotate buttons.` };
}
