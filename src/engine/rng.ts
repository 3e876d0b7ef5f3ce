/**
 * A seeded pseudo-random generator: a function returning numbers uniformly in [0, 1).
 * The engine never uses the global random generator; pass one of these in.
 */
export type Rng = () => number;

/**
 * mulberry32: a small, fast 32-bit generator, deterministic per seed. Seeds are taken as unsigned
 * 32-bit integers (`seed >>> 0`); use {@link hashSeed} for strings such as participant ids.
 */
export function createRng(seed: number): Rng {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A 32-bit seed from a string (FNV-1a over UTF-16 code units), e.g. from a participant id. */
export function hashSeed(text: string): number {
  let h = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) {
    h ^= text.charCodeAt(i);
    h = Math.imul(h, 0x01000193);
  }
  return h >>> 0;
}
