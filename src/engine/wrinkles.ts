/**
 * Expression wrinkle weights from the feature field: how deep each wrinkle region of the skin shader is,
 * computed every frame from the current displacements only (never from expression names), so any blend,
 * intensity, PAD input or mood gets the creases its features imply.
 *
 * Each region has a drive `d` in metres, a non-negative sum of the feature movements that fold its skin
 * (each movement clipped at 0, so moving the other way never deepens the crease), and a weight
 * `1 − exp(−d / scale)`: 0 at neutral, strictly growing with its features, saturating below 1.
 */
import type { FeatureField } from './features.js';

/** The wrinkle regions, in the order of {@link wrinkleWeights}' output. */
export const WRINKLE_REGIONS = Object.freeze([
  /** Horizontal forehead lines: brows raised (inner 0.6, outer 0.4), per side. */
  'forehead',
  /** Vertical furrows between the brows: inner brows lowered or drawn together, per side. */
  'glabella',
  /** Horizontal lines across the nose root ("bunny lines"): nostrils raised; both sides alike. */
  'noseRoot',
  /** Nasolabial fold deepening: cheek and lip corner raised, per side. */
  'nasolabial',
  /** Crow's feet and lower-lid bulge: cheek (0.7) and lip corner (0.3) raised, per side. */
  'eyeCreases',
  /** Chin dimpling (mentalis): lower lip raised relative to the jaw; both sides alike. */
  'chin',
] as const);

/** One of {@link WRINKLE_REGIONS}. */
export type WrinkleRegion = (typeof WRINKLE_REGIONS)[number];

/** Length of a weights array: 2 sides × 6 regions = 12. */
export const WRINKLE_WEIGHT_COUNT = 2 * WRINKLE_REGIONS.length;

/**
 * Drive (m) at which a region's weight reaches 1 − 1/e ≈ 0.63. Chosen so that the paper's Table 1 at
 * gain 1.2 gives clearly visible creases and gain 2.4 nearly full ones.
 */
export const WRINKLE_SCALE_M: Readonly<Record<WrinkleRegion, number>> = Object.freeze({
  forehead: 0.005,
  glabella: 0.01,
  noseRoot: 0.005,
  nasolabial: 0.007,
  eyeCreases: 0.007,
  chin: 0.003,
});

/** Index of a region's left-side weight in {@link wrinkleWeights}' output; the right side is `+ 1`. */
export function wrinkleIndex(region: WrinkleRegion): number {
  const i = WRINKLE_REGIONS.indexOf(region);
  if (i < 0) throw new Error(`unknown wrinkle region "${region}"; known: ${WRINKLE_REGIONS.join(', ')}`);
  return 2 * i;
}

// Feature indices (FEATURES order) and axes of the packed field ([z, x, y], +y down).
const JAW = 0,
  NOSTRILS = 1,
  LIP_LOWER = 2, // left; right = +1
  LIP_CORNER = 6,
  CHEEK = 8,
  BROW_INNER = 14,
  BROW_OUTER = 16;
const X = 1,
  Y = 2;

const pos = (v: number) => (v > 0 ? v : 0);
const get = (field: ArrayLike<number>, feature: number, axis: number) => field[3 * feature + axis] ?? 0;
const weight = (drive: number, scale: number) => (drive > 0 ? 1 - Math.exp(-drive / scale) : 0);

/**
 * Computes the 12 wrinkle weights in [0, 1) from a feature field. Pure; allocates nothing when `out`
 * is given (the render hot path).
 *
 * Output layout: `out[2 * r]` is region r's weight on the character's left (+x), `out[2 * r + 1]` on the
 * right, r in {@link WRINKLE_REGIONS} order (see {@link wrinkleIndex}). The drives, in metres, with
 * "up" = −y of Table 1's frame and "inward" = towards the midline (−x on the left, +x on the right):
 * - forehead: 0.6 · up(BrowInner) + 0.4 · up(BrowOuter), per side;
 * - glabella: down(BrowInner) + inward(BrowInner), per side;
 * - noseRoot: up(Nostrils), both sides;
 * - nasolabial: 0.5 · up(Cheek) + 0.5 · up(LipCorner), per side;
 * - eyeCreases: 0.7 · up(Cheek) + 0.3 · up(LipCorner), per side;
 * - chin: mean of up(LipLowerLeft), up(LipLowerRight), less half the jaw's opening (down(Jaw)): a
 *   dropped jaw relaxes the mentalis; both sides.
 *
 * @param field 54 numbers, 18 features × `[z, x, y]`, metres, Table 1's frame (a {@link FeatureField});
 *   missing entries count as 0
 * @param out where to write; default a new Float64Array of {@link WRINKLE_WEIGHT_COUNT}
 * @returns `out`
 */
export function wrinkleWeights(
  field: FeatureField | ArrayLike<number>,
  out: Float64Array | Float32Array = new Float64Array(WRINKLE_WEIGHT_COUNT),
): Float64Array | Float32Array {
  const s = WRINKLE_SCALE_M;
  const lowerLipUp = 0.5 * (pos(-get(field, LIP_LOWER, Y)) + pos(-get(field, LIP_LOWER + 1, Y)));
  const chin = weight(pos(lowerLipUp - 0.5 * pos(get(field, JAW, Y))), s.chin);
  const nose = weight(pos(-get(field, NOSTRILS, Y)), s.noseRoot);
  for (let side = 0; side < 2; side++) {
    const inward = side === 0 ? -1 : 1; // +x is the character's left
    const innerUp = pos(-get(field, BROW_INNER + side, Y));
    const outerUp = pos(-get(field, BROW_OUTER + side, Y));
    const innerDown = pos(get(field, BROW_INNER + side, Y));
    const innerIn = pos(inward * get(field, BROW_INNER + side, X));
    const cheekUp = pos(-get(field, CHEEK + side, Y));
    const cornerUp = pos(-get(field, LIP_CORNER + side, Y));
    out[0 + side] = weight(0.6 * innerUp + 0.4 * outerUp, s.forehead);
    out[2 + side] = weight(innerDown + innerIn, s.glabella);
    out[4 + side] = nose;
    out[6 + side] = weight(0.5 * cheekUp + 0.5 * cornerUp, s.nasolabial);
    out[8 + side] = weight(0.7 * cheekUp + 0.3 * cornerUp, s.eyeCreases);
    out[10 + side] = chin;
  }
  return out;
}
