/**
 * emoface render core: the only code that imports three.js. Load a head, write engine output into it,
 * draw it. See docs/render.md.
 * @packageDocumentation
 */
export {
  BASIS_AXES,
  BASIS_TARGETS,
  BLINK_TARGETS,
  EXPRESSION_TARGETS,
  NODE_NAMES,
  REQUIRED_TARGETS,
} from './names.js';
export {
  HeadFormatError,
  bindHead,
  loadHead,
  type HeadPivots,
  type HeadRig,
  type LoadHeadOptions,
} from './head.js';
export {
  ARKIT_IDLE_SHAPES,
  ARKIT_MAP_FORMAT,
  ARKIT_SHAPES,
  applyArkitMap,
  arkitName,
  arkitMapJson,
  parseArkitMap,
  type ArkitMap,
  type ArkitMapFile,
} from './arkit.js';
export { bindArkitHead, type ArkitBinding, type AvatarBones } from './arkit-head.js';
export { sceneArkitFace, type SceneArkitFace } from './arkit-face.js';
export {
  ARKIT_MAP_CACHE,
  ARKIT_SOLVER_VERSION,
  arkitMapAtLoad,
  clearArkitMapCache,
  contentKey,
  type ArkitMapOrigin,
  type SolvedArkitMap,
} from './arkit-solve.js';
export {
  detectTextureSupport,
  meshoptDecoder,
  setDracoDecoderPath,
  setKtx2TranscoderPath,
} from './decoders.js';
export { attachSculpted, type SculptedBinding } from './sculpted.js';
export {
  DEFORMATIONS,
  SCULPTED_FORMAT,
  isDeformation,
  sculptedUrl,
  type Deformation,
} from './sculpted-format.js';
export {
  applyExpressionWeights,
  applyFeatureDisplacements,
  applyIdle,
  resetHead,
  type IdleInput,
} from './apply.js';
export {
  FIELD_OF_VIEW_DEG,
  PAPER_DISTANCES,
  VIEW_TARGET,
  VIEW_YAW,
  placeCamera,
  type ViewName,
  type ViewSpec,
} from './view.js';
export { createDefaultLights } from './lights.js';
export {
  DEFAULT_LIGHT,
  LIGHT_PRESETS,
  isLightPreset,
  parseLightPreset,
  type LightPresetName,
} from './light-preset.js';
export { STUDIO, createStudioLights } from './studio.js';
export { createLightRig, type LightRig } from './light.js';
export { loadSkinShading, setSkinDetail, type SkinLook, type SkinShading } from './skin.js';
export { createFaceRenderer, type FaceRenderer, type FaceRendererOptions } from './renderer.js';
export { createAnchorOverlay, type AnchorOverlay } from './overlay.js';
