/** Pixel comparisons shared by the browser tests. */
import type { PNG } from 'pngjs';

/** A rectangle in fractions of the image's width and height. */
export type Box = { x0: number; y0: number; x1: number; y1: number };

/** Mean absolute RGB difference (0–255) of two images of the same size inside `box` (default: all). */
export function meanDiff(a: PNG, b: PNG, box: Box = { x0: 0, y0: 0, x1: 1, y1: 1 }): number {
  let s = 0;
  let n = 0;
  for (let y = Math.floor(box.y0 * a.height); y < Math.ceil(box.y1 * a.height); y++)
    for (let x = Math.floor(box.x0 * a.width); x < Math.ceil(box.x1 * a.width); x++) {
      const i = 4 * (y * a.width + x);
      for (let k = 0; k < 3; k++) s += Math.abs(a.data[i + k]! - b.data[i + k]!);
      n += 3;
    }
  return s / n;
}
