/**
 * ARKit retargeting, solved once per avatar: a linear map from the engine's 54 feature displacements
 * to the avatar's ARKit weights, fitted against the avatar's own deltas at the 18 anchors.
 *
 * For each training expression (the six basic ones) at the paper's highest gain (2.4), the weights are
 * the bounded least-squares fit `min ‖A w − g·f‖²`, `0 ≤ w ≤ 1` (A: 54 × shapes, the deltas at the
 * anchors). The map reproduces those weights per unit intensity exactly on the span of the training
 * fields, so every blend of them at gains up to 2.4 stays within [0, 1]; off that span (user-defined
 * fields) it is the ridge pseudo-inverse of A. Per frame `applyArkitMap` (src/engine/arkit.ts) is a
 * shapes × 54 product. Pure: no three.js, no DOM.
 */
import { FEATURES, FIELD_LENGTH, type FeatureField } from './features.js';
import { applyArkitMap, type ArkitMap } from './arkit.js';
import { boundedLeastSquares, gram, symmetricEigen, times } from './linalg.js';

/** The paper's stimuli used gains 1.2 and 2.4; the fit is made at the higher one. */
export const FIT_GAIN = 2.4;
/**
 * Default sparsity of the fit: a shape is used only where it pulls at least 5 % as hard as the most
 * useful one, so an expression is made of few shapes, not of antagonists cancelling (mouthLeft with
 * mouthRight).
 */
export const FIT_SPARSITY = 0.05;
/** Gains at which the fit is reported. */
export const REPORT_GAINS: readonly number[] = Object.freeze([1.2, 2.4]);
/** A shape that moves no anchor component by more than this (m) is reported as moving no anchor. */
export const STILL_SHAPE = 1e-5;

/** An expression to train or report on: its field at intensity 1 (Table 1 frame, m). */
export interface NamedField {
  readonly id: string;
  readonly field: FeatureField | ArrayLike<number>;
}

/** How well the map realises one expression at one gain. */
export interface ExpressionFit {
  readonly id: string;
  readonly gain: number;
  /** Largest anchor displacement asked for (mm). */
  readonly targetMm: number;
  /** Largest distance at an anchor between the displacement asked for and the one reached (mm). */
  readonly maxResidualMm: number;
  /** Root mean square of the 18 anchor distances (mm). */
  readonly rmsResidualMm: number;
  /** Anchor with the largest residual. */
  readonly worstFeature: string;
  /** Shapes whose weight reached 1 (the shape cannot go further). */
  readonly saturated: readonly string[];
}

/** The solved retargeting of one avatar. */
export interface Retarget {
  readonly map: ArkitMap;
  /** Numerical rank of A (at most min(54, shapes)). */
  readonly rank: number;
  /** Shapes that move no anchor at all (they cannot help). */
  readonly stillShapes: readonly string[];
  /** Feature components (`Jaw.z`, Table 1 frame) that no shape moves: unreachable. */
  readonly unreachable: readonly string[];
  readonly fits: readonly ExpressionFit[];
}

/** Options of {@link solveRetarget}. */
export interface RetargetOptions {
  /** Fit gain (default {@link FIT_GAIN}). */
  readonly gain?: number;
  /** Relative ridge for the pseudo-inverse off the training span (default 1e-3). */
  readonly ridge?: number;
  /** Sparsity of each expression's weights (see `boundedLeastSquares`, default {@link FIT_SPARSITY}). */
  readonly sparsity?: number;
  /** Expressions to report (default: the training ones). */
  readonly report?: readonly NamedField[];
}

const COMPONENTS = ['z', 'x', 'y'] as const;

/** Moore–Penrose pseudo-inverse of the rows × cols matrix f (cols × rows), by the eigen-decomposition of fᵀf. */
function pseudoInverse(f: Float64Array, rows: number, cols: number, ridge = 0): Float64Array {
  const { values, vectors } = symmetricEigen(gram(f, rows, cols), cols);
  const top = values[0] ?? 0;
  const out = new Float64Array(cols * rows);
  for (let e = 0; e < cols; e++) {
    const l = values[e]!;
    if (ridge === 0 && l <= 1e-10 * top) continue;
    const inv = 1 / (l + ridge * (top || 1));
    if (!Number.isFinite(inv) || l <= 0) continue;
    // out += inv · v_e (f v_e)ᵀ
    const ve = Float64Array.from({ length: cols }, (_, i) => vectors[i * cols + e]!);
    const fv = times(f, rows, cols, ve);
    for (let i = 0; i < cols; i++) {
      const s = inv * ve[i]!;
      if (s === 0) continue;
      for (let r = 0; r < rows; r++) out[i * rows + r]! += s * fv[r]!;
    }
  }
  return out;
}

/**
 * Solves the map.
 * @param shapes names of A's columns
 * @param a 54 × shapes row-major, the deltas at the anchors (arkit-anchors.ts `anchorDeltas`)
 * @param train expressions the weights are fitted on (intensity 1)
 */
export function solveRetarget(
  shapes: readonly string[],
  a: Float64Array,
  train: readonly NamedField[],
  options: RetargetOptions = {},
): Retarget {
  const n = shapes.length;
  if (a.length !== FIELD_LENGTH * n)
    throw new Error(`retarget: A has ${a.length} numbers, expected 54 × ${n} shapes = ${FIELD_LENGTH * n}`);
  if (train.length === 0) throw new Error('retarget: no training expressions');
  const gain = options.gain ?? FIT_GAIN;

  // Rank and what cannot move.
  const { values } = symmetricEigen(gram(a, FIELD_LENGTH, n), n);
  const top = values[0] ?? 0;
  const rank = top > 0 ? values.filter((l) => l > 1e-8 * top).length : 0;
  const stillShapes = shapes.filter((_, k) => {
    for (let r = 0; r < FIELD_LENGTH; r++) if (Math.abs(a[r * n + k]!) > STILL_SHAPE) return false;
    return true;
  });
  const unreachable: string[] = [];
  for (let r = 0; r < FIELD_LENGTH; r++) {
    let moved = false;
    for (let k = 0; k < n; k++) if (Math.abs(a[r * n + k]!) > STILL_SHAPE) moved = true;
    if (!moved) unreachable.push(`${FEATURES[Math.floor(r / 3)]}.${COMPONENTS[r % 3]}`);
  }

  // Bounded weights per training expression, per unit intensity: W (n × m).
  const m = train.length;
  const F = new Float64Array(FIELD_LENGTH * m);
  const W = new Float64Array(n * m);
  train.forEach((t, j) => {
    const b = Float64Array.from({ length: FIELD_LENGTH }, (_, r) => gain * (t.field[r] ?? 0));
    for (let r = 0; r < FIELD_LENGTH; r++) F[r * m + j] = t.field[r] ?? 0;
    const { x } = boundedLeastSquares(a, FIELD_LENGTH, n, b, { l1: options.sparsity ?? FIT_SPARSITY });
    for (let k = 0; k < n; k++) W[k * m + j] = x[k]! / gain;
  });

  // M = W F⁺ + G (I − F F⁺), G the ridge pseudo-inverse of A.
  const Fp = pseudoInverse(F, FIELD_LENGTH, m); // m × 54
  const G = pseudoInverse(a, FIELD_LENGTH, n, options.ridge ?? 1e-3); // n × 54
  const P = new Float64Array(FIELD_LENGTH * FIELD_LENGTH); // F F⁺
  for (let r = 0; r < FIELD_LENGTH; r++)
    for (let c = 0; c < FIELD_LENGTH; c++) {
      let s = 0;
      for (let j = 0; j < m; j++) s += F[r * m + j]! * Fp[j * FIELD_LENGTH + c]!;
      P[r * FIELD_LENGTH + c] = s;
    }
  const matrix = new Float64Array(n * FIELD_LENGTH);
  for (let k = 0; k < n; k++)
    for (let c = 0; c < FIELD_LENGTH; c++) {
      let s = 0;
      for (let j = 0; j < m; j++) s += W[k * m + j]! * Fp[j * FIELD_LENGTH + c]!;
      let gp = G[k * FIELD_LENGTH + c]!;
      for (let r = 0; r < FIELD_LENGTH; r++) gp -= G[k * FIELD_LENGTH + r]! * P[r * FIELD_LENGTH + c]!;
      matrix[k * FIELD_LENGTH + c] = s + gp;
    }
  const map: ArkitMap = { shapes: [...shapes], matrix };

  const fits: ExpressionFit[] = [];
  for (const e of options.report ?? train) for (const g of REPORT_GAINS) fits.push(fitOf(map, a, e, g));
  return { map, rank, stillShapes, unreachable, fits };
}

/** Evaluates the map on one expression at one gain (see {@link ExpressionFit}). */
export function fitOf(map: ArkitMap, a: Float64Array, e: NamedField, gain: number): ExpressionFit {
  const n = map.shapes.length;
  const target = Float64Array.from({ length: FIELD_LENGTH }, (_, r) => gain * (e.field[r] ?? 0));
  const w = new Float64Array(n);
  applyArkitMap(map, target, w);
  const reached = times(a, FIELD_LENGTH, n, w);
  let max = 0,
    sum = 0,
    worst = 0,
    targetMax = 0;
  for (let i = 0; i < FEATURES.length; i++) {
    const d = Math.hypot(
      reached[3 * i]! - target[3 * i]!,
      reached[3 * i + 1]! - target[3 * i + 1]!,
      reached[3 * i + 2]! - target[3 * i + 2]!,
    );
    targetMax = Math.max(targetMax, Math.hypot(target[3 * i]!, target[3 * i + 1]!, target[3 * i + 2]!));
    sum += d * d;
    if (d > max) {
      max = d;
      worst = i;
    }
  }
  return {
    id: e.id,
    gain,
    targetMm: round3(targetMax * 1000),
    maxResidualMm: round3(max * 1000),
    rmsResidualMm: round3(Math.sqrt(sum / FEATURES.length) * 1000),
    worstFeature: FEATURES[worst]!,
    saturated: map.shapes.filter((_, k) => w[k]! >= 1 - 1e-6),
  };
}

const round3 = (x: number) => Math.round(x * 1000) / 1000;
