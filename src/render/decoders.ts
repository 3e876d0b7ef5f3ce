/**
 * The decoders of compressed glTF files, all three's own, bundled with the app — nothing is fetched
 * from a CDN: meshopt (EXT_meshopt_compression; `meshopt_decoder.module.js`, an ES module), Draco
 * (KHR_draco_mesh_compression; three's `DRACO_GLTF_CONFIG` points at its wasm and wrapper beside
 * DRACOLoader through `import.meta.url`, so the bundler emits them as assets) and KTX2 / Basis Universal
 * textures (KHR_texture_basisu; `ktx2.ts`, a chunk of its own loaded for files that use KTX2, whose
 * KTX2Loader finds `libs/basis/basis_transcoder.{js,wasm}` the same way).
 * WebP textures (EXT_texture_webp) are decoded by the browser.
 */
import type { CompressedTexture, WebGLRenderer } from 'three';
import { DRACOLoader, DRACO_GLTF_CONFIG } from 'three/examples/jsm/loaders/DRACOLoader.js';
import type { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';

let draco: DRACOLoader | null = null;
let dracoPath: string | null = null;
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
}

/**
 * Tells the KTX2 transcoder which compressed texture formats the GPU takes (three's
 * `KTX2Loader.detectSupport`). `createFaceRenderer` and the editor view call it; the first renderer
 * wins. A KTX2 file read before any renderer exists is transcoded to plain RGBA8.
 */
export function detectTextureSupport(renderer: WebGLRenderer): void {
  ktx2Renderer ??= renderer;
}

/** three's meshopt decoder, for glTF-Transform too (`registerDependencies({ 'meshopt.decoder': … })`). */
export const meshoptDecoder = MeshoptDecoder;

let dracoModule: Promise<unknown> | null = null;

/** Runs a classic script from `src` (same-origin: a page's `script-src 'self'` allows it, no eval). */
function loadScript(src: string): Promise<void> {
  return new Promise((resolve, reject) => {
    const script = document.createElement('script');
    script.src = src;
    script.onload = () => resolve();
    script.onerror = () => reject(new Error(`cannot load the Draco decoder from ${src}`));
    document.head.append(script);
  });
}

/**
 * Draco's decoder module, for glTF-Transform in the rig editor
 * (`registerDependencies({ 'draco3d.decoder': await dracoDecoderModule() })`): the same files three's
 * DRACOLoader runs in its workers (`draco_wasm_wrapper.js` and `draco_decoder.wasm`, the bundled assets
 * or those of {@link setDracoDecoderPath}), on the page's own thread. The wrapper is a classic script,
 * loaded by a `<script>` element (it defines `DracoDecoderModule`), so no eval is needed. Loaded once.
 */
export function dracoDecoderModule(): Promise<unknown> {
  dracoModule ??= (async () => {
    const js = dracoPath ? `${dracoPath}draco_wasm_wrapper.js` : DRACO_GLTF_CONFIG.js;
    const wasm = dracoPath ? `${dracoPath}draco_decoder.wasm` : DRACO_GLTF_CONFIG.wasm;
    const [wasmBinary] = await Promise.all([
      fetch(wasm).then((r) => {
        if (!r.ok) throw new Error(`cannot load the Draco decoder from ${wasm}: HTTP ${r.status}`);
        return r.arrayBuffer();
      }),
      loadScript(js),
    ]);
    const create = (globalThis as { DracoDecoderModule?: (config: object) => unknown }).DracoDecoderModule;
    if (!create) throw new Error(`${js} did not define DracoDecoderModule`);
    // Wrapped: the emscripten module is thenable, which a Promise would try to unwrap.
    const { draco } = await new Promise<{ draco: unknown }>((resolve) => {
      create({ wasmBinary, onModuleLoaded: (draco: unknown) => resolve({ draco }) });
    });
    return draco;
  })();
  return dracoModule;
}

/** Adds the meshopt and (in a browser) Draco decoders to a loader; returns it. */
export function withDecoders(loader: GLTFLoader): GLTFLoader {
  loader.setMeshoptDecoder(MeshoptDecoder);
  if (typeof document !== 'undefined') {
    draco ??= new DRACOLoader().setDecoderPath(dracoPath ?? DRACO_GLTF_CONFIG);
    loader.setDRACOLoader(draco);
  }
  return loader;
}

/**
 * Adds the KTX2 loader (`ktx2.ts`, loaded now: only files that use KTX2 pay for it) to a loader.
 * @throws naming the page's Content-Security-Policy when it stops the transcoder (a file that cannot
 *   be transcoded fails whole: GLTFLoader would show the mesh without its texture)
 */
export async function withKtx2(loader: GLTFLoader): Promise<GLTFLoader> {
  return loader.setKTX2Loader(await ktx2Loader());
}

/** The page's KTX2Loader (`ktx2.ts`, loaded now), once its transcoder's worker is known to run. */
async function ktx2Loader() {
  const { KTX2_CSP_ERROR, sharedKtx2Loader, transcoderMayEval } = await import('./ktx2.js');
  if (!ktx2Path && !(await transcoderMayEval())) throw new Error(KTX2_CSP_ERROR);
  return sharedKtx2Loader(ktx2Path, ktx2Renderer);
}

/**
 * Transcodes one KTX2 image (the bytes of a `image/ktx2` glTF image) with the page's KTX2Loader, as
 * GLTFLoader does for a file's textures: for the rig editor's view.
 * @throws as {@link withKtx2}, or the transcoder's own error for bytes that are no KTX2 file
 */
export async function decodeKtx2(bytes: Uint8Array): Promise<CompressedTexture> {
  const loader = await ktx2Loader();
  const buffer = bytes.slice().buffer;
  return new Promise((resolve, reject) => loader.parse(buffer, resolve, reject));
}
