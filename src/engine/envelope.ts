import { requireFinite, requireNonNegative } from './validate.js';

/** Durations of an emotion event, in seconds. */
export interface Timing {
  /** Linear rise from the start level to the target. Default 0.4 s. */
  readonly onset: number;
  /** Flat at the target. Default 0.3 s. */
  readonly hold: number;
  /** Linear fall from the target to 0. Default 0.3 s. */
  readonly decay: number;
}

/**
 * The paper's timing: onset 0.4 s, hold 0.3 s, decay 0.3 s (1 s in all). For real use the paper
 * recommends longer hold and decay, so the whole expression takes 1–2 s.
 */
export const PAPER_TIMING: Timing = Object.freeze({ onset: 0.4, hold: 0.3, decay: 0.3 });

/** Validates a (partial) timing and fills the rest from {@link PAPER_TIMING}. */
export function resolveTiming(timing: Partial<Timing> = {}, field = 'timing'): Timing {
  return Object.freeze({
    onset: requireNonNegative(`${field}.onset`, timing.onset ?? PAPER_TIMING.onset),
    hold: requireNonNegative(`${field}.hold`, timing.hold ?? PAPER_TIMING.hold),
    decay: requireNonNegative(`${field}.decay`, timing.decay ?? PAPER_TIMING.decay),
  });
}

/** Total duration onset + hold + decay, seconds. */
export function totalDuration(timing: Timing): number {
  return timing.onset + timing.hold + timing.decay;
}

/**
 * Intensity of one event `t` seconds after its trigger: 0 before it; a linear ramp from `start` to
 * `target` during the onset; `target` during the hold; a linear ramp to 0 during the decay; 0 after.
 * Continuous in `t` (a zero-length phase is a jump only when its duration is 0).
 *
 * @param t seconds since the trigger (may be negative: before the trigger)
 * @param target intensity at the peak (a gain ≥ 0)
 * @param timing phase durations in seconds
 * @param start level the onset starts from (default 0; a re-trigger starts from the current level)
 */
export function envelope(t: number, target: number, timing: Timing = PAPER_TIMING, start = 0): number {
  requireFinite('t', t);
  const { onset, hold, decay } = timing;
  if (t < 0) return 0;
  if (t < onset) return start + (target - start) * (t / onset);
  if (t <= onset + hold) return target;
  const end = onset + hold + decay;
  if (t < end) return target * ((end - t) / decay);
  return 0;
}

/**
 * The times (seconds since the trigger) where an event's envelope changes slope: 0, end of onset,
 * end of hold, end of decay. Between consecutive breakpoints the envelope is linear.
 */
export function breakpoints(timing: Timing): [number, number, number, number] {
  return [0, timing.onset, timing.onset + timing.hold, timing.onset + timing.hold + timing.decay];
}
