/**
 * The decoders of compressed glTF files, all three's own, bundled with the app — nothing is fetched
 * from a CDN: meshopt (EXT_meshopt_compression; `meshopt_decoder.module.js`, an ES module), Draco
 * (KHR_draco_mesh_compression; three's `DRACO_GLTF_CONFIG` points at its wasm and wrapper beside
 * DRACOLoader through `import.meta.url`, so the bundler emits them as assets) and KTX2 / Basis Universal
 * textures (KHR_texture_basisu; KTX2Loader finds `libs/basis/basis_transcoder.{js,wasm}` the same way).
 * WebP textures (EXT_texture_webp) are decoded by the browser.
 */
import type { WebGLRenderer } from 'three';
import { DRACOLoader, DRACO_GLTF_CONFIG } from 'three/examples/jsm/loaders/DRACOLoader.js';
import type { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';

let draco: DRACOLoader | null = null;
let dracoPath: string | null = null;
let ktx2: KTX2Loader | null = null;
let ktx2Path: string | null = null;
/** The renderer whose GPU formats the KTX2 transcoder targets (the first one created). */
let ktx2Renderer: WebGLRenderer | null = null;

const folder = (path: string) => (path.endsWith('/') ? path : `${path}/`);

/**
 * Serves the Draco decoder from your own folder instead of the bundled assets (a folder holding
 * three's `examples/jsm/libs/draco/gltf/` files), for setups whose bundler does not emit
 * `new URL(…, import.meta.url)` assets.
 */
export function setDracoDecoderPath(path: string): void {
  dracoPath = folder(path);
  draco?.setDecoderPath(dracoPath);
}

/**
 * Serves the Basis Universal transcoder of KTX2 textures from your own folder instead of the bundled
 * assets (a folder holding three's `examples/jsm/libs/basis/basis_transcoder.js` and
 * `basis_transcoder.wasm`), for setups whose bundler does not emit `new URL(…, import.meta.url)`
 * assets. Call it before the first KTX2 file loads.
 */
export function setKtx2TranscoderPath(path: string): void {
  ktx2Path = folder(path);
  ktx2?.setTranscoderPath(ktx2Path);
}

/**
 * Tells the KTX2 transcoder which compressed texture formats the GPU takes (three's
 * `KTX2Loader.detectSupport`). `createFaceRenderer` and the editor view call it; the first renderer
 * wins. A KTX2 file read before any renderer exists is transcoded to plain RGBA8.
 */
export function detectTextureSupport(renderer: WebGLRenderer): void {
  if (ktx2Renderer) return;
  ktx2Renderer = renderer;
  ktx2?.detectSupport(renderer);
}

let evalProbe: Promise<boolean> | null = null;

/**
 * Whether a worker of this page may compile strings to code (`new Function`): false under a
 * Content-Security-Policy without 'unsafe-eval'. Asked of a blob worker, as KTX2Loader's transcoder
 * runs in one (a worker gets the page's policy; the main thread's answer can differ). Asked once.
 */
function workersMayEval(): Promise<boolean> {
  evalProbe ??= new Promise<boolean>((resolve) => {
    let url = '';
    try {
      const source =
        "let ok = false; try { ok = new Function('return true')() === true; } catch { ok = false; } postMessage(ok);";
      url = URL.createObjectURL(new Blob([source], { type: 'text/javascript' }));
      const w = new Worker(url);
      const done = (ok: boolean) => {
        w.terminate();
        URL.revokeObjectURL(url);
        resolve(ok);
      };
      w.onmessage = (e: MessageEvent) => done(e.data === true);
      w.onerror = () => done(false);
    } catch {
      if (url) URL.revokeObjectURL(url);
      resolve(false);
    }
  });
  return evalProbe;
}

/**
 * three's KTX2Loader, failing at once with one line where the page's Content-Security-Policy forbids
 * 'unsafe-eval': three's Basis Universal transcoder (emscripten embind) compiles its bindings with
 * `new Function` in its worker, which such a policy stops — without this the texture never arrives and
 * the load never ends.
 */
class Ktx2Loader extends KTX2Loader {
  /** Loads the transcoder (three's `init`, which `load` and `parse` both go through), after the check. */
  override init(): Promise<void> {
    return workersMayEval().then((ok) => {
      if (!ok) throw new Error(KTX2_CSP);
      return super.init();
    });
  }
}

const KTX2_CSP =
  "KTX2 textures (KHR_texture_basisu): this page's Content-Security-Policy forbids 'unsafe-eval', which three's Basis Universal transcoder needs; allow it in script-src, or use the file with WebP or PNG textures";

/** No compressed format: KTX2Loader's RGBA8 fallback. */
const NO_GPU_FORMATS = { extensions: { has: () => false } } as unknown as WebGLRenderer;

/** Adds the meshopt and (in a browser) Draco and KTX2 decoders to a loader; returns it. */
export function withDecoders(loader: GLTFLoader): GLTFLoader {
  loader.setMeshoptDecoder(MeshoptDecoder);
  if (typeof document !== 'undefined') {
    draco ??= new DRACOLoader().setDecoderPath(dracoPath ?? DRACO_GLTF_CONFIG);
    loader.setDRACOLoader(draco);
    if (!ktx2) {
      ktx2 = new Ktx2Loader();
      if (ktx2Path) ktx2.setTranscoderPath(ktx2Path);
      ktx2.detectSupport(ktx2Renderer ?? NO_GPU_FORMATS);
    }
    loader.setKTX2Loader(ktx2);
    // GLTFLoader shows a mesh without its texture when one fails; a KTX2 file that cannot be
    // transcoded here fails whole, before anything is built, with the one line above.
    loader.register((parser) => ({
      name: 'emoface_ktx2_check',
      beforeRoot: async () => {
        if ((parser.json as { extensionsUsed?: string[] }).extensionsUsed?.includes('KHR_texture_basisu'))
          if (!(await workersMayEval())) throw new Error(KTX2_CSP);
      },
    }));
  }
  return loader;
}
