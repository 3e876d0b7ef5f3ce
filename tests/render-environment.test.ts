/**
 * The studio environment (src/render/studio-environment.ts): its prefilter against closed forms (a
 * uniform room, a hemisphere's irradiance), the cube convention three samples it with, energy kept
 * across levels, determinism, and the three.js texture's PMREM layout.
 */
import { describe, expect, it } from 'vitest';
import {
  ENVIRONMENT_SIZE,
  STUDIO_ENVIRONMENT,
  createStudioEnvironment,
  erf,
  lodRoughness,
  prefilterEnvironment,
  type PrefilteredEnvironment,
} from '../src/render/studio-environment.js';

/**
 * Reads `env` along world direction `w` at level `lod` (nearest texel) the way three samples a cube
 * texture: at (−x, y, z), WebGL face selection and face coordinates.
 */
function sample(env: PrefilteredEnvironment, lod: number, w: readonly number[]): number[] {
  const [x, y, z] = [-w[0]!, w[1]!, w[2]!];
  const ax = Math.abs(x),
    ay = Math.abs(y),
    az = Math.abs(z);
  let face: number, sc: number, tc: number, ma: number;
  if (ax >= ay && ax >= az) [face, sc, tc, ma] = x > 0 ? [0, -z, -y, ax] : [1, z, -y, ax];
  else if (ay >= az) [face, sc, tc, ma] = y > 0 ? [2, x, z, ay] : [3, x, -z, ay];
  else [face, sc, tc, ma] = z > 0 ? [4, x, -y, az] : [5, -x, -y, az];
  const n = env.size >> lod;
  const i = Math.min(n - 1, Math.floor(((sc / ma + 1) / 2) * n));
  const j = Math.min(n - 1, Math.floor(((tc / ma + 1) / 2) * n));
  const o = (j * n + i) * 4;
  const f = env.levels[lod]![face]!;
  return [f[o]!, f[o + 1]!, f[o + 2]!];
}

/** sRGB 8-bit channel → linear (the IEC 61966-2-1 curve, as three's Color does with a hex). */
const linear = (hex: number, shift: number) => {
  const c = ((hex >> shift) & 255) / 255;
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
};

const norm = (v: readonly number[]) => {
  const l = Math.hypot(...v);
  return v.map((x) => x / l);
};

describe('prefilterEnvironment', () => {
  it('has the PMREM levels: 32², 16², 8² faces, roughness 0, 1 − √½, 1', () => {
    const env = prefilterEnvironment();
    expect(env.size).toBe(ENVIRONMENT_SIZE);
    expect(env.levels.map((l) => l.length)).toEqual([6, 6, 6]);
    expect(env.levels.map((l) => l[0]!.length / 4)).toEqual([32 * 32, 16 * 16, 8 * 8]);
    expect([0, 1, 2].map((l) => lodRoughness(l, 2))).toEqual([0, 1 - Math.SQRT1_2, 1]);
  });

  it('keeps a uniform room uniform at every level (radiance I·c/π)', () => {
    const env = prefilterEnvironment({ room: { sky: 0x808080, ground: 0x808080, intensity: 2 }, panels: [] });
    const c = linear(0x808080, 16);
    for (const level of env.levels)
      for (const face of level)
        for (let k = 0; k < face.length; k += 4) expect(face[k]).toBeCloseTo((2 * c) / Math.PI, 5);
  });

  it("gives the room a hemisphere light's irradiance at the roughest level (within 10 %: a GGX lobe at roughness 1, not a cosine)", () => {
    const room = { sky: 0xf4f1ec, ground: 0x6b6259, intensity: 0.85 };
    const env = prefilterEnvironment({ room, panels: [] });
    const s = linear(room.sky, 16),
      g = linear(room.ground, 16);
    for (const ny of [1, 0.5, 0, -0.5]) {
      const n = norm([Math.sqrt(1 - ny * ny), ny, 0.3]);
      const hemi = room.intensity * ((s + g) / 2 + ((s - g) / 2) * n[1]!);
      // three's irradiance from a PMREM: π × the roughest level along the normal.
      const irradiance = Math.PI * sample(env, 2, n)[0]!;
      expect(Math.abs(irradiance - hemi) / hemi).toBeLessThan(0.1);
    }
  });

  it('puts the key softbox where three looks along the key direction, brightest there', () => {
    const env = prefilterEnvironment();
    const key = norm(STUDIO_ENVIRONMENT.panels[0]!.direction);
    const at = sample(env, 0, key)[0]!;
    expect(at).toBeGreaterThan(4);
    // Mirror images of the key direction are only the room.
    for (const w of [
      [-key[0]!, key[1]!, key[2]!],
      [key[0]!, key[1]!, -key[2]!],
      [key[0]!, -key[1]!, key[2]!],
    ])
      expect(sample(env, 0, w)[0]!).toBeLessThan(0.4);
    let max = 0;
    for (const face of env.levels[0]!) for (let k = 0; k < face.length; k += 4) max = Math.max(max, face[k]!);
    // Uniform panel; its corners carry up to 13 % more (the solid-angle correction of the blur).
    expect(at).toBeGreaterThan(0.85 * max);
  });

  it('keeps the energy of the environment across levels (within 1 %)', () => {
    const env = prefilterEnvironment();
    const energies = env.levels.map((level) => {
      const side = Math.sqrt(level[0]!.length / 4);
      let e = 0,
        wSum = 0;
      for (const face of level)
        for (let j = 0; j < side; j++)
          for (let i = 0; i < side; i++) {
            const u = (2 * (i + 0.5)) / side - 1,
              v = (2 * (j + 0.5)) / side - 1;
            const w = 1 / Math.pow(1 + u * u + v * v, 1.5);
            e += face[(j * side + i) * 4]! * w;
            wSum += w;
          }
      return e / wSum;
    });
    for (const e of energies.slice(1)) expect(Math.abs(e - energies[0]!) / energies[0]!).toBeLessThan(0.01);
  });

  it('is deterministic and rejects a size that is not a power of two ≥ 8', () => {
    const a = prefilterEnvironment(),
      b = prefilterEnvironment();
    expect(a.levels.flat().map((f) => Array.from(f))).toEqual(b.levels.flat().map((f) => Array.from(f)));
    expect(() => prefilterEnvironment(STUDIO_ENVIRONMENT, 24)).toThrow(/power of two ≥ 8, got 24/);
    expect(() => prefilterEnvironment(STUDIO_ENVIRONMENT, 4)).toThrow(/got 4/);
  });

  it('erf matches known values', () => {
    expect(erf(0)).toBeCloseTo(0, 6);
    expect(erf(0.5)).toBeCloseTo(0.5204998778, 6);
    expect(erf(-1)).toBeCloseTo(-0.8427007929, 6);
    expect(erf(3)).toBeCloseTo(0.9999779095, 6);
  });
});

describe('createStudioEnvironment', () => {
  it('is an 8-bit PMREM cube three samples directly (no PMREMGenerator pass)', () => {
    const tex = createStudioEnvironment();
    expect((tex as unknown as { isPMREMTexture: boolean }).isPMREMTexture).toBe(true);
    expect(tex.isCubeTexture).toBe(true);
    expect(tex.generateMipmaps).toBe(false);
    const images = tex.image as unknown as { mipmaps: { width: number; data: Uint16Array }[] }[];
    expect(images).toHaveLength(6);
    // three reads the PMREM's size and last level from the first face's mip chain.
    expect(images[0]!.mipmaps.map((m) => m.width)).toEqual([32, 16, 8]);
    expect(images[0]!.mipmaps[2]!.data).toBeInstanceOf(Uint8Array); // 8-bit sRGB
    expect(images[0]!.mipmaps[2]!.data).toHaveLength(8 * 8 * 4);
  });
});
