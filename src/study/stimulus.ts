import { blend, envelope, type FeatureField, type Timing } from '../engine/index.js';

/** What one stimulus shows: an expression at a gain with a timing (seconds). */
export interface StimulusSpec {
  readonly expression: string;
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
  return blend(k === 0 ? {} : { [spec.expression]: k }, { out });
}

/** The middle of the hold phase, seconds after the start: where a still image shows the full expression. */
export function midHold(timing: Timing): number {
  return timing.onset + timing.hold / 2;
}
