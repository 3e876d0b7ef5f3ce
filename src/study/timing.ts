/**
 * Timing integrity of one show, measured from requestAnimationFrame timestamps.
 *
 * A show is played from rAF timestamps, never from frame counts: frame k shows the envelope at
 * `(ts_k − ts_0) / 1000` s. What reached the screen is therefore quantised to frames; this module measures
 * how long each phase actually lasted on screen and flags shows that were off by more than one frame.
 */

/** One drawn frame: its rAF timestamp (ms) and the phase the envelope was in. */
export interface FrameSample {
  readonly ts: number;
  readonly phase: 'onset' | 'hold' | 'decay' | 'done';
}

/** Measured timing of a show (milliseconds). */
export interface ShowTiming {
  readonly onsetMs: number | null;
  readonly holdMs: number | null;
  readonly decayMs: number | null;
  readonly totalMs: number | null;
  readonly frames: number;
  readonly droppedFrames: number;
  readonly refreshHz: number | null;
  readonly timingOk: boolean;
}

/** The phase of the envelope at `elapsed` seconds for a timing (seconds). */
export function phaseAt(
  elapsed: number,
  timing: { onset: number; hold: number; decay: number },
): FrameSample['phase'] {
  if (elapsed < timing.onset) return 'onset';
  if (elapsed < timing.onset + timing.hold) return 'hold';
  if (elapsed < timing.onset + timing.hold + timing.decay) return 'decay';
  return 'done';
}

/** Median of a non-empty list. */
function median(xs: readonly number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m]! : (s[m - 1]! + s[m]!) / 2;
}

/**
 * Measures a show from its frames. Each phase lasts from the first frame showing it to the first frame
 * showing the next phase (what a participant saw). The refresh interval is the median frame interval;
 * a frame interval longer than 1.5 refresh intervals counts the skipped refreshes as dropped frames.
 * `timingOk` is false when any phase differs from the spec by more than one refresh interval, or the
 * show did not reach its end.
 *
 * @param frames frames in drawing order, the first being the show's start
 * @param spec the protocol timing in seconds
 */
export function measureShow(
  frames: readonly FrameSample[],
  spec: { onset: number; hold: number; decay: number },
): ShowTiming {
  const n = frames.length;
  const intervals = frames.slice(1).map((f, i) => f.ts - frames[i]!.ts);
  const interval = intervals.length ? median(intervals) : null;
  const dropped = interval
    ? intervals.reduce((s, d) => s + (d > 1.5 * interval ? Math.round(d / interval) - 1 : 0), 0)
    : 0;
  const first = (phase: FrameSample['phase']) => frames.find((f) => f.phase === phase)?.ts ?? null;
  const t0 = n ? frames[0]!.ts : null;
  const tHold = first('hold');
  const tDecay = first('decay');
  const tDone = first('done');
  const span = (a: number | null, b: number | null) => (a !== null && b !== null ? b - a : null);
  const onsetMs = spec.onset > 0 ? span(t0, tHold ?? tDecay) : 0;
  const holdMs = spec.hold > 0 ? span(tHold, tDecay ?? tDone) : 0;
  const decayMs = spec.decay > 0 ? span(tDecay, tDone) : 0;
  const totalMs = span(t0, tDone);
  const tol = (interval ?? Infinity) + 1e-6;
  const ok = (m: number | null, s: number) => m !== null && Math.abs(m - s * 1000) <= tol;
  const timingOk =
    interval !== null &&
    ok(onsetMs, spec.onset) &&
    ok(holdMs, spec.hold) &&
    ok(decayMs, spec.decay) &&
    ok(totalMs, spec.onset + spec.hold + spec.decay);
  return {
    onsetMs,
    holdMs,
    decayMs,
    totalMs,
    frames: n,
    droppedFrames: dropped,
    refreshHz: interval ? 1000 / interval : null,
    timingOk,
  };
}
