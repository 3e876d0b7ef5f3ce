/**
 * The decoders of compressed glTF files, all from three's own examples/jsm/libs, bundled with the app:
 * meshopt (EXT_meshopt_compression, an ES module), Draco (KHR_draco_mesh_compression: a wasm served
 * by the app at `decoders/draco/`, see vite.config.ts). Nothing is fetched from a CDN. WebP textures
 * (EXT_texture_webp) are decoded by the browser.
 */
import { DRACOLoader } from 'three/examples/jsm/loaders/DRACOLoader.js';
import type { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';

let draco: DRACOLoader | null = null;

/**
 * Where the Draco decoder is served: `decoders/draco/` beside the page (default), or a path of yours
 * when you embed emoface elsewhere (copy three's `examples/jsm/libs/draco/gltf/` there).
 */
export let dracoDecoderPath = 'decoders/draco/';

/** Sets {@link dracoDecoderPath} (before the first Draco file is loaded). */
export function setDracoDecoderPath(path: string): void {
  dracoDecoderPath = path.endsWith('/') ? path : `${path}/`;
  draco?.setDecoderPath(dracoDecoderPath);
}

/** Adds the meshopt and (in a browser) Draco decoders to a loader; returns it. */
export function withDecoders(loader: GLTFLoader): GLTFLoader {
  loader.setMeshoptDecoder(MeshoptDecoder);
  if (typeof document !== 'undefined') {
    draco ??= new DRACOLoader().setDecoderPath(new URL(dracoDecoderPath, document.baseURI).href);
    loader.setDRACOLoader(draco);
  }
  return loader;
}
