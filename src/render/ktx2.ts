/**
 * KTX2 / Basis Universal textures (KHR_texture_basisu): three's KTX2Loader, its transcoding run in
 * `ktx2-worker.ts` — a same-origin worker script of the app, which the bundler emits beside the app's
 * JavaScript — instead of KTX2Loader's blob: worker. three's transcoder (emscripten embind) compiles its
 * bindings with `new Function`; a blob: worker gets the page's Content-Security-Policy, a worker from
 * its own URL the policy of its own response, so a server can allow that in this one script and keep
 * the page strict (`TRANSCODER_WORKER_CSP`, src/server/http.ts). Loaded by `decoders.ts` only for files
 * that use KTX2.
 */
import type { WebGLRenderer } from 'three';
import { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';

/** The one line for a page whose transcoder worker may not compile its bindings. */
export const KTX2_CSP_ERROR =
  "KTX2 textures (KHR_texture_basisu): the Content-Security-Policy of the transcoder's worker script (assets/ktx2-worker-….js) forbids 'unsafe-eval', which three's Basis Universal transcoder needs; serve that script with its own policy (docs/avatars.md, as the results server does), or use the file with WebP or PNG textures";

/** A new transcoder worker (the bundler emits `ktx2-worker.ts` as `assets/ktx2-worker-<hash>.js`). */
function transcoderWorker(): Worker {
  return new Worker(new URL('./ktx2-worker.ts', import.meta.url), {
    type: 'module',
    name: 'ktx2-transcoder',
  });
}

let evalProbe: Promise<boolean> | null = null;

/**
 * Whether the transcoder's worker may compile code (`new Function`): false when its script's response
 * carries a Content-Security-Policy without 'unsafe-eval', or when it cannot be loaded at all. The
 * worker is asked once, so that such a page fails in one line instead of never loading its textures.
 */
export function transcoderMayEval(): Promise<boolean> {
  evalProbe ??= new Promise<boolean>((resolve) => {
    try {
      const w = transcoderWorker();
      const done = (ok: boolean) => {
        w.terminate();
        resolve(ok);
      };
      w.onmessage = (e: MessageEvent<{ type?: string; eval?: boolean }>) => {
        if (e.data?.type === 'probe') done(e.data.eval === true);
      };
      w.onerror = () => done(false);
      w.postMessage({ type: 'probe' });
    } catch {
      resolve(false);
    }
  });
  return evalProbe;
}

/**
 * KTX2Loader whose pool runs `ktx2-worker.ts`. three's `init` still fetches the transcoder's wasm
 * (posted to each worker, as three does) and its JavaScript, which goes unused: the worker carries
 * its own copy of the same file.
 */
class WorkerKtx2Loader extends KTX2Loader {
  override init(): Promise<void> {
    if (!this.transcoderPending) {
      this.transcoderPending = super.init().then(() => {
        URL.revokeObjectURL(this.workerSourceURL); // three's blob: worker source, not used
        this.workerPool.setWorkerCreator(() => {
          const worker = transcoderWorker();
          const transcoderBinary = this.transcoderBinary!.slice(0);
          worker.postMessage({ type: 'init', config: this.workerConfig, transcoderBinary }, [
            transcoderBinary,
          ]);
          return worker;
        });
      });
    }
    return this.transcoderPending;
  }
}

/** No compressed format: KTX2Loader's RGBA8 fallback, before any renderer exists. */
const NO_GPU_FORMATS = { extensions: { has: () => false } } as unknown as WebGLRenderer;

let shared: KTX2Loader | null = null;
let detected = false;

/**
 * The page's one KTX2Loader (its transcoder workers are shared by every load).
 * @param path a folder holding three's `basis_transcoder.js` and `.wasm`, or null for the bundled
 *   transcoder in its same-origin worker. With a folder, three's own loader runs it in a blob: worker,
 *   which needs a page whose policy allows 'unsafe-eval'.
 * @param renderer the renderer whose GPU formats to transcode to, or null for RGBA8
 */
export function sharedKtx2Loader(path: string | null, renderer: WebGLRenderer | null): KTX2Loader {
  if (!shared) {
    shared = path ? new KTX2Loader().setTranscoderPath(path) : new WorkerKtx2Loader();
    shared.detectSupport(renderer ?? NO_GPU_FORMATS);
    detected = renderer !== null;
  } else if (renderer && !detected) {
    shared.detectSupport(renderer); // takes effect if no KTX2 file was transcoded yet
    detected = true;
  }
  return shared;
}
