/**
 * The generated skin textures of a head (CC0 by construction: seeded noise and shapes placed by the
 * head's own anchors, no photographs): a detail map (redness, roughness, mottling), a tiling pore normal
 * map and the expression wrinkle height map, encoded (JPEG; the wrinkle heights as lossless WebP, whose
 * channels must not bleed into each other), plus the parameters the skin shader needs (stored in the glb
 * as `extras.emoface.skin`).
 */
import jpeg from 'jpeg-js';
import type { HeadBase } from './base.js';
import { fbm2, hash01 } from './noise.js';
import type { Rig } from './rig.js';
import { SKIN_UV, texelMetres, windowMetres } from './skin-uv.js';
import { encodeWebp } from './texture-codecs.js';
import { WRINKLE_HEIGHT_M, wrinkleMap, wrinkleSplit, type FaceLandmarks } from './wrinkle-maps.js';

/** Edge of the detail map (texels) over the uv window. */
export const DETAIL_SIZE = 256;
/** Edge of the wrinkle maps (texels) over the uv window: 0.6 mm per texel. */
export const WRINKLE_SIZE = 512;
/** Edge of the pore tile (texels). */
export const PORE_SIZE = 256;
/** Side of the pore tile on the skin (m). */
export const PORE_TILE_M = 0.02;

/** One encoded image for the glb. */
export interface SkinImage {
  readonly name: string;
  readonly mimeType: 'image/jpeg' | 'image/webp';
  readonly data: Uint8Array;
}

/** What a head's skin textures are and how the shader reads them. */
export interface SkinTextures {
  readonly images: readonly SkinImage[];
  /** Stored as `extras.emoface.skin`: read by src/render/skin.ts. */
  readonly extras: Record<string, unknown>;
}

/** Age in the detail map: the share of 1.6 mm cells with a spot, and the mottling amplitude. */
export interface SkinAge {
  /** Default 0.015 (a young adult's). */
  readonly spotRate: number;
  /** Default 0.22. */
  readonly mottle: number;
}

/** A young adult's skin (today's two heads). */
export const YOUNG_SKIN: SkinAge = Object.freeze({ spotRate: 0.015, mottle: 0.22 });

const anchorAt = (rig: Rig, feature: string) => {
  const a = rig.anchors.find((x) => x.feature === feature);
  if (!a) throw new Error(`rig has no anchor ${feature}`);
  return windowMetres(a.position);
};

/** The landmarks the maps are placed by, from the rig anchors and the eyes (left side). */
export function faceLandmarks(head: HeadBase, rig: Rig): FaceLandmarks {
  const e = head.eyeCentres.left;
  return {
    browInner: anchorAt(rig, 'BrowInnerLeft'),
    browOuter: anchorAt(rig, 'BrowOuterLeft'),
    eye: windowMetres([e[0], e[1], e[2] + head.corneaRadius]),
    canthus: windowMetres([e[0] + 0.95 * head.eyeRadius, e[1] - 0.002, e[2] + 0.004]),
    lidLower: anchorAt(rig, 'LidLowerLeft'),
    nostrils: anchorAt(rig, 'Nostrils'),
    lipCorner: anchorAt(rig, 'LipCornerLeft'),
    lipUpper: anchorAt(rig, 'LipUpperLeft'),
    lipLower: anchorAt(rig, 'LipLowerLeft'),
    cheek: anchorAt(rig, 'CheekLeft'),
    jaw: anchorAt(rig, 'Jaw'),
  };
}

const gauss = (p: readonly number[], c: readonly number[], rs: number, rt: number) =>
  Math.exp(-(((p[0]! - c[0]!) / rs) ** 2) - ((p[1]! - c[1]!) / rt) ** 2);
const mirror = (p: readonly number[]): [number, number] => [Math.abs(p[0]!), p[1]!];
const clamp01 = (x: number) => Math.min(1, Math.max(0, x));

/**
 * The detail map, RGB: R redness (cheeks, nose, around the lips, a little on the chin and forehead),
 * G absolute roughness (oilier, glossier T-zone and lips; rougher cheeks), B mottling (0.5 = none).
 * Everything fades to neutral at the window's edges (the seam at the back of the head).
 */
function detailMap(m: FaceLandmarks, n: number, seed: number, age: SkinAge): Uint8Array {
  const out = new Uint8Array(3 * n * n);
  const lipsCentre = [0, (m.lipUpper[1] + m.lipLower[1]) / 2];
  const lipsHalf = [
    Math.abs(m.lipCorner[0]) + 0.002,
    Math.max(0.006, (m.lipLower[1] - m.lipUpper[1]) / 2 + 0.004),
  ];
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) {
      const p = texelMetres(i, j, n);
      const q = mirror(p);
      const lips = gauss(p, lipsCentre, lipsHalf[0]!, lipsHalf[1]!);
      const perioral = gauss(p, lipsCentre, lipsHalf[0]! * 1.6, lipsHalf[1]! * 2.2);
      const red =
        0.55 * gauss(q, [m.cheek[0] + 0.004, m.cheek[1] + 0.006], 0.016, 0.014) +
        0.7 * gauss(p, m.nostrils, 0.009, 0.01) +
        0.5 * gauss(q, [Math.abs(m.lipCorner[0]) * 0.62, m.nostrils[1] - 0.003], 0.006, 0.006) +
        0.45 * perioral +
        0.2 * gauss(p, [0, m.jaw[1] - 0.008], 0.014, 0.01) +
        0.12 * gauss(p, [0, m.browInner[1] - 0.03], 0.04, 0.02);
      const blotch = fbm2(p[0]! / 0.012, p[1]! / 0.012, seed + 3, 3);
      const tZone =
        gauss(p, [0, m.browInner[1] - 0.025], 0.03, 0.022) +
        gauss(p, [0, m.nostrils[1] - 0.012], 0.008, 0.022);
      const rough =
        0.52 -
        0.1 * clamp01(tZone) -
        0.17 * lips +
        0.05 * gauss(q, m.cheek, 0.02, 0.02) +
        0.08 * (blotch - 0.5);
      const spots =
        hash01(Math.floor(p[0]! / 0.0016), Math.floor(p[1]! / 0.0016), seed) > 1 - age.spotRate ? 0.06 : 0;
      const mottle = 0.5 + age.mottle * (fbm2(p[0]! / 0.006, p[1]! / 0.006, seed + 9, 4) - 0.5) - spots;
      const [u, v] = [(i + 0.5) / n, (j + 0.5) / n];
      const edge = Math.min(1, 12 * Math.min(u, 1 - u, v, 1 - v));
      const k = 3 * (j * n + i);
      out[k] = Math.round(255 * clamp01(edge * clamp01(red * (0.75 + 0.5 * blotch))));
      out[k + 1] = Math.round(255 * clamp01(0.52 + edge * (rough - 0.52)));
      out[k + 2] = Math.round(255 * clamp01(0.5 + edge * (mottle - 0.5)));
    }
  return out;
}

/**
 * The pore tile, a tangent-space normal map (RGB, +z out) that repeats every {@link PORE_TILE_M}:
 * seeded pits 0.1–0.2 mm across, and the fine criss-cross relief of skin between them.
 */
function poreMap(n: number, seed: number): Uint8Array {
  const texel = PORE_TILE_M / n;
  const h = new Float64Array(n * n);
  const pores = Math.round(1.1e6 * PORE_TILE_M * PORE_TILE_M); // ≈ 110 per cm²
  for (let k = 0; k < pores; k++) {
    const cx = hash01(k, 1, seed) * n,
      cy = hash01(k, 2, seed) * n;
    const r = (0.06e-3 + 0.07e-3 * hash01(k, 3, seed)) / texel;
    const depth = 0.6 + 0.4 * hash01(k, 4, seed);
    const reach = Math.ceil(3 * r);
    for (let dy = -reach; dy <= reach; dy++)
      for (let dx = -reach; dx <= reach; dx++) {
        const x = (Math.floor(cx) + dx + n) % n,
          y = (Math.floor(cy) + dy + n) % n;
        const ddx = Math.floor(cx) + dx + 0.5 - cx,
          ddy = Math.floor(cy) + dy + 0.5 - cy;
        h[y * n + x]! -= depth * Math.exp(-(ddx * ddx + ddy * ddy) / (r * r));
      }
  }
  const cells = 24; // relief lattice: 0.8 mm cells, periodic over the tile
  for (let y = 0; y < n; y++)
    for (let x = 0; x < n; x++) {
      const fx = (x / n) * cells,
        fy = (y / n) * cells;
      const relief = fbm2(fx, fy, seed + 7, 3, cells) - 0.5;
      const ridges = Math.abs(Math.sin((fx + fy) * 2.1)) * Math.abs(Math.sin((fx - fy) * 2.3));
      h[y * n + x]! += 1.6 * relief + 0.15 * ridges;
    }
  const out = new Uint8Array(3 * n * n);
  const at = (x: number, y: number) => h[((y + n) % n) * n + ((x + n) % n)]!;
  const strength = 0.5; // slope per unit height difference across one texel
  for (let y = 0; y < n; y++)
    for (let x = 0; x < n; x++) {
      const gx = (at(x + 1, y) - at(x - 1, y)) * 0.5 * strength,
        gy = (at(x, y + 1) - at(x, y - 1)) * 0.5 * strength;
      const l = Math.hypot(gx, gy, 1);
      const k = 3 * (y * n + x);
      out[k] = Math.round(127.5 + 127.5 * (-gx / l));
      out[k + 1] = Math.round(127.5 + 127.5 * (-gy / l));
      out[k + 2] = Math.round(127.5 + 127.5 * (1 / l));
    }
  return out;
}

function encodeJpeg(rgb: Uint8Array, n: number, quality: number): Uint8Array {
  const rgba = new Uint8Array(4 * n * n);
  for (let i = 0; i < n * n; i++) {
    rgba.set(rgb.subarray(3 * i, 3 * i + 3), 4 * i);
    rgba[4 * i + 3] = 255;
  }
  return new Uint8Array(jpeg.encode({ data: rgba, width: n, height: n }, quality).data);
}

/**
 * The skin textures of a head. Deterministic: same head and seed, same bytes. The wrinkle heights are
 * lossless WebP (libwebp's WebAssembly build: less than half the PNG's bytes, the same pixels); detail
 * and pores stay JPEG.
 * @param age spots and mottling (default {@link YOUNG_SKIN})
 * @param wrinkleRest wrinkle weights at rest (12, src/render/skin.ts), recorded in the extras when given
 */
export async function skinTextures(
  head: HeadBase,
  rig: Rig,
  seed: number,
  age: SkinAge = YOUNG_SKIN,
  wrinkleRest?: readonly number[],
): Promise<SkinTextures> {
  const m = faceLandmarks(head, rig);
  const wrinkles = wrinkleMap(m, WRINKLE_SIZE, seed);
  const images: SkinImage[] = [
    {
      name: 'SkinDetail',
      mimeType: 'image/jpeg',
      data: encodeJpeg(detailMap(m, DETAIL_SIZE, seed, age), DETAIL_SIZE, 90),
    },
    { name: 'SkinPores', mimeType: 'image/jpeg', data: encodeJpeg(poreMap(PORE_SIZE, seed), PORE_SIZE, 88) },
    {
      name: 'Wrinkles',
      mimeType: 'image/webp',
      data: await encodeWebp(
        { data: wrinkles, width: WRINKLE_SIZE, height: WRINKLE_SIZE },
        { lossless: true },
      ),
    },
  ];
  const w = SKIN_UV.window;
  const split = wrinkleSplit(m);
  const windowMetres = w.size * SKIN_UV.metresPerUv;
  return {
    images,
    extras: {
      uv: 'TEXCOORD_0 of the skin: cylindrical about the vertical axis (scripts/heads/skin-uv.ts)',
      window: [w.u0, w.v0, w.size],
      metresPerUv: Number(SKIN_UV.metresPerUv.toFixed(6)),
      poreTile: PORE_TILE_M,
      wrinkleHeight: WRINKLE_HEIGHT_M,
      wrinkleTexels: WRINKLE_SIZE,
      textures: { detail: 'SkinDetail', pores: 'SkinPores', wrinkles: 'Wrinkles' },
      wrinkleChannels: ['forehead|chin', 'glabella|eyeCreases', 'noseRoot', 'nasolabial'],
      // In window uv: R switches to the chin below v = split[0]; G to the eye creases beyond |u − 0.5| = split[1].
      wrinkleSplit: [
        Number(((0.5 + split.splitT / SKIN_UV.metresPerUv - w.v0) / w.size).toFixed(6)),
        Number((split.splitS / windowMetres).toFixed(6)),
      ],
      ...(wrinkleRest ? { wrinkleRest: [...wrinkleRest] } : {}),
    },
  };
}
