/**
 * Seeded, deterministic noise for the generated skin maps (no Math.random): an integer hash, 1-D and
 * 2-D value noise, optionally periodic so a map tiles.
 */

/** Hash of integers to [0, 1) (a murmur-style finaliser). */
export function hash01(a: number, b: number, seed: number): number {
  let h = Math.imul(a | 0, 0x27d4eb2d) ^ Math.imul(b | 0, 0x165667b1) ^ Math.imul(seed | 0, 0x9e3779b1);
  h = Math.imul(h ^ (h >>> 15), 0x85ebca6b);
  h = Math.imul(h ^ (h >>> 13), 0xc2b2ae35);
  return ((h ^ (h >>> 16)) >>> 0) / 4294967296;
}

const fade = (t: number) => t * t * (3 - 2 * t);
const wrap = (i: number, period: number) => (period > 0 ? ((i % period) + period) % period : i);

/** 1-D value noise in [0, 1) at `x` (lattice units). */
export function noise1(x: number, seed: number): number {
  const i = Math.floor(x);
  const t = fade(x - i);
  return hash01(i, 0, seed) * (1 - t) + hash01(i + 1, 0, seed) * t;
}

/**
 * 2-D value noise in [0, 1) at (x, y) (lattice units); with `period` > 0 it repeats every `period`
 * lattice cells in both directions.
 */
export function noise2(x: number, y: number, seed: number, period = 0): number {
  const i = Math.floor(x),
    j = Math.floor(y);
  const tx = fade(x - i),
    ty = fade(y - j);
  const h = (a: number, b: number) => hash01(wrap(a, period), wrap(b, period), seed);
  const top = h(i, j) * (1 - tx) + h(i + 1, j) * tx;
  const bottom = h(i, j + 1) * (1 - tx) + h(i + 1, j + 1) * tx;
  return top * (1 - ty) + bottom * ty;
}

/** Fractal sum of {@link noise2} over `octaves` (each twice the frequency, half the amplitude), in [0, 1). */
export function fbm2(x: number, y: number, seed: number, octaves: number, period = 0): number {
  let sum = 0,
    amp = 0.5,
    norm = 0,
    f = 1;
  for (let o = 0; o < octaves; o++) {
    sum += amp * noise2(x * f, y * f, seed + 101 * o, period > 0 ? period * f : 0);
    norm += amp;
    amp *= 0.5;
    f *= 2;
  }
  return sum / norm;
}
