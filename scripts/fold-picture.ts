/**
 * A picture of where a deformed skin folds over, for the fold probe (scripts/fold-probe.ts `PNG=dir`):
 * the face seen from the front (orthographic, z-buffered, flat-shaded), neutral on the left and deformed
 * at the gain on the right, the flipped triangles red (blue inside the forced glabella fold's zone) and
 * the anchors' neutral positions green on both halves. No three.js: a small triangle rasteriser into a
 * pngjs image.
 */
import { PNG } from 'pngjs';

/** Inputs of {@link foldPicture}. */
export interface FoldPicture {
  /** Neutral positions, xyz per vertex (m, head frame: x to the character's left, y up, z forward). */
  readonly positions: ArrayLike<number>;
  /** Triangle vertex indices (the triangles counted). */
  readonly indices: ArrayLike<number>;
  /** Displacement per unit gain, xyz per vertex (m). */
  readonly delta: ArrayLike<number>;
  readonly gain: number;
  /** Per triangle: flipped at the gain (src/rig/folds.ts `foldedTriangles`). */
  readonly folded: readonly boolean[];
  /** Per triangle: inside the glabella zone (`glabellaZone`). */
  readonly zone: readonly boolean[];
  /** Anchor positions (m), drawn as green squares. */
  readonly anchors: readonly (readonly number[])[];
  /** Pixels per metre; default 6000 (one half 700 × 800 px shows the face from brow to chin). */
  readonly scale?: number;
  /** Head-frame point (m) at the centre of each half; default [0, −0.017]. */
  readonly centre?: readonly [number, number];
}

const W = 700,
  H = 800;

/** The two halves side by side, as PNG bytes. */
export function foldPicture(input: FoldPicture): Buffer {
  const png = new PNG({ width: 2 * W, height: H });
  png.data.fill(255);
  drawHalf(png, 0, input, 0);
  drawHalf(png, W, input, input.gain);
  return PNG.sync.write(png);
}

function drawHalf(png: PNG, left: number, input: FoldPicture, gain: number): void {
  const { positions: P, indices: I, delta: D, folded, zone } = input;
  const S = input.scale ?? 6000;
  const [cx, cy] = input.centre ?? [0, -0.017];
  const depth = new Float64Array(W * H).fill(-Infinity);
  const at = (v: number, d: number) => P[3 * v + d]! + gain * D[3 * v + d]!;
  const px = (x: number) => W / 2 + S * (x - cx),
    py = (y: number) => H / 2 - S * (y - cy);
  for (let t = 0; 3 * t + 2 < I.length; t++) {
    const v = [I[3 * t]!, I[3 * t + 1]!, I[3 * t + 2]!];
    const q = v.map((k) => [px(at(k, 0)), py(at(k, 1)), at(k, 2)] as const);
    const [a, b, c] = v.map((k) => [at(k, 0), at(k, 1), at(k, 2)]) as [number[], number[], number[]];
    const u = [b[0]! - a[0]!, b[1]! - a[1]!, b[2]! - a[2]!],
      w = [c[0]! - a[0]!, c[1]! - a[1]!, c[2]! - a[2]!];
    const n = [u[1]! * w[2]! - u[2]! * w[1]!, u[2]! * w[0]! - u[0]! * w[2]!, u[0]! * w[1]! - u[1]! * w[0]!];
    const len = Math.hypot(n[0]!, n[1]!, n[2]!) || 1;
    const shade = Math.max(0.15, Math.abs((0.3 * n[0]! + 0.4 * n[1]! + 0.86 * n[2]!) / len));
    const colour = folded[t]
      ? zone[t]
        ? [40, 40, 255]
        : [255, 0, 0]
      : [200 * shade, 190 * shade, 180 * shade];
    // Flipped triangles drawn 3 mm forward, so a fold hidden under the skin that covers it still shows.
    const lift = folded[t] ? 0.003 : 0;
    const [q0, q1, q2] = q as [(typeof q)[0], (typeof q)[0], (typeof q)[0]];
    const area = (q1[0] - q0[0]) * (q2[1] - q0[1]) - (q2[0] - q0[0]) * (q1[1] - q0[1]);
    if (Math.abs(area) < 1e-9) continue;
    const x0 = Math.max(0, Math.floor(Math.min(q0[0], q1[0], q2[0])));
    const x1 = Math.min(W - 1, Math.ceil(Math.max(q0[0], q1[0], q2[0])));
    const y0 = Math.max(0, Math.floor(Math.min(q0[1], q1[1], q2[1])));
    const y1 = Math.min(H - 1, Math.ceil(Math.max(q0[1], q1[1], q2[1])));
    for (let y = y0; y <= y1; y++)
      for (let x = x0; x <= x1; x++) {
        const sx = x + 0.5,
          sy = y + 0.5;
        const b0 = ((q1[0] - sx) * (q2[1] - sy) - (q2[0] - sx) * (q1[1] - sy)) / area;
        const b1 = ((q2[0] - sx) * (q0[1] - sy) - (q0[0] - sx) * (q2[1] - sy)) / area;
        const b2 = 1 - b0 - b1;
        if (b0 < 0 || b1 < 0 || b2 < 0) continue;
        const z = b0 * q0[2] + b1 * q1[2] + b2 * q2[2] + lift;
        const i = y * W + x;
        if (z <= depth[i]!) continue;
        depth[i] = z;
        const o = 4 * (y * 2 * W + left + x);
        png.data[o] = colour[0]!;
        png.data[o + 1] = colour[1]!;
        png.data[o + 2] = colour[2]!;
      }
  }
  for (const a of input.anchors) {
    const x = Math.round(px(a[0]!)),
      y = Math.round(py(a[1]!));
    for (let dy = -3; dy <= 3; dy++)
      for (let dx = -3; dx <= 3; dx++) {
        if (x + dx < 0 || x + dx >= W || y + dy < 0 || y + dy >= H) continue;
        const o = 4 * ((y + dy) * 2 * W + left + x + dx);
        png.data[o] = 0;
        png.data[o + 1] = 160;
        png.data[o + 2] = 0;
      }
  }
}
