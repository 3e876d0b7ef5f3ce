/**
 * The decoders of compressed glTF files, all three's own, bundled with the app — nothing is fetched
 * from a CDN: meshopt (EXT_meshopt_compression; `meshopt_decoder.module.js`, an ES module) and Draco
 * (KHR_draco_mesh_compression; three's `DRACO_GLTF_CONFIG` points at its wasm and wrapper beside
 * DRACOLoader through `import.meta.url`, so the bundler emits them as assets). WebP textures
 * (EXT_texture_webp) are decoded by the browser.
 */
import { DRACOLoader, DRACO_GLTF_CONFIG } from 'three/examples/jsm/loaders/DRACOLoader.js';
import type { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';

let draco: DRACOLoader | null = null;

/**
 * Serves the Draco decoder from your own folder instead of the bundled assets (a folder holding
 * three's `examples/jsm/libs/draco/gltf/` files), for setups whose bundler does not emit
 * `new URL(…, import.meta.url)` assets.
 */
export function setDracoDecoderPath(path: string): void {
  dracoPath = path.endsWith('/') ? path : `${path}/`;
  draco?.setDecoderPath(dracoPath);
}
let dracoPath: string | null = null;

/** Adds the meshopt and (in a browser) Draco decoders to a loader; returns it. */
export function withDecoders(loader: GLTFLoader): GLTFLoader {
  loader.setMeshoptDecoder(MeshoptDecoder);
  if (typeof document !== 'undefined') {
    draco ??= new DRACOLoader().setDecoderPath(dracoPath ?? DRACO_GLTF_CONFIG);
    loader.setDRACOLoader(draco);
  }
  return loader;
}
