import { describe, expect, it } from 'vitest';
import { EmofaceError, createIdle, createRng, hashSeed } from '../../src/engine/index.js';

describe('seeded random generator', () => {
  it('is deterministic per seed and differs between seeds', () => {
    const a = createRng(42);
    const b = createRng(42);
    const c = createRng(43);
    const sa = Array.from({ length: 5 }, a);
    expect(Array.from({ length: 5 }, b)).toEqual(sa);
    expect(Array.from({ length: 5 }, c)).not.toEqual(sa);
    expect(sa.every((x) => x >= 0 && x < 1)).toBe(true);
    expect(hashSeed('participant-1')).toBe(hashSeed('participant-1'));
    expect(hashSeed('participant-1')).not.toBe(hashSeed('participant-2'));
  });

  it('is uniform enough: mean ≈ 0.5 over 100 000 draws', () => {
    const r = createRng(7);
    let s = 0;
    for (let i = 0; i < 1e5; i++) s += r();
    expect(s / 1e5).toBeCloseTo(0.5, 2);
  });
});

describe('idle behaviour', () => {
  const times = Array.from({ length: 600 }, (_, i) => i / 30);

  it('is a deterministic function of time for a seed, in any sampling order', () => {
    const a = createIdle({ seed: 5 });
    const b = createIdle({ seed: 5 });
    const fwd = times.map((t) => a.sample(t));
    const back = [...times]
      .reverse()
      .map((t) => b.sample(t))
      .reverse();
    expect(back).toEqual(fwd);
    const c = createIdle({ seed: 6 });
    expect(times.map((t) => c.sample(t))).not.toEqual(fwd);
  });

  it('blinks about every 2 s on average, never faster than the minimum interval', () => {
    const idle = createIdle({ seed: 123 });
    const starts = idle.blinkTimes(0, 3600);
    const intervals = starts.slice(1).map((t, i) => t - starts[i]!);
    const mean = intervals.reduce((s, x) => s + x, 0) / intervals.length;
    expect(mean).toBeGreaterThan(1.9);
    expect(mean).toBeLessThan(2.1);
    expect(Math.min(...intervals)).toBeGreaterThanOrEqual(0.6);
    const sd = Math.sqrt(intervals.reduce((s, x) => s + (x - mean) ** 2, 0) / intervals.length);
    expect(sd).toBeGreaterThan(0.5); // random, not a metronome
  });

  it('never blinks before the minimum interval after the start (stills at mid-hold are blink-free)', () => {
    for (let seed = 0; seed < 200; seed++) {
      const [first] = createIdle({ seed }).blinkTimes(0, 100);
      expect(first).toBeGreaterThanOrEqual(0.6);
    }
  });

  it('closes the eyelids fully during each blink and opens them between blinks', () => {
    const idle = createIdle({ seed: 9 });
    const [first] = idle.blinkTimes(0, 10);
    expect(idle.sample(first! + 0.08).blink).toBe(1);
    expect(idle.sample(first! + 0.035).blink).toBeCloseTo(0.5, 12);
    expect(idle.sample(first! + 0.3).blink).toBe(0);
    let closedTime = 0;
    for (let t = 0; t < 600; t += 0.005) closedTime += idle.sample(t).blink * 0.005;
    expect(closedTime / 600).toBeGreaterThan(0.04);
    expect(closedTime / 600).toBeLessThan(0.1);
  });

  it('gaze shifts between left, straight and right', () => {
    const idle = createIdle({ seed: 3 });
    const yaws = Array.from({ length: 6000 }, (_, i) => idle.sample(i / 10).eyeYaw);
    expect(yaws.some((y) => y > 0.15)).toBe(true);
    expect(yaws.some((y) => y < -0.15)).toBe(true);
    expect(yaws.filter((y) => Math.abs(y) < 1e-9).length).toBeGreaterThan(600);
    expect(Math.max(...yaws.map(Math.abs))).toBeLessThanOrEqual(0.24 + 1e-12);
  });

  it('wobbles the head slowly left and right within ±0.05 rad', () => {
    const idle = createIdle({ seed: 3 });
    const yaws = times.map((t) => idle.sample(t).headYaw);
    expect(Math.max(...yaws)).toBeGreaterThan(0.03);
    expect(Math.min(...yaws)).toBeLessThan(-0.03);
    expect(Math.max(...yaws.map(Math.abs))).toBeLessThanOrEqual(0.05);
    for (let i = 1; i < yaws.length; i++) expect(Math.abs(yaws[i]! - yaws[i - 1]!)).toBeLessThan(0.002);
  });

  it('each part can be switched off without changing the others', () => {
    const all = createIdle({ seed: 11 });
    const noBlink = createIdle({ seed: 11, blink: false });
    const still = createIdle({ seed: 11, gaze: false, head: false });
    for (const t of times) {
      const s = all.sample(t);
      expect(noBlink.sample(t)).toEqual({ ...s, blink: 0 });
      expect(still.sample(t)).toEqual({
        blink: s.blink,
        eyeYaw: 0,
        eyePitch: 0,
        headYaw: 0,
        headPitch: 0,
        headRoll: 0,
      });
    }
    expect(noBlink.blinkTimes(0, 100)).toEqual([]);
  });

  it('rejects bad parameters', () => {
    expect(() => createIdle({ seed: NaN })).toThrow(EmofaceError);
    expect(() => createIdle().sample(-1)).toThrow(/t must be a finite number ≥ 0, got -1/);
    expect(() => createIdle({ blink: { meanInterval: 0.5, minInterval: 1 } })).toThrow(/minInterval/);
    expect(() => createIdle({ gaze: { saccade: 0 } })).toThrow(
      /gaze\.saccade must be a finite number > 0, got 0/,
    );
  });
});
