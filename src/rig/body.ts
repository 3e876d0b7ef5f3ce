/**
 * Full-body avatars in the rig library: telling a standing body from a head by its height, and the
 * head part of a body (its top), which the head-sized checks and auto-placement work on. Pure: no
 * three.js, no DOM.
 */
import { bounds } from './mesh.js';

/** A standing person is 1.0–2.3 m tall (children to tall adults), in metres. */
export const BODY_HEIGHT: readonly [number, number] = [1.0, 2.3];
/** The head part of a body: the top this many metres (crown to below the chin, with some neck). */
export const HEAD_CROP = 0.3;

/**
 * Is this a full body, and in what unit? `scale` converts the file's units to metres
 * (1 for metres, 0.01 for centimetres, 0.001 for millimetres); null when it is not a body.
 */
export function bodyScale(positions: ArrayLike<number>): { height: number; scale: number } | null {
  const { min, max } = bounds(positions);
  const height = max[1] - min[1];
  for (const scale of [1, 0.01, 0.001])
    if (height * scale >= BODY_HEIGHT[0] && height * scale <= BODY_HEIGHT[1]) return { height, scale };
  return null;
}

/**
 * The head of a body: the triangles whose three corners are within the top {@link HEAD_CROP} m
 * (`cropHeight`, in the file's units), with their vertices compacted.
 * @returns positions, triangles and, per kept vertex, its index in the input
 */
export function headOfBody(
  positions: ArrayLike<number>,
  indices: ArrayLike<number>,
  cropHeight = HEAD_CROP,
): { positions: Float64Array; indices: Uint32Array; source: Uint32Array } {
  const { max } = bounds(positions);
  const floor = max[1] - cropHeight;
  const remap = new Map<number, number>();
  const source: number[] = [];
  const tris: number[] = [];
  for (let t = 0; t + 2 < indices.length; t += 3) {
    const c = [indices[t]!, indices[t + 1]!, indices[t + 2]!];
    if (!c.every((v) => positions[3 * v + 1]! > floor)) continue;
    for (const v of c) {
      let k = remap.get(v);
      if (k === undefined) {
        k = source.length;
        remap.set(v, k);
        source.push(v);
      }
      tris.push(k);
    }
  }
  const out = new Float64Array(3 * source.length);
  source.forEach((v, k) => {
    for (let d = 0; d < 3; d++) out[3 * k + d] = positions[3 * v + d]!;
  });
  return { positions: out, indices: Uint32Array.from(tris), source: Uint32Array.from(source) };
}
