import { describe, expect, it } from 'vitest';
import { measureShow, phaseAt, type FrameSample } from '../../src/study/timing.js';

const SPEC = { onset: 0.4, hold: 0.3, decay: 0.3 };
/** Frames at a refresh interval, with the phase computed from the timestamp as the trial does. */
const frames = (
  hz: number,
  seconds: number,
  skip: (k: number) => boolean = () => false,
  offset = 0,
): FrameSample[] => {
  const out: FrameSample[] = [];
  const dt = 1000 / hz;
  for (let k = 0; k * dt <= seconds * 1000 + dt; k++) {
    if (k > 0 && skip(k)) continue;
    const ts = offset + k * dt;
    out.push({ ts, phase: phaseAt((ts - offset) / 1000, SPEC) });
  }
  return out;
};

describe('show timing from rAF timestamps', () => {
  it('at 60 Hz every phase is within one frame and nothing is dropped', () => {
    const m = measureShow(frames(60, 1.0, undefined, 12345.6), SPEC);
    expect(m.refreshHz).toBeCloseTo(60, 6);
    expect(m.droppedFrames).toBe(0);
    expect(Math.abs(m.onsetMs! - 400)).toBeLessThanOrEqual(1000 / 60);
    expect(Math.abs(m.holdMs! - 300)).toBeLessThanOrEqual(1000 / 60);
    expect(Math.abs(m.decayMs! - 300)).toBeLessThanOrEqual(1000 / 60);
    expect(m.totalMs).toBeCloseTo(1000, 6);
    expect(m.timingOk).toBe(true);
  });

  it('counts dropped frames and flags a show whose phase was off by more than one frame', () => {
    // Frames 20–32 never drawn (a stall of ~217 ms across the onset/hold boundary).
    const m = measureShow(
      frames(60, 1.0, (k) => k >= 20 && k <= 32),
      SPEC,
    );
    expect(m.droppedFrames).toBe(13);
    expect(m.timingOk).toBe(false);
    expect(m.onsetMs).toBeCloseTo(550, 6);
  });

  it('a show that never finished is not ok', () => {
    const m = measureShow(frames(60, 0.5).slice(0, 30), SPEC);
    expect(m.decayMs).toBeNull();
    expect(m.timingOk).toBe(false);
  });

  it('phases follow the spec', () => {
    expect([0, 0.39, 0.4, 0.69, 0.7, 0.99, 1.0].map((t) => phaseAt(t, SPEC))).toEqual([
      'onset',
      'onset',
      'hold',
      'hold',
      'decay',
      'decay',
      'done',
    ]);
  });
});
