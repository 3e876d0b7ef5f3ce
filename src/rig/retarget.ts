/** Re-exports: the ARKit retargeting solver moved to src/engine/retarget.ts (pure maths the renderer also calls). */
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
} from '../engine/index.js';
