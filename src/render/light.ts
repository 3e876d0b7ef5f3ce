/**
 * `createLightRig`: applies a light preset ({@link LightPresetName}) to one renderer and scene — the
 * lights, the image-based environment (on glossy materials), shadows and tone mapping. `flat` reproduces the original look
 * exactly; `studio` is the portrait light of ./studio.ts.
 */
import {
  NeutralToneMapping,
  PCFShadowMap,
  PMREMGenerator,
  type Group,
  type MeshStandardMaterial,
  type Object3D,
  type Scene,
  type Texture,
  type WebGLRenderer,
} from 'three';
import { RoomEnvironment } from 'three/examples/jsm/environments/RoomEnvironment.js';
import { DEFAULT_LIGHT, parseLightPreset, type LightPresetName } from './light-preset.js';
import { createDefaultLights } from './lights.js';
import { STUDIO, createStudioLights } from './studio.js';

/** The light of one renderer and scene. */
export interface LightRig {
  /** The preset in use. */
  readonly preset: LightPresetName;
  /** Switches the preset (materials recompile on the next frame). @throws Error for an unknown name. */
  set(preset: LightPresetName): void;
  /** Marks `object`'s meshes as casting and receiving shadows (only the studio key casts any). */
  prepare(object: Object3D): void;
  /** Rebuilds the environment (call after the WebGL context was restored: render targets are lost). */
  restore(): void;
  /** Removes the lights and frees the environment. */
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
  let environment: Texture | null = null;
  /** Glossy materials of the prepared heads: they reflect the environment in studio light. */
  const glossy = new Set<MeshStandardMaterial>();

  const studioEnvironment = (): Texture => {
    if (!environment) {
      const pmrem = new PMREMGenerator(renderer);
      const room = new RoomEnvironment();
      environment = pmrem.fromScene(room, 0.04).texture;
      room.dispose();
      pmrem.dispose();
    }
    return environment;
  };

  const apply = () => {
    if (lights) scene.remove(lights);
    const studio = current === 'studio';
    lights = studio ? createStudioLights() : createDefaultLights();
    scene.add(lights);
    renderer.toneMapping = NeutralToneMapping;
    renderer.toneMappingExposure = studio ? STUDIO.exposure : 1;
    renderer.shadowMap.enabled = studio;
    renderer.shadowMap.type = PCFShadowMap;
    renderer.shadowMap.needsUpdate = true;
    for (const m of glossy) setEnvironment(m);
  };
  const setEnvironment = (m: MeshStandardMaterial) => {
    const env = current === 'studio' ? studioEnvironment() : null;
    if (m.envMap === env) return;
    m.envMap = env;
    m.envMapIntensity = STUDIO.environment.intensity;
    m.needsUpdate = true;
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
    restore() {
      environment?.dispose();
      environment = null;
      apply();
    },
    prepare(object) {
      object.traverse((o) => {
        if (!(o as { isMesh?: boolean }).isMesh) return;
        o.castShadow = o.receiveShadow = true;
        const materials = (o as { material?: unknown }).material;
        for (const m of (Array.isArray(materials) ? materials : [materials]) as MeshStandardMaterial[]) {
          if (m?.isMeshStandardMaterial && m.roughness < STUDIO.environment.maxRoughness) {
            glossy.add(m);
            setEnvironment(m);
          }
        }
      });
    },
    dispose() {
      for (const m of glossy) m.envMap = null;
      glossy.clear();
      if (lights) scene.remove(lights);
      lights = null;
      environment?.dispose();
      environment = null;
    },
  };
}
