import { blend, envelope, type FeatureField, type Timing } from '../engine/index.js';

/** What one stimulus shows: an expression (or a blend) at a gain with a timing (seconds). */
export interface StimulusSpec {
  /** The expression id; with `blend`, only its name in the data. */
  readonly expression: string;
  /**
   * Optional blend weights by expression id (e.g. `{ joy: 0.5, angry: 0.5 }`, the paper's evil at 1): the
   * shown field is the weighted sum of the expressions times the envelope. Default `{ [expression]: 1 }`.
   */
  readonly blend?: Readonly<Record<string, number>>;
  /** Intensity gain (the paper: 2.4 high, 1.2 low). */
  readonly intensity: number;
  readonly timing: Timing;
}

/**
 * The stimulus clock shared by the study, the render command and the benchmarks: the feature field
 * `elapsed` seconds after the show started (neutral before 0 and after onset + hold + decay).
 * Writes into `out` (no allocation) and returns it.
 */
export function stimulusField(spec: StimulusSpec, elapsed: number, out: FeatureField): FeatureField {
  const k = envelope(elapsed, spec.intensity, spec.timing);
  if (k === 0) return blend({}, { out });
  if (!spec.blend) return blend({ [spec.expression]: k }, { out });
  const weights: Record<string, number> = {};
  for (const [id, w] of Object.entries(spec.blend)) weights[id] = w * k;
  return blend(weights, { out });
}

/** The middle of the hold phase, seconds after the start: where a still image shows the full expression. */
export function midHold(timing: Timing): number {
  return timing.onset + timing.hold / 2;
}
