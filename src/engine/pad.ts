import { EmofaceError } from './errors.js';
import { requireFinite, requirePositive } from './validate.js';

/** A point in PAD space: pleasure, arousal, dominance, each nominally in [−1, 1]. */
export type PAD = readonly [pleasure: number, arousal: number, dominance: number];

/**
 * PAD coordinates of the six basic expressions, the prototypes of factor mode.
 *
 * Sources: joy (OCC "joy"), sad (OCC "distress"), angry (OCC "anger") and afraid (OCC "fear") are the
 * values of Gebhard (2005), "ALMA — A Layered Model of Affect", AAMAS, Table 1, which maps OCC emotions to
 * PAD after Mehrabian (1996). ALMA has no surprise or disgust; `surprised` (0.40, 0.67, −0.13) and
 * `disgusted` (−0.60, 0.35, 0.11) are the values commonly cited from Russell & Mehrabian (1977),
 * "Evidence for a three-factor theory of emotions", J. Research in Personality 11. Check them against the
 * original before publishing results that depend on them, or pass your own prototypes to {@link padToIntensities}.
 */
export const PAD_PROTOTYPES: Readonly<Record<string, PAD>> = Object.freeze({
  joy: Object.freeze([0.4, 0.2, 0.1] as const),
  sad: Object.freeze([-0.4, -0.2, -0.5] as const),
  angry: Object.freeze([-0.51, 0.59, 0.25] as const),
  surprised: Object.freeze([0.4, 0.67, -0.13] as const),
  disgusted: Object.freeze([-0.6, 0.35, 0.11] as const),
  afraid: Object.freeze([-0.64, 0.6, -0.43] as const),
});

/** Options of {@link padToIntensities}. */
export interface PadMappingOptions {
  /** Prototype coordinates by expression id. Default {@link PAD_PROTOTYPES}. */
  readonly prototypes?: Readonly<Record<string, PAD>>;
  /**
   * Activation radius: distance between unit directions (chord length on the unit sphere) at which a
   * prototype's intensity reaches 0. Default 1, i.e. an angle of 60°.
   */
  readonly radius?: number;
}

/** Throws unless `pad` is three finite numbers. */
export function requirePAD(field: string, pad: unknown): PAD {
  if (!Array.isArray(pad) || pad.length !== 3) {
    throw new EmofaceError(
      field,
      pad,
      `${field} must be [pleasure, arousal, dominance], got ${JSON.stringify(pad)}`,
    );
  }
  return [
    requireFinite(`${field}[0] (pleasure)`, pad[0]),
    requireFinite(`${field}[1] (arousal)`, pad[1]),
    requireFinite(`${field}[2] (dominance)`, pad[2]),
  ];
}

/**
 * Factor mode: emotion intensities from the distance to the emotion prototypes in PAD space.
 *
 * For state s and prototype p: intensity = (‖s‖ / ‖p‖) × max(0, 1 − ‖ŝ − p̂‖ / radius), where ŝ and p̂ are
 * the unit directions. So the neutral state (0, 0, 0) expresses nothing, the prototype itself gives
 * intensity 1, twice the prototype gives 2 (geometric intensity, as in categorical mode), and states
 * between prototypes blend them, with weights falling linearly with the distance between directions.
 *
 * @returns intensity (a gain ≥ 0) per prototype id
 */
export function padToIntensities(pad: PAD, options: PadMappingOptions = {}): Record<string, number> {
  const s = requirePAD('pad', pad);
  const mapping = createPadMapping(options);
  const values = new Float64Array(mapping.ids.length);
  mapping.evaluate(s[0], s[1], s[2], values);
  return Object.fromEntries(mapping.ids.map((id, i) => [id, values[i]!]));
}

/** A validated, precomputed PAD → intensity mapping for hot loops (no allocation per call). */
export interface PadMapping {
  /** Prototype ids, in the order {@link PadMapping.evaluate} writes them. */
  readonly ids: readonly string[];
  /** Writes the intensity of each prototype for state (p, a, d) into `out[0 … ids.length − 1]`. */
  evaluate(p: number, a: number, d: number, out: Float64Array): void;
}

/** Validates prototypes and radius once; see {@link padToIntensities} for the formula. */
export function createPadMapping(options: PadMappingOptions = {}): PadMapping {
  const radius = requirePositive('radius', options.radius ?? 1);
  const prototypes = options.prototypes ?? PAD_PROTOTYPES;
  const ids = Object.keys(prototypes);
  const unit = new Float64Array(ids.length * 3);
  const norm = new Float64Array(ids.length);
  ids.forEach((id, i) => {
    const p = requirePAD(`prototypes.${id}`, prototypes[id]);
    const pn = Math.hypot(p[0], p[1], p[2]);
    if (!(pn > 0))
      throw new EmofaceError(`prototypes.${id}`, p, `PAD prototype ${id} must not be the origin (0, 0, 0)`);
    norm[i] = pn;
    unit[3 * i] = p[0] / pn;
    unit[3 * i + 1] = p[1] / pn;
    unit[3 * i + 2] = p[2] / pn;
  });
  return {
    ids,
    evaluate(p, a, d, out) {
      const sn = Math.hypot(p, a, d);
      for (let i = 0; i < ids.length; i++) {
        if (sn === 0) {
          out[i] = 0;
          continue;
        }
        const dist = Math.hypot(p / sn - unit[3 * i]!, a / sn - unit[3 * i + 1]!, d / sn - unit[3 * i + 2]!);
        out[i] = (sn / norm[i]!) * Math.max(0, 1 - dist / radius);
      }
    },
  };
}
