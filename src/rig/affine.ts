/**
 * 3 × 4 affine transforms (row-major `[r00 r01 r02 tx, r10 r11 r12 ty, r20 r21 r22 tz]`) for the editor's
 * orientation and scale corrections. Pure.
 */

/** A 3 × 4 affine transform, row-major. */
export type Affine = readonly number[];

/** The identity. */
export const IDENTITY: Affine = Object.freeze([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]);

/** `a ∘ b`: first b, then a. */
export function compose(a: Affine, b: Affine): Affine {
  const out: number[] = [];
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 4; c++) {
      let s = c === 3 ? a[4 * r + 3]! : 0;
      for (let k = 0; k < 3; k++) s += a[4 * r + k]! * b[4 * k + c]!;
      out.push(s);
    }
  }
  return out;
}

/** Applies `m` to the point `p`, writing into `out` at `offset`. */
export function applyPoint(
  m: Affine,
  x: number,
  y: number,
  z: number,
  out: Float32Array | Float64Array | number[],
  offset = 0,
): void {
  out[offset] = m[0]! * x + m[1]! * y + m[2]! * z + m[3]!;
  out[offset + 1] = m[4]! * x + m[5]! * y + m[6]! * z + m[7]!;
  out[offset + 2] = m[8]! * x + m[9]! * y + m[10]! * z + m[11]!;
}

/** Applies the linear part of `m` to a direction and normalises it. */
export function applyDirection(
  m: Affine,
  x: number,
  y: number,
  z: number,
  out: Float32Array | number[],
  offset = 0,
): void {
  const a = m[0]! * x + m[1]! * y + m[2]! * z,
    b = m[4]! * x + m[5]! * y + m[6]! * z,
    c = m[8]! * x + m[9]! * y + m[10]! * z;
  const l = Math.hypot(a, b, c) || 1;
  out[offset] = a / l;
  out[offset + 1] = b / l;
  out[offset + 2] = c / l;
}

/** Rotation by `degrees` about the x, y or z axis (right-handed). */
export function rotation(axis: 'x' | 'y' | 'z', degrees: number): Affine {
  const t = (degrees * Math.PI) / 180;
  const c = Math.round(Math.cos(t) * 1e12) / 1e12,
    s = Math.round(Math.sin(t) * 1e12) / 1e12;
  if (axis === 'x') return [1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0];
  if (axis === 'y') return [c, 0, s, 0, 0, 1, 0, 0, -s, 0, c, 0];
  return [c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0];
}

/** Uniform scale. */
export const scaling = (s: number): Affine => [s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0];

/** Translation (m). */
export const translation = (x: number, y: number, z: number): Affine => [1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z];

/** A column-major 4 × 4 matrix (glTF, gl-matrix) as an {@link Affine}. */
export const fromMat4 = (m: ArrayLike<number>): Affine => [
  m[0]!,
  m[4]!,
  m[8]!,
  m[12]!,
  m[1]!,
  m[5]!,
  m[9]!,
  m[13]!,
  m[2]!,
  m[6]!,
  m[10]!,
  m[14]!,
];
