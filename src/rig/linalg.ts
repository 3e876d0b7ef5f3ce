/** Re-exports: the small dense linear algebra moved to src/engine/linalg.ts. */
export {
  boundedLeastSquares,
  gram,
  symmetricEigen,
  times,
  transposeTimes,
  type BoundedLsqOptions,
  type SymmetricEigen,
} from '../engine/linalg.js';
