/**
 * emoface engine: the method of Broekens, Qu & Brinkman, "Dynamic Facial Expression of Emotion Made Easy",
 * as pure TypeScript. Data, math and state only; the caller owns time and randomness.
 * @packageDocumentation
 */
export { EmofaceError } from './errors.js';
export {
  FEATURES,
  FEATURE_COUNT,
  FIELD_LENGTH,
  TABLE1_FRAME,
  createField,
  featureIndex,
  fieldToRecord,
  isFeatureName,
  toRendererFrame,
  type FeatureField,
  type FeatureName,
  type Vec3,
} from './features.js';
export { TABLE1, TABLE1_PROTOTYPES, table1Field, type Table1Prototype } from './prototypes.js';
export {
  BASIC_EXPRESSIONS,
  BASIC_TO_TABLE1,
  BLENDED_EXPRESSIONS,
  BLEND_WEIGHTS,
  EXPRESSION_ALIASES,
  EXPRESSION_IDS,
  ExpressionSet,
  createExpressionSet,
  defaultExpressions,
  expressionVectors,
  normaliseExpressionId,
  type BasicExpressionId,
  type ExpressionDefinition,
  type ExpressionId,
} from './expressions.js';
export { addScaled, blend, zeroJaw, type BlendOptions, type Intensities } from './blend.js';
export {
  PAPER_TIMING,
  breakpoints,
  envelope,
  resolveTiming,
  totalDuration,
  type Timing,
} from './envelope.js';
export {
  PAD_PROTOTYPES,
  createPadMapping,
  padToIntensities,
  requirePAD,
  type PAD,
  type PadMapping,
  type PadMappingOptions,
} from './pad.js';
export { EmotionModel, type EmotionModelEvent, type EmotionModelOptions } from './emotion-model.js';
export { createRng, hashSeed, type Rng } from './rng.js';
export {
  IDLE_REST,
  createIdle,
  type BlinkOptions,
  type GazeOptions,
  type HeadOptions,
  type Idle,
  type IdleOptions,
  type IdleState,
} from './idle.js';
export {
  WRINKLE_REGIONS,
  WRINKLE_SCALE_M,
  WRINKLE_WEIGHT_COUNT,
  wrinkleIndex,
  wrinkleWeights,
  type WrinkleRegion,
} from './wrinkles.js';
export {
  ARKIT_IDLE_SHAPES,
  ARKIT_MAP_FORMAT,
  ARKIT_SHAPES,
  applyArkitMap,
  arkitName,
  parseArkitMap,
  type ArkitMap,
} from './arkit.js';
export {
  ArkitAnchorError,
  anchorDeltas,
  locateArkitAnchors,
  type ArkitFace,
  type LocatedAnchor,
} from './arkit-anchors.js';
export {
  FIT_GAIN,
  FIT_SPARSITY,
  REPORT_GAINS,
  STILL_SHAPE,
  fitOf,
  solveRetarget,
  type ExpressionFit,
  type NamedField,
  type Retarget,
  type RetargetOptions,
} from './retarget.js';
export { fitArkitFace, type ArkitFit, type ArkitFitOptions } from './arkit-fit.js';
export { boundedLeastSquares, type BoundedLsqOptions } from './linalg.js';
