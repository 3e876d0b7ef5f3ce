/**
 * Re-exports: fitting an ARKit avatar's face (src/engine/arkit-fit.ts) and writing its map file
 * (src/render/arkit.ts `arkitMapJson`). One implementation, used by `npm run retarget`, the rig editor
 * and the browser loader.
 */
export { fitArkitFace, type ArkitFit, type ArkitFitOptions } from '../engine/index.js';
export { arkitMapJson } from '../render/arkit.js';
