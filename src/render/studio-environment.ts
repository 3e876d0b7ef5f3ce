/**
 * The studio's environment for speculars: the room whose light is the studio's hemisphere ambient, a
 * small bright softbox on the key light's direction and a thin strip behind the head, prefiltered for
 * GGX roughness on the CPU into a tiny mipmapped cube (32² faces, three levels: 32², 16², 8²) in three's
 * PMREM layout (level `lod` holds roughness `1 − √(1 − lod / maxLod)`, as
 * `PMREMGenerator.lodToRoughness`). It is made of rectangles and a gradient (procedural, so CC0 by
 * construction) and computed in a few tens of milliseconds in the page: no file to fetch, no GPU
 * prefilter pass (three's PMREMGenerator, at its minimum 256² faces, took about 7 s on SwiftShader
 * before the first frame). It is stored as 8-bit sRGB (radiance ÷ {@link ENVIRONMENT_SCALE}): on
 * SwiftShader a half-float cube cost about twice as much per sample.
 *
 * On the head's materials it lights the speculars only ({@link specularOnlyEnvironment}): the diffuse
 * light stays the direction lights' (shadowed) and the hemisphere's, so the softbox does not fill the
 * key's shadows, and each fragment samples the cube once, not twice. The detailed skin samples none
 * ({@link withoutEnvironment}): on SwiftShader that one sample over the face cost about a fifth of a
 * studio frame, so the skin's sheen stays the direction lights'; the eyes (catchlight), lips, teeth and
 * lashes, small on screen, get it.
 *
 * Directions are in world space (y up, the frontal camera on +z, the head at the origin), matching the
 * direction lights of ./studio.ts.
 */
import {
  Color,
  CompressedCubeTexture,
  LinearFilter,
  LinearMipmapLinearFilter,
  RGBAFormat,
  SRGBColorSpace,
  ShaderChunk,
  UnsignedByteType,
  type CompressedPixelFormat,
  type CompressedTexture,
} from 'three';
import { STUDIO } from './studio.js';

/** A rectangular light panel of the environment. */
export interface EnvironmentPanel {
  /** Direction towards the panel's centre, from the head (normalised on use). */
  readonly direction: readonly [number, number, number];
  /** Half-width and half-height as tangents of the half-angles (horizontal, vertical). */
  readonly halfSize: readonly [number, number];
  /** Linear radiance (r, g, b), uniform over the panel. */
  readonly radiance: readonly [number, number, number];
}

/**
 * The studio environment (linear radiance, three's physically based units): a room whose light is the
 * studio's ambient, and a few light panels.
 */
export const STUDIO_ENVIRONMENT: {
  readonly room: { readonly sky: number; readonly ground: number; readonly intensity: number };
  readonly panels: readonly EnvironmentPanel[];
} = Object.freeze({
  /**
   * The room: the radiance (I/π)·((s + g)/2 + ¾·(s − g)·d_y) (clamped at 0) of sky colour s, ground
   * colour g (sRGB hex, as three's `HemisphereLight`) and intensity I, whose cosine-weighted irradiance
   * is a hemisphere light's, I·((s + g)/2 + (s − g)/2·n_y): the room that gives the studio's hemisphere
   * light (./studio.ts, same numbers), seen in the speculars.
   */
  room: STUDIO.ambient,
  panels: [
    // The key's softbox, a bright diffuser about 25° × 31° on the key light's direction (./studio.ts):
    // the eyes' catchlight, a sheen on lips and teeth. Its radiance has the key's colour (0xfff0e2).
    { direction: [0.5, 0.8, 0.5], halfSize: [0.22, 0.28], radiance: [5.2, 4.53, 3.96] },
    // A thin strip behind the head, on the rim light's side: a sheen along the silhouette.
    { direction: [-0.25, 0.6, -1], halfSize: [0.1, 0.5], radiance: [1, 1, 1] },
  ] as readonly EnvironmentPanel[],
});

/** The cube stores radiance ÷ this, as 8-bit sRGB (the softbox's 5.2 at 0.65). */
export const ENVIRONMENT_SCALE = 8;

/** Face size (texels) of the sharpest level. */
export const ENVIRONMENT_SIZE = 32;
/** Log2 of the face size of the roughest level (three's PMREM: 3, i.e. 8² faces). */
const LOD_MIN = 3;

type Vec3 = [number, number, number];

interface PanelFrame {
  c: Vec3;
  t: Vec3;
  b: Vec3;
  hu: number;
  hv: number;
  radiance: readonly [number, number, number];
  /** 1 + the panel's mean u² + v² (its solid angle per tangent-plane area is about r2^−1.5). */
  r2: number;
}

function normalize(v: readonly number[]): Vec3 {
  const l = Math.hypot(v[0]!, v[1]!, v[2]!);
  return [v[0]! / l, v[1]! / l, v[2]! / l];
}

function cross(a: Vec3, b: Vec3): Vec3 {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

/** The room as radiance mean + slope·d_y (linear r, g, b). */
interface Room {
  mean: Vec3;
  slope: Vec3;
}

function roomOf(room: (typeof STUDIO_ENVIRONMENT)['room']): Room {
  const s = new Color(room.sky),
    g = new Color(room.ground);
  const k = room.intensity / Math.PI;
  return {
    mean: [(k * (s.r + g.r)) / 2, (k * (s.g + g.g)) / 2, (k * (s.b + g.b)) / 2],
    slope: [0.75 * k * (s.r - g.r), 0.75 * k * (s.g - g.g), 0.75 * k * (s.b - g.b)],
  };
}

function frames(panels: readonly EnvironmentPanel[]): PanelFrame[] {
  return panels.map((p) => {
    const c = normalize(p.direction);
    // Horizontal edge ⟂ up and c; vertical edge ⟂ both (panels stand upright, facing the head).
    const t = normalize(cross([0, 1, 0], c));
    const b = cross(c, t);
    const [hu, hv] = p.halfSize;
    return { c, t, b, hu, hv, radiance: p.radiance, r2: 1 + (hu * hu + hv * hv) / 3 };
  });
}

/** The error function (Abramowitz & Stegun 7.1.26, |error| < 1.5e-7). */
export function erf(x: number): number {
  const s = x < 0 ? -1 : 1;
  const a = Math.abs(x);
  const t = 1 / (1 + 0.3275911 * a);
  const y =
    1 -
    ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t + 0.254829592) *
      t *
      Math.exp(-a * a);
  return s * y;
}

/** A box of half-width `h` at 0 blurred by a Gaussian of SD `sigma`, at `x` (0…1). */
function blurredBox(x: number, h: number, sigma: number): number {
  const k = 1 / (sigma * Math.SQRT2);
  return 0.5 * (erf((x + h) * k) - erf((x - h) * k));
}

/**
 * Radiance (linear r, g, b) of the environment along the unit direction `d`, with its panels blurred by
 * a Gaussian of SD `sigma` (radians, small-angle: along each panel's edges in its tangent plane), added
 * into `out`. The room's gradient is smooth and left as it is.
 */
function radianceInto(room: Room, panels: PanelFrame[], d: Vec3, sigma: number, out: Vec3): void {
  for (let k = 0; k < 3; k++) out[k] = out[k]! + Math.max(0, room.mean[k]! + room.slope[k]! * d[1]);
  for (const p of panels) {
    const z = d[0] * p.c[0] + d[1] * p.c[1] + d[2] * p.c[2];
    if (z <= 0.05) continue;
    const u = (d[0] * p.t[0] + d[1] * p.t[1] + d[2] * p.t[2]) / z;
    const v = (d[0] * p.b[0] + d[1] * p.b[1] + d[2] * p.b[2]) / z;
    let inside = blurredBox(u, p.hu, sigma) * blurredBox(v, p.hv, sigma);
    if (inside < 1e-6) continue;
    // The blur is in the panel's tangent plane, where a unit of area far from the centre is less solid
    // angle (dΩ = dA / (1 + u² + v²)^1.5); spread light gets that back, so the panel keeps its energy.
    inside *= Math.pow((1 + u * u + v * v) / p.r2, 1.5);
    for (let k = 0; k < 3; k++) out[k] = out[k]! + p.radiance[k]! * inside;
  }
}

/**
 * World direction of the point (`i`, `j`) (texels, from the corner) of cube face `face` of size `n`, in
 * the WebGL cube map convention (faces +X, −X, +Y, −Y, +Z, −Z; row 0 at t = 0), converted to three's
 * world frame for a (non render target) cube texture, which three samples at (−x, y, z).
 */
function texelDirection(face: number, n: number, i: number, j: number, out: Vec3): Vec3 {
  const sc = (2 * i) / n - 1,
    tc = (2 * j) / n - 1;
  let x = sc,
    y = -tc,
    z = 1;
  if (face === 0) {
    x = 1; // +X
    z = -sc;
  } else if (face === 1) {
    x = -1; // −X
    z = sc;
  } else if (face === 2) {
    y = 1; // +Y
    z = tc;
  } else if (face === 3) {
    y = -1; // −Y
    z = -tc;
  } else if (face === 5) {
    x = -sc; // −Z
    z = -1;
  } // +Z: (sc, −tc, 1)
  const l = Math.sqrt(x * x + y * y + z * z);
  out[0] = -x / l;
  out[1] = y / l;
  out[2] = z / l;
  return out;
}

/** One face of one level as linear RGBA floats (alpha 1), row 0 at t = 0. */
type FaceLevel = Float32Array;

/** A prefiltered environment: `levels[lod][face]`, face size `size >> lod`. */
export interface PrefilteredEnvironment {
  readonly size: number;
  readonly levels: readonly (readonly FaceLevel[])[];
}

/** GGX roughness of mip level `lod` of `maxLod` (three's `PMREMGenerator.lodToRoughness`). */
export function lodRoughness(lod: number, maxLod: number): number {
  return maxLod > 0 ? 1 - Math.sqrt(1 - lod / maxLod) : 0;
}

/** Evaluates the environment at every texel centre of a level of face size `n`, blurred by `sigma`. */
function evaluate(room: Room, panels: PanelFrame[], n: number, sigma: number): FaceLevel[] {
  const d: Vec3 = [0, 0, 0],
    c: Vec3 = [0, 0, 0];
  const faces: FaceLevel[] = [];
  for (let f = 0; f < 6; f++) {
    const out = new Float32Array(n * n * 4);
    for (let j = 0; j < n; j++)
      for (let i = 0; i < n; i++) {
        c[0] = c[1] = c[2] = 0;
        radianceInto(room, panels, texelDirection(f, n, i + 0.5, j + 0.5, d), sigma, c);
        const o = (j * n + i) * 4;
        out[o] = c[0];
        out[o + 1] = c[1];
        out[o + 2] = c[2];
        out[o + 3] = 1;
      }
    faces.push(out);
  }
  return faces;
}

/**
 * Weights every texel of `source` (faces of size `sn`) with the GGX lobe of roughness `roughness`
 * around each texel centre of a level of size `n` (view = normal: D(h)·(n·l) / (4 n·h)·dΩ, normalised).
 */
function convolve(source: FaceLevel[], sn: number, n: number, roughness: number): FaceLevel[] {
  const count = 6 * sn * sn;
  const dir = new Float32Array(count * 3),
    rad = new Float32Array(count * 3),
    area = new Float32Array(count);
  const d: Vec3 = [0, 0, 0];
  let s = 0;
  for (let f = 0; f < 6; f++)
    for (let j = 0; j < sn; j++)
      for (let i = 0; i < sn; i++, s++) {
        texelDirection(f, sn, i + 0.5, j + 0.5, d);
        dir[s * 3] = d[0];
        dir[s * 3 + 1] = d[1];
        dir[s * 3 + 2] = d[2];
        const o = (j * sn + i) * 4;
        rad[s * 3] = source[f]![o]!;
        rad[s * 3 + 1] = source[f]![o + 1]!;
        rad[s * 3 + 2] = source[f]![o + 2]!;
        // A cube texel's solid angle ∝ 1 / (1 + u² + v²)^1.5 (u, v in −1…1 on its face).
        const u = (2 * (i + 0.5)) / sn - 1,
          v = (2 * (j + 0.5)) / sn - 1;
        area[s] = 1 / Math.pow(1 + u * u + v * v, 1.5);
      }
  const a2 = Math.max(1e-6, roughness ** 4); // α = roughness²
  const faces: FaceLevel[] = [];
  for (let f = 0; f < 6; f++) {
    const out = new Float32Array(n * n * 4);
    for (let j = 0; j < n; j++)
      for (let i = 0; i < n; i++) {
        texelDirection(f, n, i + 0.5, j + 0.5, d);
        const nx = d[0],
          ny = d[1],
          nz = d[2];
        let r = 0,
          g = 0,
          b = 0,
          wSum = 0;
        for (let k = 0, k3 = 0; k < count; k++, k3 += 3) {
          const nl = nx * dir[k3]! + ny * dir[k3 + 1]! + nz * dir[k3 + 2]!;
          if (nl <= 0) continue;
          const nh2 = 0.5 * (1 + nl); // (n·h)² for h = (n + l) / |n + l|
          const q = nh2 * (a2 - 1) + 1;
          const w = (nl * area[k]!) / (q * q * Math.sqrt(nh2));
          r += w * rad[k3]!;
          g += w * rad[k3 + 1]!;
          b += w * rad[k3 + 2]!;
          wSum += w;
        }
        const o = (j * n + i) * 4;
        out[o] = r / wSum;
        out[o + 1] = g / wSum;
        out[o + 2] = b / wSum;
        out[o + 3] = 1;
      }
    faces.push(out);
  }
  return faces;
}

/** Face size of the source that the roughest levels convolve (8² faces: 384 texels). */
const SOURCE_SIZE = 8;
/** Levels with roughness up to this are blurred analytically; rougher ones are convolved. */
const ANALYTIC_MAX_ROUGHNESS = 0.5;

/**
 * Prefilters `env` (default {@link STUDIO_ENVIRONMENT}) for GGX at the PMREM levels of a cube of `size`
 * (a power of two ≥ 8; default {@link ENVIRONMENT_SIZE}). Level 0 is the environment itself, its panel
 * edges blurred by half a texel; levels up to roughness 0.5 blur the panels by the Gaussian that
 * matches the GGX lobe's core (SD √2·α of the reflected direction, α = roughness²); rougher levels
 * weight every texel of an {@link SOURCE_SIZE}² source cube with the whole GGX lobe (its long tails
 * matter there). Deterministic: plain arithmetic, no randomness.
 * @throws Error for a size that is not a power of two ≥ 8.
 */
export function prefilterEnvironment(
  env: typeof STUDIO_ENVIRONMENT = STUDIO_ENVIRONMENT,
  size = ENVIRONMENT_SIZE,
): PrefilteredEnvironment {
  const maxLod = Math.log2(size) - LOD_MIN;
  if (!Number.isInteger(maxLod) || maxLod < 0)
    throw new Error(`environment size must be a power of two ≥ ${1 << LOD_MIN}, got ${size}`);
  const panels = frames(env.panels);
  const room = roomOf(env.room);
  const levels: FaceLevel[][] = [];
  let source: FaceLevel[] | null = null;
  for (let lod = 0; lod <= maxLod; lod++) {
    const n = size >> lod;
    const roughness = lodRoughness(lod, maxLod);
    const texel = 1 / n; // half a texel's tangent extent (2 / n)
    if (roughness <= ANALYTIC_MAX_ROUGHNESS) {
      const lobe = Math.SQRT2 * roughness * roughness;
      levels.push(evaluate(room, panels, n, Math.hypot(texel, lobe)));
    } else {
      source ??= evaluate(room, panels, SOURCE_SIZE, 1 / SOURCE_SIZE);
      levels.push(convolve(source, SOURCE_SIZE, n, roughness));
    }
  }
  return { size, levels };
}

let cached: PrefilteredEnvironment | null = null;

/** Linear 0…1 → 8-bit sRGB (IEC 61966-2-1). */
function srgb8(linear: number): number {
  const v = Math.min(1, Math.max(0, linear));
  return Math.round(255 * (v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055));
}

/**
 * The studio environment as a three.js texture ready for `scene.environment`: an 8-bit sRGB cube with
 * the prefiltered levels of {@link prefilterEnvironment} (radiance ÷ {@link ENVIRONMENT_SCALE}; set
 * `scene.environmentIntensity` to that scale), marked as a PMREM so three samples it directly (no
 * conversion). The prefilter runs once per page; each call returns a new texture (one per renderer;
 * dispose it with the renderer).
 */
export function createStudioEnvironment(): CompressedCubeTexture {
  cached ??= prefilterEnvironment();
  const { size, levels } = cached;
  const images = [];
  for (let f = 0; f < 6; f++) {
    const mipmaps = levels.map((faces, lod) => {
      const n = size >> lod;
      const src = faces[f]!;
      const data = new Uint8Array(src.length);
      for (let k = 0; k < src.length; k += 4) {
        data[k] = srgb8(src[k]! / ENVIRONMENT_SCALE);
        data[k + 1] = srgb8(src[k + 1]! / ENVIRONMENT_SCALE);
        data[k + 2] = srgb8(src[k + 2]! / ENVIRONMENT_SCALE);
        data[k + 3] = 255;
      }
      return { data, width: n, height: n };
    });
    images.push({ width: size, height: size, mipmaps, format: RGBAFormat, type: UnsignedByteType });
  }
  const tex = new CompressedCubeTexture(
    images as unknown as CompressedTexture[],
    RGBAFormat as unknown as CompressedPixelFormat,
    UnsignedByteType,
  );
  tex.name = 'StudioEnvironment';
  tex.colorSpace = SRGBColorSpace;
  tex.minFilter = LinearMipmapLinearFilter;
  tex.magFilter = LinearFilter;
  tex.generateMipmaps = false;
  tex.flipY = false;
  (tex as unknown as { isPMREMTexture: boolean }).isPMREMTexture = true;
  tex.needsUpdate = true;
  return tex;
}

/** The lines of three's `lights_fragment_maps` chunk that sample the environment (diffuse, specular). */
const IBL_IRRADIANCE = 'iblIrradiance += getIBLIrradiance( geometryNormal );';
const IBL_RADIANCE =
  'vec3 iblRadiance = getIBLRadiance( geometryViewDir, geometryNormal, material.roughness );';

function patchedChunk(what: string, radiance: boolean): string {
  const chunk = ShaderChunk.lights_fragment_maps;
  if (!chunk.includes(IBL_IRRADIANCE) || !chunk.includes(IBL_RADIANCE))
    throw new Error(`three lights_fragment_maps changed: cannot make the environment ${what}`);
  const c = chunk.replace(IBL_IRRADIANCE, '');
  return radiance ? c : c.replace(IBL_RADIANCE, 'vec3 iblRadiance = vec3( 0.0 );');
}

/**
 * Patches a MeshStandardMaterial's fragment shader (in `onBeforeCompile`, before three resolves its
 * includes) so that the environment lights its speculars only: three's environment diffuse term (one
 * cube sample per fragment) is left out; the lights and the hemisphere give the diffuse light.
 * Without an environment the shader is unchanged in effect (the lines are compiled out).
 * @throws Error when three's chunk no longer has the lines (a three.js upgrade changed it).
 */
export function specularOnlyEnvironment(fragmentShader: string): string {
  const chunk = patchedChunk('specular-only', true);
  return fragmentShader.replace('#include <lights_fragment_maps>', () => chunk);
}

/**
 * Patches a MeshStandardMaterial's fragment shader so that it samples no environment at all (its
 * speculars come from the lights only): the detailed skin's, as on SwiftShader its one cube sample per
 * fragment cost about a fifth of a studio frame (docs/rendering.md).
 * @throws Error when three's chunk no longer has the lines (a three.js upgrade changed it).
 */
export function withoutEnvironment(fragmentShader: string): string {
  const chunk = patchedChunk('off', false);
  return fragmentShader.replace('#include <lights_fragment_maps>', () => chunk);
}
