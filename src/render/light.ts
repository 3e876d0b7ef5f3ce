/**
 * `createLightRig`: applies a light preset ({@link LightPresetName}) to one renderer and scene — the
 * lights, shadows and tone mapping. `flat` reproduces the original look exactly; `studio` is the portrait
 * light of ./studio.ts.
 */
import {
  NeutralToneMapping,
  type Texture,
  PCFShadowMap,
  type Group,
  type Material,
  type Object3D,
  type Scene,
  type WebGLRenderer,
} from 'three';
import { DEFAULT_LIGHT, parseLightPreset, type LightPresetName } from './light-preset.js';
import { occludeEyes, type EyeOcclusion } from './eye-occlusion.js';
import { createDefaultLights } from './lights.js';
import { STUDIO, createStudioLights } from './studio.js';
import { ENVIRONMENT_SCALE, createStudioEnvironment, specularOnlyEnvironment } from './studio-environment.js';

/** The light of one renderer and scene. */
export interface LightRig {
  /** The preset in use. */
  readonly preset: LightPresetName;
  /** Switches the preset (materials recompile on the next frame). @throws Error for an unknown name. */
  set(preset: LightPresetName): void;
  /**
   * Marks `object`'s meshes as casting and receiving shadows (only the studio key casts any) and gives its
   * eyeballs the studio's socket occlusion of the ambient ({@link occludeEyes}).
   */
  prepare(object: Object3D): void;
  /** Rebuilds the lights and their shadow maps (call after the WebGL context was restored). */
  restore(): void;
  /** Removes the lights and frees their shadow maps. */
  dispose(): void;
}

/** Creates the light rig on `renderer` and `scene` with `preset` (default `'studio'`). */
export function createLightRig(
  renderer: WebGLRenderer,
  scene: Scene,
  preset: LightPresetName = DEFAULT_LIGHT,
): LightRig {
  let current: LightPresetName = parseLightPreset(preset);
  let lights: Group | null = null;
  // One light group per preset, made on first use and kept, so that switching back and forth (several
  // views with different presets on one renderer) allocates nothing.
  const groups = new Map<LightPresetName, Group>();
  // The eyeballs' socket occlusion of the ambient: studio only (1, no change, in flat).
  const eyes: EyeOcclusion = { uniform: { value: 1 } };
  const prepared = new WeakSet<Object3D>();
  // The studio's environment for speculars (./studio-environment.ts), made on first use.
  let environment: Texture | null = null;

  const apply = () => {
    if (lights) scene.remove(lights);
    const studio = current === 'studio';
    lights = groups.get(current) ?? (studio ? createStudioLights() : createDefaultLights());
    groups.set(current, lights);
    scene.add(lights);
    if (studio) environment ??= createStudioEnvironment();
    scene.environment = studio ? environment : null;
    scene.environmentIntensity = ENVIRONMENT_SCALE * STUDIO.environmentIntensity;
    renderer.toneMapping = NeutralToneMapping;
    renderer.toneMappingExposure = studio ? STUDIO.exposure : 1;
    eyes.uniform.value = studio ? STUDIO.eyeAmbientOcclusion : 1;
    renderer.shadowMap.enabled = studio;
    renderer.shadowMap.type = PCFShadowMap;
    renderer.shadowMap.needsUpdate = true;
  };
  apply();

  return {
    get preset() {
      return current;
    },
    set(next) {
      const p = parseLightPreset(next);
      if (p === current) return;
      current = p;
      apply();
      // Shadow use is part of each material's program; make them recompile.
      scene.traverse((o) => {
        const m = (o as { material?: { needsUpdate: boolean } | { needsUpdate: boolean }[] }).material;
        for (const x of Array.isArray(m) ? m : m ? [m] : []) x.needsUpdate = true;
      });
    },
    prepare(object) {
      // Called on every setHead (each view, each frame in <emoface-head>); the work is needed once.
      if (prepared.has(object)) return;
      prepared.add(object);
      object.traverse((o) => {
        if ((o as { isMesh?: boolean }).isMesh) o.castShadow = o.receiveShadow = true;
      });
      occludeEyes(object, eyes);
      environmentSpecularOnly(object);
    },
    restore() {
      if (lights) scene.remove(lights);
      lights = null;
      environment?.dispose();
      environment = null;
      for (const g of groups.values()) disposeShadows(g);
      groups.clear();
      apply();
    },
    dispose() {
      if (lights) scene.remove(lights);
      lights = null;
      scene.environment = null;
      environment?.dispose();
      environment = null;
      for (const g of groups.values()) disposeShadows(g);
      groups.clear();
    },
  };
}

const SPECULAR_ONLY = 'emofaceSpecularOnlyEnvironment';

/**
 * Makes the environment light only the speculars of every MeshStandardMaterial under `object`
 * ({@link specularOnlyEnvironment}), after any patch the material already has; the detailed skin
 * material does the same in its own patch (./skin.ts), as it may not be on the mesh yet. Idempotent.
 */
function environmentSpecularOnly(object: Object3D): void {
  object.traverse((o) => {
    const m = (o as { material?: Material | Material[] }).material;
    for (const mat of Array.isArray(m) ? m : m ? [m] : []) {
      if (!(mat as { isMeshStandardMaterial?: boolean }).isMeshStandardMaterial) continue;
      if (mat.userData[SPECULAR_ONLY] || mat.name === 'SkinDetailed') continue;
      mat.userData[SPECULAR_ONLY] = true;
      const before = mat.onBeforeCompile.bind(mat);
      const key = mat.customProgramCacheKey.bind(mat);
      mat.onBeforeCompile = (shader, renderer) => {
        before(shader, renderer);
        shader.fragmentShader = specularOnlyEnvironment(shader.fragmentShader);
      };
      mat.customProgramCacheKey = () => `${key()}|emoface-specular-env-1`;
      mat.needsUpdate = true;
    }
  });
}

/** Frees the shadow maps of a light group's lights. */
function disposeShadows(group: Group): void {
  for (const l of group.children) (l as { shadow?: { dispose(): void } }).shadow?.dispose();
}
