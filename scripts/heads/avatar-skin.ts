/**
 * The ARKit avatar's skin colour map (its `baseColorTexture`), on MakeHuman's own hm08 uv layout, as an
 * export's albedo is: a skin tone with a seeded, faint blotch (value noise), and the lips where
 * MakeHuman's CC0 lips mask (`textures/mpfb_lips.jpg`, the same layout) says. CC0 by construction.
 */
import jpeg from 'jpeg-js';
import { fbm2 } from './noise.js';
import type { Rgba } from './texture-codecs.js';

/** Side of the map (texels). */
export const AVATAR_SKIN_SIZE = 1024;
/** Skin and lip colours (sRGB 0…1). */
const SKIN: readonly [number, number, number] = [0.84, 0.68, 0.6];
const LIPS: readonly [number, number, number] = [0.7, 0.42, 0.42];
/** Blotch: ± this much of the colour, over features of about 1/24 of the layout. */
const BLOTCH = 0.06;
const BLOTCH_CELLS = 24;

/** A greyscale JPEG mask sampled bilinearly at (u, v) ∈ [0, 1]² (image orientation), 0…1. */
function maskSampler(jpg: Uint8Array): (u: number, v: number) => number {
  const img = jpeg.decode(jpg, { useTArray: true, formatAsRGBA: false });
  const at = (x: number, y: number) => {
    const cx = Math.min(img.width - 1, Math.max(0, x)),
      cy = Math.min(img.height - 1, Math.max(0, y));
    return img.data[3 * (cy * img.width + cx)]! / 255;
  };
  return (u, v) => {
    const x = u * img.width - 0.5,
      y = v * img.height - 0.5;
    const x0 = Math.floor(x),
      y0 = Math.floor(y);
    const tx = x - x0,
      ty = y - y0;
    return (
      (at(x0, y0) * (1 - tx) + at(x0 + 1, y0) * tx) * (1 - ty) +
      (at(x0, y0 + 1) * (1 - tx) + at(x0 + 1, y0 + 1) * tx) * ty
    );
  };
}

/**
 * The skin colour map. Deterministic: same mask and seed, same pixels.
 * @param lipsMask the bytes of `textures/mpfb_lips.jpg`
 */
export function avatarSkinImage(lipsMask: Uint8Array, seed = 11, size = AVATAR_SKIN_SIZE): Rgba {
  const lips = maskSampler(lipsMask);
  const data = new Uint8Array(4 * size * size);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      const u = (i + 0.5) / size,
        v = (j + 0.5) / size;
      const m = lips(u, v);
      const b = 1 + BLOTCH * (2 * fbm2(u * BLOTCH_CELLS, v * BLOTCH_CELLS, seed, 3) - 1);
      const o = 4 * (j * size + i);
      for (let c = 0; c < 3; c++)
        data[o + c] = Math.round(255 * Math.min(1, (SKIN[c]! * (1 - m) + LIPS[c]! * m) * b));
      data[o + 3] = 255;
    }
  return { data, width: size, height: size };
}

/** Baseline JPEG of an opaque RGBA image (jpeg-js), for the uncompressed file. */
export function encodeJpegRgba(image: Rgba, quality: number): Uint8Array {
  return new Uint8Array(
    jpeg.encode({ data: image.data, width: image.width, height: image.height }, quality).data,
  );
}
