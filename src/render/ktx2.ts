/**
 * KTX2 / Basis Universal textures (KHR_texture_basisu): three's KTX2Loader with its Basis transcoder
 * (`libs/basis/basis_transcoder.{js,wasm}`, found through `import.meta.url`, so the bundler emits them
 * as the app's own assets). Loaded by `decoders.ts` only for files that use KTX2.
 */
import type { WebGLRenderer } from 'three';
import { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';

/** The one line for a page whose policy stops the transcoder. */
export const KTX2_CSP_ERROR =
  "KTX2 textures (KHR_texture_basisu): this page's Content-Security-Policy forbids 'unsafe-eval', which three's Basis Universal transcoder needs; allow it in script-src, or use the file with WebP or PNG textures";

let evalProbe: Promise<boolean> | null = null;

/**
 * Whether a worker of this page may compile strings to code (`new Function`): false under a
 * Content-Security-Policy without 'unsafe-eval'. three's transcoder (emscripten embind) compiles its
 * bindings so, in a blob worker that gets the page's policy — where the main thread's answer can
 * differ, so a worker is asked. Asked once.
 */
export function workersMayEval(): Promise<boolean> {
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

/** No compressed format: KTX2Loader's RGBA8 fallback, before any renderer exists. */
const NO_GPU_FORMATS = { extensions: { has: () => false } } as unknown as WebGLRenderer;

let shared: KTX2Loader | null = null;
let detected = false;

/**
 * The page's one KTX2Loader (its transcoder workers are shared by every load).
 * @param path a folder holding the transcoder, or null for the bundled one
 * @param renderer the renderer whose GPU formats to transcode to, or null for RGBA8
 */
export function sharedKtx2Loader(path: string | null, renderer: WebGLRenderer | null): KTX2Loader {
  if (!shared) {
    shared = new KTX2Loader();
    if (path) shared.setTranscoderPath(path);
    shared.detectSupport(renderer ?? NO_GPU_FORMATS);
    detected = renderer !== null;
  } else if (renderer && !detected) {
    shared.detectSupport(renderer); // takes effect if no KTX2 file was transcoded yet
    detected = true;
  }
  return shared;
}
