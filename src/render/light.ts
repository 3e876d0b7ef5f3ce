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
  type Object3D,
  type Scene,
  type WebGLRenderer,
} from 'three';
import { DEFAULT_LIGHT, parseLightPreset, type LightPresetName } from './light-preset.js';
import { occludeEyes, type EyeOcclusion } from './eye-occlusion.js';
import { createDefaultLights } from './lights.js';
import { STUDIO, createStudioLights } from './studio.js';
import { createStudioEnvironment } from './studio-environment.js';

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
    scene.environmentIntensity = STUDIO.environmentIntensity;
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

/** Frees the shadow maps of a light group's lights. */
function disposeShadows(group: Group): void {
  for (const l of group.children) (l as { shadow?: { dispose(): void } }).shadow?.dispose();
}
