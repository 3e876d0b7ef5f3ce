/// <reference types="vite/client" />
/**
 * The KTX2 transcoder's worker: three's Basis Universal transcoder (`libs/basis/basis_transcoder.js`,
 * emscripten embind) and three's own worker body (`KTX2Loader.BasisWorker`), as a same-origin script
 * of the app instead of KTX2Loader's blob: worker.
 *
 * Why: embind compiles its bindings with `new Function`. A blob: worker runs under the page's
 * Content-Security-Policy, which (on the results server) forbids that; a worker loaded from its own URL
 * runs under the policy of its own response, so the server gives this one script a policy that allows
 * eval inside this worker and nothing else (`TRANSCODER_WORKER_CSP`, src/server/http.ts). The page
 * keeps its strict policy.
 *
 * Speaks KTX2Loader's worker protocol (`init`, `transcode`; `ktx2.ts` creates it in KTX2Loader's pool),
 * plus `probe`: answers `{ type: 'probe', eval }`, whether this worker may compile code, so that a page
 * whose server gives this script no such policy fails in one line instead of never loading.
 */
import { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';
import transcoderSource from 'three/examples/jsm/libs/basis/basis_transcoder.js?raw';

/** What three's worker body reads as globals (KTX2Loader prepends them to its blob's text). */
interface BasisWorkerGlobals {
  _EngineFormat: unknown;
  _EngineType: unknown;
  _TranscoderFormat: unknown;
  _BasisFormat: unknown;
  BASIS: unknown;
}
const K = KTX2Loader as unknown as {
  EngineFormat: unknown;
  EngineType: unknown;
  TranscoderFormat: unknown;
  BasisFormat: unknown;
  BasisWorker: () => void;
};

const mayEval = (() => {
  try {
    return new Function('return true')() === true;
  } catch {
    return false;
  }
})();

self.addEventListener('message', (e: MessageEvent<{ type?: string }>) => {
  if (e.data?.type === 'probe') self.postMessage({ type: 'probe', eval: mayEval });
});

if (mayEval) {
  const globals: BasisWorkerGlobals = {
    _EngineFormat: K.EngineFormat,
    _EngineType: K.EngineType,
    _TranscoderFormat: K.TranscoderFormat,
    _BasisFormat: K.BasisFormat,
    // The transcoder is a classic script defining `var BASIS`; its text is part of this worker's bundle.
    BASIS: new Function(`${transcoderSource}\nreturn BASIS;`)(),
  };
  Object.assign(self, globals);
  K.BasisWorker();
}
