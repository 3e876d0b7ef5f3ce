/**
 * Socket occlusion of the eyeballs' ambient light. An eyeball sits in its socket: the brow, the lids and
 * the nose hide much of the sky from the exposed sclera, so it gets less of the hemisphere (ambient) light
 * than the open skin beside it. Shadow maps handle the key light; this handles the ambient, as an
 * ambient-occlusion factor on the eye material's indirect diffuse light (as glTF's occlusion texture
 * would, but constant over the eye). A factor of exactly 1 leaves the shading bit for bit as it was.
 */
import type { Material, Object3D } from 'three';

/** Name of the eyeball material in the heads pipeline's glb files (scripts/heads/head.ts). */
export const EYE_MATERIAL_NAME = 'Eye';

/** A shared uniform: the factor (0…1) on the eyeballs' ambient light; 1 = no occlusion. */
export interface EyeOcclusion {
  readonly uniform: { value: number };
}

const PATCHED = 'emofaceEyeOcclusion';

/**
 * Patches every eyeball material under `object` (by name, {@link EYE_MATERIAL_NAME}) to multiply its
 * indirect diffuse light by `occlusion.uniform.value`. Patching a material twice is a no-op; a head
 * without such a material is left alone.
 */
export function occludeEyes(object: Object3D, occlusion: EyeOcclusion): void {
  object.traverse((o) => {
    const m = (o as { material?: Material | Material[] }).material;
    for (const mat of Array.isArray(m) ? m : m ? [m] : []) {
      if (mat.name !== EYE_MATERIAL_NAME || mat.userData[PATCHED]) continue;
      mat.userData[PATCHED] = true;
      mat.onBeforeCompile = (shader) => {
        shader.uniforms['emoEyeAo'] = occlusion.uniform;
        shader.fragmentShader = shader.fragmentShader
          .replace('#include <common>', '#include <common>\nuniform float emoEyeAo;')
          .replace(
            '#include <aomap_fragment>',
            '#include <aomap_fragment>\nreflectedLight.indirectDiffuse *= emoEyeAo;',
          );
      };
      mat.customProgramCacheKey = () => 'emoface-eye-ao-1';
      mat.needsUpdate = true;
    }
  });
}
