/** Re-exports: locating the anchors on an ARKit face moved to src/engine/arkit-anchors.ts. */
export {
  ArkitAnchorError,
  anchorDeltas,
  locateArkitAnchors,
  type ArkitFace,
  type LocatedAnchor,
} from '../engine/index.js';
