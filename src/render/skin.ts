/**
 * The skin material of a head: the glb's generated skin textures (scripts/heads/skin-maps.ts) bound to
 * a patched MeshStandardMaterial (skin-shader.ts), and the expression wrinkle weights written into it
 * from the feature field every frame (see {@link SkinShading.update}; called by
 * `applyFeatureDisplacements`, so every page gets it).
 */
import {
  ClampToEdgeWrapping,
  LinearMipmapLinearFilter,
  MeshStandardMaterial,
  NoColorSpace,
  RepeatWrapping,
  ShaderChunk,
  Vector2,
  Vector3,
  Vector4,
  type Material,
  type Mesh,
  type Texture,
} from 'three';
import type { GLTFParser } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { WRINKLE_WEIGHT_COUNT, wrinkleWeights, type FeatureField } from '../engine/index.js';
import {
  SKIN_COLOR_FRAGMENT,
  SKIN_FRAGMENT_PARS,
  SKIN_NORMAL_FRAGMENT,
  SKIN_NORMAL_HOOK,
  wrappedLightsChunk,
} from './skin-shader.js';
import { withoutEnvironment } from './studio-environment.js';

/** Look of the detailed skin; every field optional, defaults as listed. */
export interface SkinLook {
  /** Depth multiplier of the wrinkles (1 = the maps' full height at weight 1). Default 1. */
  readonly wrinkleDepth?: number;
  /** How much darker a crease's floor is at full depth, 0…1. Default 0.25. */
  readonly cavity?: number;
  /** Albedo multiplier where the redness map is 1 (linear RGB). Default [0.95, 0.8, 0.78]. */
  readonly redTint?: readonly [number, number, number];
  /** Mottling amplitude (albedo ±half of it). Default 0.3. */
  readonly mottle?: number;
  /** Pore normal strength. Default 0.8. */
  readonly pores?: number;
  /** Wrap of the diffuse light per channel (0 = Lambert). Default [0.2, 0.07, 0.03]. */
  readonly wrap?: readonly [number, number, number];
}

/** The skin of one head, with and without detail. */
export interface SkinShading {
  /** The skin mesh whose material is switched. */
  readonly mesh: Mesh;
  /** The glb's own material (vertex colours only): today's look, for the `flat` preset. */
  readonly plain: Material;
  /** The detailed material (textures, wrinkles, wrap lighting). */
  readonly detailed: MeshStandardMaterial;
  /** Current wrinkle weights (12: region-major, left then right; see the engine's wrinkleWeights). */
  readonly weights: Float32Array;
  /** True while {@link SkinShading.detailed} is shown. */
  readonly detail: boolean;
  /** Shows the detailed skin (true, the default) or the plain glb material (false). */
  setDetail(on: boolean): void;
  /** Writes the wrinkle weights of `field` (54 numbers, Table 1 frame, m) into the material. No allocation. */
  update(field: FeatureField | ArrayLike<number>): void;
}

interface SkinExtras {
  readonly window: readonly [number, number, number];
  readonly metresPerUv: number;
  readonly poreTile: number;
  readonly wrinkleHeight: number;
  readonly wrinkleTexels: number;
  readonly wrinkleSplit: readonly [number, number];
  readonly textures: Readonly<Record<'detail' | 'pores' | 'wrinkles', string>>;
  /**
   * Wrinkle weights at rest (12, region-major, left then right, as the engine's `wrinkleWeights`), e.g.
   * an old head's forehead lines and crow's feet; an expression deepens them to the full height:
   * weight = rest + (1 − rest) × the expression's weight. Absent: 0 (no wrinkles at rest).
   */
  readonly wrinkleRest?: readonly number[];
}

const DEFAULTS = {
  wrinkleDepth: 1,
  cavity: 0.25,
  redTint: [0.95, 0.8, 0.78],
  mottle: 0.3,
  pores: 0.8,
  wrap: [0.2, 0.07, 0.03],
} as const;

async function image(parser: GLTFParser, name: string): Promise<Texture> {
  const images = (parser.json as { images?: { name?: string }[] }).images ?? [];
  const index = images.findIndex((i) => i.name === name);
  if (index < 0) throw new Error(`head file: extras.emoface.skin names image "${name}", which it lacks`);
  const tex = (await (
    parser as unknown as { loadImageSource(i: number, loader: unknown): Promise<Texture> }
  ).loadImageSource(index, (parser as unknown as { textureLoader: unknown }).textureLoader)) as Texture;
  return tex;
}

/**
 * Builds the skin shading of a loaded head, or null when the glb carries no skin textures (older
 * heads), no skin primitive with texture coordinates, or there is no browser to decode the images.
 * @param parser the GLTFLoader parser the head was read with
 * @param faceMeshes the head's Face primitives; the one with material "Skin" is used
 * @throws Error naming a missing image
 */
export async function loadSkinShading(
  parser: GLTFParser,
  faceMeshes: readonly Mesh[],
  extras: unknown,
  look: SkinLook = {},
): Promise<SkinShading | null> {
  // Images are decoded by the browser (GLTFLoader's image loaders); outside one (Node), no detail.
  if (typeof self === 'undefined' || typeof document === 'undefined') return null;
  const ex = extras as SkinExtras | undefined;
  const mesh = faceMeshes.find((m) => (m.material as Material).name === 'Skin');
  if (!ex?.textures || !mesh || !mesh.geometry.getAttribute('uv')) return null;
  const [detail, pores, wrinkles] = await Promise.all([
    image(parser, ex.textures.detail),
    image(parser, ex.textures.pores),
    image(parser, ex.textures.wrinkles),
  ]);
  return skinShadingOn(mesh, { detail, pores, wrinkles }, ex, look);
}

/** The three decoded skin textures (any colour space; set up by {@link skinShadingOn}). */
export interface SkinTextureSet {
  readonly detail: Texture;
  readonly pores: Texture;
  readonly wrinkles: Texture;
}

/**
 * Puts the detailed skin material on `mesh` (which must have uvs), from decoded textures and the glb's
 * `extras.emoface.skin`; the mesh's current material becomes {@link SkinShading.plain}.
 */
export function skinShadingOn(
  mesh: Mesh,
  textures: SkinTextureSet,
  extras: unknown,
  look: SkinLook = {},
): SkinShading {
  const ex = extras as SkinExtras;
  const { detail, pores, wrinkles } = textures;
  for (const [t, repeat] of [
    [detail, false],
    [pores, true],
    [wrinkles, false],
  ] as const) {
    t.flipY = false;
    t.colorSpace = NoColorSpace;
    t.wrapS = t.wrapT = repeat ? RepeatWrapping : ClampToEdgeWrapping;
    t.minFilter = LinearMipmapLinearFilter;
    t.needsUpdate = true;
  }
  const [u0, v0, size] = ex.window;
  detail.repeat.set(1 / size, 1 / size);
  detail.offset.set(-u0 / size, -v0 / size);
  const tiles = ex.metresPerUv / ex.poreTile;
  pores.repeat.set(tiles, tiles);

  const plain = mesh.material as MeshStandardMaterial;
  const mat = plain.clone();
  mat.name = 'SkinDetailed';
  mat.roughness = 1; // the detail map's G is the absolute roughness
  mat.roughnessMap = detail;
  mat.normalMap = pores;
  const p = look.pores ?? DEFAULTS.pores;
  mat.normalScale.set(p, p);
  const texelMetres = (size * ex.metresPerUv) / ex.wrinkleTexels;
  const rt = look.redTint ?? DEFAULTS.redTint,
    wr = look.wrap ?? DEFAULTS.wrap;
  const uniforms = {
    emoWrinkles: { value: wrinkles },
    emoSplit: { value: new Vector2(ex.wrinkleSplit[0], ex.wrinkleSplit[1]) },
    emoWA_L: { value: new Vector4() },
    emoWA_R: { value: new Vector4() },
    emoWB_L: { value: new Vector4() },
    emoWB_R: { value: new Vector4() },
    emoTexel: { value: 1 / ex.wrinkleTexels },
    // slope = Δchannel × height / (2 texels); a channel's ±1 is ±127/127.5 of full height
    emoSlope: {
      value: ((look.wrinkleDepth ?? DEFAULTS.wrinkleDepth) * ex.wrinkleHeight) / (2 * texelMetres),
    },
    emoCavity: { value: look.cavity ?? DEFAULTS.cavity },
    emoRedTint: { value: new Vector3(rt[0], rt[1], rt[2]) },
    emoMottle: { value: look.mottle ?? DEFAULTS.mottle },
    emoWrap: { value: new Vector3(wr[0], wr[1], wr[2]) },
  };
  mat.onBeforeCompile = (shader) => {
    Object.assign(shader.uniforms, uniforms);
    shader.fragmentShader = shader.fragmentShader
      .replace('#include <common>', `#include <common>\n${SKIN_FRAGMENT_PARS}`)
      .replace('#include <color_fragment>', `#include <color_fragment>\n${SKIN_COLOR_FRAGMENT}`)
      .replace('#include <normal_fragment_maps>', () =>
        ShaderChunk.normal_fragment_maps.replace(SKIN_NORMAL_HOOK, SKIN_NORMAL_FRAGMENT),
      )
      .replace('#include <lights_physical_pars_fragment>', () => wrappedLightsChunk());
    // No environment sampling on the skin (its cost on SwiftShader: ./studio-environment.ts).
    shader.fragmentShader = withoutEnvironment(shader.fragmentShader);
  };
  mat.customProgramCacheKey = () => 'emoface-skin-3';
  mat.needsUpdate = true;
  mesh.material = mat;

  const weights = new Float32Array(WRINKLE_WEIGHT_COUNT);
  const { emoWA_L, emoWA_R, emoWB_L, emoWB_R } = uniforms;
  const rest = ex.wrinkleRest;
  if (rest !== undefined && rest.length !== WRINKLE_WEIGHT_COUNT)
    throw new Error(
      `extras.emoface.skin.wrinkleRest has ${rest.length} numbers; ${WRINKLE_WEIGHT_COUNT} are allowed (region-major, left then right)`,
    );
  const write = (w: Float32Array) => {
    if (rest) for (let i = 0; i < w.length; i++) w[i] = rest[i]! + (1 - rest[i]!) * w[i]!;
    // A = forehead, glabella, noseRoot, nasolabial; B = eyeCreases, chin (channels: skin-shader.ts).
    emoWA_L.value.set(w[0]!, w[2]!, w[4]!, w[6]!);
    emoWA_R.value.set(w[1]!, w[3]!, w[5]!, w[7]!);
    emoWB_L.value.set(w[8]!, w[10]!, 0, 0);
    emoWB_R.value.set(w[9]!, w[11]!, 0, 0);
  };
  write(weights);
  let on = true;
  return {
    mesh,
    plain,
    detailed: mat,
    weights,
    get detail() {
      return on;
    },
    setDetail(next) {
      on = next;
      mesh.material = on ? mat : plain;
    },
    update(field) {
      wrinkleWeights(field, weights);
      write(weights);
    },
  };
}

/**
 * Shows a head's detailed skin (wrinkles, pores, redness, roughness variation, wrap lighting; the
 * default) or, with `false`, the glb's plain vertex-colour material: the look before issue 14, for the
 * `flat` light preset. A no-op for heads without skin textures.
 */
export function setSkinDetail(head: { readonly skin?: SkinShading }, on: boolean): void {
  head.skin?.setDetail(on);
}
