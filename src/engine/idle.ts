import { EmofaceError } from './errors.js';
import { createRng, type Rng } from './rng.js';
import { requireFinite, requireNonNegative, requirePositive } from './validate.js';

/**
 * Idle state at one instant: plain numbers a renderer applies. Angles in radians, in the renderer's frame
 * (head looking along +z, +y up, +x the character's left).
 */
export interface IdleState {
  /** Eyelid closure, 0 open … 1 fully closed. */
  readonly blink: number;
  /** Eye rotation about +y; > 0 looks to the character's left (+x). */
  readonly eyeYaw: number;
  /** Eye rotation about +x; > 0 looks down. */
  readonly eyePitch: number;
  /** Head rotation about +y at the neck; > 0 turns to the character's left. */
  readonly headYaw: number;
  /** Head rotation about +x at the neck; > 0 nods down. */
  readonly headPitch: number;
  /** Head rotation about +z; > 0 tilts the top of the head to the character's right. */
  readonly headRoll: number;
}

/** The idle state with everything at rest. */
export const IDLE_REST: IdleState = Object.freeze({
  blink: 0,
  eyeYaw: 0,
  eyePitch: 0,
  headYaw: 0,
  headPitch: 0,
  headRoll: 0,
});

/** Blink parameters (seconds). */
export interface BlinkOptions {
  /** Mean time between blink starts. Default 2 s (the paper: "random periods of about 2 seconds"). */
  readonly meanInterval?: number;
  /** Shortest time between blink starts. Default 0.6 s. Intervals are min + exponential. */
  readonly minInterval?: number;
  /** Closing time. Default 0.07 s. */
  readonly close?: number;
  /** Time fully closed. Default 0.04 s. */
  readonly closed?: number;
  /** Opening time. Default 0.15 s. */
  readonly open?: number;
}

/** Gaze parameters. */
export interface GazeOptions {
  /** Eye yaw when looking left or right, radians. Default 0.2 (≈ 11°). */
  readonly amplitude?: number;
  /** Shortest and longest dwell on one target, seconds. Default 1 and 3.5. */
  readonly minDwell?: number;
  readonly maxDwell?: number;
  /** Saccade duration, seconds. Default 0.05. */
  readonly saccade?: number;
}

/** Head wobble parameters: slow sinusoids. */
export interface HeadOptions {
  /** Yaw amplitude (rad, default 0.05 ≈ 3°) and period (s, default 7). */
  readonly yawAmplitude?: number;
  readonly yawPeriod?: number;
  /** Roll amplitude (rad, default 0.02) and period (s, default 11). */
  readonly rollAmplitude?: number;
  readonly rollPeriod?: number;
  /** Pitch amplitude (rad, default 0.012) and period (s, default 13). */
  readonly pitchAmplitude?: number;
  readonly pitchPeriod?: number;
}

/** Options of {@link createIdle}. Each part can be switched off with `false`. */
export interface IdleOptions {
  /** Seed of the random schedule. Same seed → same motion. Default 1. */
  readonly seed?: number;
  readonly blink?: boolean | BlinkOptions;
  readonly gaze?: boolean | GazeOptions;
  readonly head?: boolean | HeadOptions;
}

/** Idle behaviour: a pure function of time for a seed. */
export interface Idle {
  /** The idle state `t` seconds after the start (t ≥ 0; any order of calls gives the same answers). */
  sample(t: number): IdleState;
  /** Blink start times (s) in [from, to), for inspection and statistics. */
  blinkTimes(from: number, to: number): number[];
}

const opt = <T extends object>(v: boolean | T | undefined): T | null =>
  v === false ? null : v === true || v === undefined ? ({} as T) : v;

/**
 * Idle motion of the paper's stimuli: blinks at random intervals of about 2 s, gaze shifts between
 * left, straight and right, and a slow left–right head wobble. Deterministic per seed; each part has its
 * own random stream, so switching one off does not change the others.
 *
 * @example const idle = createIdle({ seed: 7, head: false }); idle.sample(1.25).blink
 */
export function createIdle(options: IdleOptions = {}): Idle {
  const seed = requireFinite('seed', options.seed ?? 1);
  const blink = opt(options.blink);
  const gaze = opt(options.gaze);
  const head = opt(options.head);
  const blinks = blink ? blinkSchedule(createRng(seed ^ 0x9e3779b9), blink) : null;
  const gazes = gaze ? gazeSchedule(createRng(seed ^ 0x85ebca6b), gaze) : null;
  const headRng = createRng(seed ^ 0xc2b2ae35);
  const phases = [headRng(), headRng(), headRng()].map((u) => u * 2 * Math.PI);
  const h = head
    ? {
        ya: requireNonNegative('head.yawAmplitude', head.yawAmplitude ?? 0.05),
        yp: requirePositive('head.yawPeriod', head.yawPeriod ?? 7),
        ra: requireNonNegative('head.rollAmplitude', head.rollAmplitude ?? 0.02),
        rp: requirePositive('head.rollPeriod', head.rollPeriod ?? 11),
        pa: requireNonNegative('head.pitchAmplitude', head.pitchAmplitude ?? 0.012),
        pp: requirePositive('head.pitchPeriod', head.pitchPeriod ?? 13),
      }
    : null;
  return {
    sample(t) {
      requireNonNegative('t', t);
      const [eyeYaw, eyePitch] = gazes ? gazes.at(t) : [0, 0];
      return {
        blink: blinks ? blinks.at(t) : 0,
        eyeYaw,
        eyePitch,
        headYaw: h ? h.ya * Math.sin((2 * Math.PI * t) / h.yp + phases[0]!) : 0,
        headPitch: h ? h.pa * Math.sin((2 * Math.PI * t) / h.pp + phases[1]!) : 0,
        headRoll: h ? h.ra * Math.sin((2 * Math.PI * t) / h.rp + phases[2]!) : 0,
      };
    },
    blinkTimes(from, to) {
      return blinks ? blinks.times(from, to) : [];
    },
  };
}

/** Index of the last element ≤ t in a sorted array, or -1. */
function lastAtOrBefore(sorted: number[], t: number): number {
  let lo = 0;
  let hi = sorted.length - 1;
  let ans = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (sorted[mid]! <= t) {
      ans = mid;
      lo = mid + 1;
    } else hi = mid - 1;
  }
  return ans;
}

function blinkSchedule(rng: Rng, o: BlinkOptions) {
  const mean = requirePositive('blink.meanInterval', o.meanInterval ?? 2);
  const min = requireNonNegative('blink.minInterval', o.minInterval ?? 0.6);
  if (min >= mean)
    throw new EmofaceError(
      'blink.minInterval',
      min,
      `blink.minInterval must be below blink.meanInterval (${mean}), got ${min}`,
    );
  const close = requirePositive('blink.close', o.close ?? 0.07);
  const closed = requireNonNegative('blink.closed', o.closed ?? 0.04);
  const open = requirePositive('blink.open', o.open ?? 0.15);
  const starts: number[] = [];
  // The first blink comes one interval after the start (never before minInterval), like every later one.
  let next = min + -(mean - min) * Math.log(1 - rng());
  const extend = (t: number) => {
    while (next <= t + 1) {
      starts.push(next);
      next += min + -(mean - min) * Math.log(1 - rng());
    }
  };
  return {
    at(t: number): number {
      extend(t);
      const i = lastAtOrBefore(starts, t);
      if (i < 0) return 0;
      const dt = t - starts[i]!;
      if (dt < close) return dt / close;
      if (dt < close + closed) return 1;
      if (dt < close + closed + open) return 1 - (dt - close - closed) / open;
      return 0;
    },
    times(from: number, to: number): number[] {
      extend(to);
      return starts.filter((s) => s >= from && s < to);
    },
  };
}

function gazeSchedule(rng: Rng, o: GazeOptions) {
  const amp = requireNonNegative('gaze.amplitude', o.amplitude ?? 0.2);
  const minDwell = requirePositive('gaze.minDwell', o.minDwell ?? 1);
  const maxDwell = requirePositive('gaze.maxDwell', o.maxDwell ?? 3.5);
  const saccade = requirePositive('gaze.saccade', o.saccade ?? 0.05);
  if (maxDwell < minDwell)
    throw new EmofaceError(
      'gaze.maxDwell',
      maxDwell,
      `gaze.maxDwell must be ≥ gaze.minDwell (${minDwell}), got ${maxDwell}`,
    );
  // Targets: -1 right, 0 straight, +1 left. Start straight ahead.
  const times: number[] = [0];
  const yaw: number[] = [0];
  const pitch: number[] = [0];
  let side = 0;
  const extend = (t: number) => {
    while (times[times.length - 1]! <= t + 1) {
      const u = rng();
      side = side === 0 ? (u < 0.5 ? -1 : 1) : u < 0.7 ? 0 : -side;
      times.push(times[times.length - 1]! + minDwell + (maxDwell - minDwell) * rng());
      yaw.push(side * amp * (0.8 + 0.4 * rng()));
      pitch.push((rng() - 0.5) * 0.06);
    }
  };
  return {
    at(t: number): [number, number] {
      extend(t);
      const i = lastAtOrBefore(times, t);
      const k = Math.min(1, (t - times[i]!) / saccade);
      const s = k * k * (3 - 2 * k);
      const y0 = i > 0 ? yaw[i - 1]! : 0;
      const p0 = i > 0 ? pitch[i - 1]! : 0;
      return [y0 + (yaw[i]! - y0) * s, p0 + (pitch[i]! - p0) * s];
    },
  };
}
