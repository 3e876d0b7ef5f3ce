/**
 * The texture encoders of the heads build, all WebAssembly from the npm registry, so the same pixels
 * give the same bytes on every machine (no native binary, no download at build time):
 *
 * - WebP (EXT_texture_webp): libwebp as compiled by `@jsquash/webp` (its SIMD build; Node ≥ 16.4 has
 *   wasm SIMD), lossy or lossless.
 * - KTX2 with Basis Universal (KHR_texture_basisu): basis_universal as compiled by `ktx2-encoder`,
 *   ETC1S (BasisLZ) with mipmaps, single-threaded.
 */
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { init as initWebpDecoder, default as webpDecode } from '@jsquash/webp/decode.js';
import { init as initWebp, default as webpEncode } from '@jsquash/webp/encode.js';
import { encodeToKTX2 } from 'ktx2-encoder';

/** RGBA8 pixels, rows top to bottom (glTF's image orientation). */
export interface Rgba {
  readonly data: Uint8Array;
  readonly width: number;
  readonly height: number;
}

let webpReady: Promise<unknown> | null = null;
let webpDecoderReady: Promise<unknown> | null = null;
const webpWasm = (file: string) =>
  new WebAssembly.Module(
    readFileSync(join(dirname(createRequire(import.meta.url).resolve('@jsquash/webp/package.json')), file)),
  );

function webpModule(): Promise<unknown> {
  webpReady ??= initWebp(webpWasm('codec/enc/webp_enc_simd.wasm'));
  return webpReady;
}

/** Decodes WebP bytes to RGBA pixels (libwebp, `@jsquash/webp`); for checks of what was encoded. */
export async function decodeWebp(bytes: Uint8Array): Promise<Rgba> {
  webpDecoderReady ??= initWebpDecoder(webpWasm('codec/dec/webp_dec.wasm'));
  await webpDecoderReady;
  const img = await webpDecode(bytes.slice().buffer);
  return { data: new Uint8Array(img.data.buffer), width: img.width, height: img.height };
}

/**
 * Encodes RGBA pixels as WebP.
 * @param quality lossy quality 0…100 (libwebp's `-q`); ignored when `lossless`
 * @param lossless exact pixels (WebP lossless, effort 6)
 */
export async function encodeWebp(image: Rgba, { quality = 90, lossless = false } = {}): Promise<Uint8Array> {
  await webpModule();
  const data = new Uint8ClampedArray(image.data);
  const out = await webpEncode(
    { data, width: image.width, height: image.height, colorSpace: 'srgb' },
    lossless ? { lossless: 1, method: 6, exact: 1, quality: 100 } : { quality, method: 6 },
  );
  return new Uint8Array(out);
}

/**
 * Encodes RGBA pixels as KTX2 / Basis Universal ETC1S (BasisLZ) with a full mipmap chain (what three's
 * KTX2Loader transcodes to the GPU's own compressed format).
 * @param quality ETC1S quality 1…255 (basisu `-q`), default 200
 * @param srgb the pixels are sRGB-encoded colour (a base colour map); false for data
 */
export async function encodeKtx2(image: Rgba, { quality = 200, srgb = true } = {}): Promise<Uint8Array> {
  // basisu prints its progress with console.log; the build's output stays quiet.
  const log = console.log;
  console.log = () => {};
  try {
    return await encodeToKTX2(new Uint8Array(0), {
      isUASTC: false,
      qualityLevel: quality,
      compressionLevel: 2,
      generateMipmap: true,
      needSupercompression: true,
      isPerceptual: srgb,
      isSetKTX2SRGBTransferFunc: srgb,
      enableDebug: false,
      imageDecoder: () => Promise.resolve({ data: image.data, width: image.width, height: image.height }),
    });
  } finally {
    console.log = log;
  }
}
