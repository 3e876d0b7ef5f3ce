import { describe, expect, it } from 'vitest';
import {
  EmofaceError,
  PAPER_TIMING,
  breakpoints,
  envelope,
  resolveTiming,
  totalDuration,
} from '../../src/engine/index.js';

describe('onset / hold / decay envelope', () => {
  it("uses the paper's 0.4 / 0.3 / 0.3 s by default", () => {
    expect(PAPER_TIMING).toEqual({ onset: 0.4, hold: 0.3, decay: 0.3 });
    expect(totalDuration(PAPER_TIMING)).toBeCloseTo(1, 15);
    expect(breakpoints(PAPER_TIMING)).toEqual([0, 0.4, 0.7, 1.0]);
  });

  it('is 0 before the trigger, reaches the target at 0.4 s, is flat to 0.7 s and 0 at 1.0 s', () => {
    expect(envelope(-0.01, 0.3)).toBe(0);
    expect(envelope(0, 0.3)).toBe(0);
    expect(envelope(0.2, 0.3)).toBeCloseTo(0.15, 15);
    expect(envelope(0.4, 0.3)).toBe(0.3);
    expect(envelope(0.55, 0.3)).toBe(0.3);
    expect(envelope(0.7, 0.3)).toBe(0.3);
    expect(envelope(0.85, 0.3)).toBeCloseTo(0.15, 15);
    expect(envelope(1.0, 0.3)).toBe(0);
    expect(envelope(5, 0.3)).toBe(0);
  });

  it('is linear in each phase and continuous everywhere (no jump larger than the slope allows)', () => {
    const dt = 1e-4;
    let prev = envelope(0, 1);
    for (let t = dt; t <= 1.2; t += dt) {
      const v = envelope(t, 1);
      expect(Math.abs(v - prev)).toBeLessThanOrEqual(dt / 0.3 + 1e-9);
      prev = v;
    }
    // Linear: midpoints equal the mean of the ends within each phase.
    expect(envelope(0.1, 1) + envelope(0.3, 1)).toBeCloseTo(2 * envelope(0.2, 1), 12);
    expect(envelope(0.75, 1) + envelope(0.95, 1)).toBeCloseTo(2 * envelope(0.85, 1), 12);
  });

  it('ramps from a start level when re-triggered', () => {
    expect(envelope(0, 0.8, PAPER_TIMING, 0.2)).toBe(0.2);
    expect(envelope(0.2, 0.8, PAPER_TIMING, 0.2)).toBeCloseTo(0.5, 15);
    expect(envelope(0.4, 0.8, PAPER_TIMING, 0.2)).toBe(0.8);
  });

  it('scales with the target (geometric intensity)', () => {
    for (const t of [0.1, 0.4, 0.6, 0.9]) expect(envelope(t, 2.4)).toBeCloseTo(2 * envelope(t, 1.2), 14);
  });

  it('custom durations: a 2 s expression (0.4 / 1.0 / 0.6)', () => {
    const timing = resolveTiming({ hold: 1.0, decay: 0.6 });
    expect(timing).toEqual({ onset: 0.4, hold: 1.0, decay: 0.6 });
    expect(envelope(1.4, 1, timing)).toBe(1);
    expect(envelope(1.7, 1, timing)).toBeCloseTo(0.5, 12);
    expect(envelope(2.0, 1, timing)).toBe(0);
  });

  it('rejects negative or non-finite durations and times', () => {
    expect(() => resolveTiming({ onset: -0.1 })).toThrow(EmofaceError);
    expect(() => resolveTiming({ onset: -0.1 })).toThrow(
      /timing\.onset must be a finite number ≥ 0, got -0.1/,
    );
    expect(() => resolveTiming({ hold: NaN })).toThrow(/timing\.hold.*NaN/);
    expect(() => resolveTiming({ decay: Infinity })).toThrow(/timing\.decay.*Infinity/);
    expect(() => envelope(NaN, 1)).toThrow(/t must be a finite number, got NaN/);
  });
});
