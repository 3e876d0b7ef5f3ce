import { describe, expect, it } from 'vitest';
import {
  EmofaceError,
  EmotionModel,
  blend,
  createExpressionSet,
  envelope,
  type EmotionModelEvent,
} from '../../src/engine/index.js';

const run = (m: EmotionModel, seconds: number, dt = 1 / 60) => {
  const n = Math.round(seconds / dt);
  for (let i = 0; i < n; i++) m.update(dt);
};

describe('EmotionModel — categorical events', () => {
  it('[joy, 0.3] follows onset / hold / decay of 0.4 / 0.3 / 0.3 s', () => {
    const m = new EmotionModel();
    expect(m.trigger('joy', 0.3)).toBe('joy');
    const samples: Array<[number, number]> = [];
    for (const t of [0, 0.2, 0.4, 0.55, 0.7, 0.85, 1.0, 1.5]) {
      m.advanceTo(t);
      samples.push([t, m.emotion('joy')]);
    }
    expect(samples.map(([, v]) => Number(v.toFixed(12)))).toEqual([0, 0.15, 0.3, 0.3, 0.3, 0.15, 0, 0]);
    expect(m.active()).toEqual([]);
  });

  it('several emotions at once add up in the face', () => {
    const m = new EmotionModel({ mood: { gain: 0 } });
    m.trigger('joy', 1);
    m.update(0.2);
    m.trigger('sad', 1);
    m.advanceTo(0.5);
    expect(m.emotion('joy')).toBe(1);
    expect(m.emotion('sad')).toBeCloseTo(0.75, 12);
    expect(m.active().sort()).toEqual(['joy', 'sad']);
    const expected = blend({ joy: 1, sad: 0.75 });
    m.field().forEach((v, i) => expect(v).toBeCloseTo(expected[i]!, 12));
  });

  it('a re-trigger of an active emotion ramps from its current level to the new target, continuously', () => {
    const m = new EmotionModel();
    m.trigger('angry', 1);
    m.advanceTo(0.85); // decaying: 0.5
    expect(m.emotion('angry')).toBeCloseTo(0.5, 12);
    m.trigger('angry', 0.8);
    expect(m.emotion('angry')).toBeCloseTo(0.5, 12);
    m.advanceTo(0.85 + 0.2);
    expect(m.emotion('angry')).toBeCloseTo(0.65, 12);
    m.advanceTo(0.85 + 0.4);
    expect(m.emotion('angry')).toBeCloseTo(0.8, 12);
    m.advanceTo(0.85 + 1.0);
    expect(m.emotion('angry')).toBe(0);
  });

  it('per-event timing overrides the default', () => {
    const m = new EmotionModel({ timing: { hold: 1 } });
    m.trigger('sad', 1, { timing: { decay: 1 } });
    m.advanceTo(1.4);
    expect(m.emotion('sad')).toBe(1);
    m.advanceTo(1.9);
    expect(m.emotion('sad')).toBeCloseTo(0.5, 12);
  });

  it('reports start and end events at exact model times', () => {
    const m = new EmotionModel();
    const seen: EmotionModelEvent[] = [];
    const off = m.subscribe((e) => seen.push(e));
    m.trigger('fear', 0.5);
    run(m, 2, 0.25);
    off();
    m.trigger('joy');
    expect(seen).toEqual([
      { type: 'start', id: 'afraid', time: 0, intensity: 0.5 },
      { type: 'end', id: 'afraid', time: 1, intensity: 0.5 },
    ]);
  });

  it('works with custom expressions', () => {
    const expressions = createExpressionSet().register('smirk', {
      features: { LipCornerLeft: [0, 0.004, -0.004] },
    });
    const m = new EmotionModel({ expressions, mood: { gain: 0 } });
    m.trigger('smirk', 2);
    m.advanceTo(0.5);
    const f = m.field();
    expect([f[18], f[19], f[20]]).toEqual([0, 0.008, -0.008]);
  });

  it('rejects bad input with EmofaceError', () => {
    const m = new EmotionModel();
    expect(() => m.trigger('contempt', 1)).toThrow(/unknown expression "contempt"/);
    expect(() => m.trigger('joy', -1)).toThrow(/intensity must be a finite number ≥ 0, got -1/);
    expect(() => m.trigger('joy', NaN)).toThrow(EmofaceError);
    expect(() => m.trigger('joy', 1, { timing: { onset: -1 } })).toThrow(/timing\.onset.*-1/);
    expect(() => m.update(-0.1)).toThrow(/dt must be a finite number ≥ 0, got -0.1/);
    expect(() => m.update(Infinity)).toThrow(/dt.*Infinity/);
    m.update(1);
    expect(() => m.advanceTo(0.5)).toThrow(/cannot go back in time/);
    expect(() => m.setMood({ joy: -0.2 })).toThrow(/mood\.joy.*-0.2/);
    expect(() => m.setPAD(0, NaN, 0)).toThrow(/arousal.*NaN/);
    expect(() => new EmotionModel({ mood: { timeConstant: 0 } })).toThrow(
      /mood\.timeConstant must be a finite number > 0, got 0/,
    );
  });
});

describe('EmotionModel — mood', () => {
  it('is a running average with time constant τ: a constant input converges as 1 − e^(−t/τ)', () => {
    const m = new EmotionModel({ mood: { timeConstant: 4 } });
    m.setPAD(0.4, 0.2, 0.1); // exactly the joy prototype → joy intensity 1, constant
    expect(m.emotion('joy')).toBeCloseTo(1, 12);
    m.update(4);
    expect(m.mood().joy).toBeCloseTo(1 - Math.exp(-1), 12);
    m.update(36);
    expect(m.mood().joy).toBeCloseTo(1 - Math.exp(-10), 12);
  });

  it('after an event the mood holds its exact average (∫ e(t) e^{(t−T)/τ} dt / τ) and decays with τ', () => {
    const tau = 10;
    const m = new EmotionModel({ mood: { timeConstant: tau } });
    m.trigger('joy', 1);
    m.update(1);
    // Independent reference: fine Euler integration of dm/dt = (e − m)/τ.
    let ref = 0;
    const h = 1e-5;
    for (let t = 0; t < 1; t += h) ref += ((envelope(t + h / 2, 1) - ref) / tau) * h;
    expect(m.mood().joy).toBeCloseTo(ref, 6);
    const after = m.mood().joy!;
    m.update(10);
    expect(m.mood().joy).toBeCloseTo(after * Math.exp(-1), 12);
  });

  it('does not depend on the frame rate', () => {
    const a = new EmotionModel();
    const b = new EmotionModel();
    for (const m of [a, b]) {
      m.trigger('joy', 0.3);
      m.trigger('angry', 0.6, { timing: { onset: 0.25 } });
    }
    a.update(3);
    run(b, 3, 1 / 144);
    expect(b.mood().joy).toBeCloseTo(a.mood().joy!, 12);
    expect(b.mood().angry).toBeCloseTo(a.mood().angry!, 12);
  });

  it('builds up over repeated events and shows once the emotions have decayed, with a closed jaw', () => {
    const m = new EmotionModel({ mood: { gain: 5 } });
    const levels: number[] = [];
    for (let k = 0; k < 5; k++) {
      m.trigger('surprised', 1);
      m.update(2);
      levels.push(m.mood().surprised!);
    }
    for (let k = 1; k < levels.length; k++) expect(levels[k]).toBeGreaterThan(levels[k - 1]!);
    expect(m.emotion('surprised')).toBe(0);
    const f = m.field();
    expect([f[0], f[1], f[2]]).toEqual([0, 0, 0]); // jaw closed
    const expected = blend({ surprised: m.mood().surprised! }, { mood: true });
    f.forEach((v, i) => expect(v).toBeCloseTo(expected[i]!, 12));
    expect(f[3 * 14 + 2]).toBeLessThan(0); // brows raised
  });

  it('setMood sets a persistent baseline shown with a closed mouth', () => {
    const m = new EmotionModel();
    m.setMood('surprised', 0.5);
    m.update(100);
    expect(m.mood().surprised).toBe(0.5);
    const f = m.field();
    const expected = blend({ surprised: 0.5 }, { mood: true });
    f.forEach((v, i) => expect(v).toBe(expected[i]));
    m.setMood({});
    expect(m.mood().surprised).toBe(0);
  });
});

describe('EmotionModel — factor (PAD) mode', () => {
  it('a PAD state at a prototype expresses that emotion at 1; neutral expresses nothing', () => {
    const m = new EmotionModel();
    expect(Object.values(m.emotions()).every((v) => v === 0)).toBe(true);
    m.setPAD(-0.51, 0.59, 0.25);
    expect(m.emotion('angry')).toBeCloseTo(1, 12);
    expect(m.emotion('joy')).toBe(0);
  });

  it('PAD impulses follow the event envelope', () => {
    const m = new EmotionModel({ mood: { gain: 0 } });
    m.triggerPAD([0.4, 0.2, 0.1]);
    m.advanceTo(0.2);
    expect(m.pad[0]).toBeCloseTo(0.2, 12);
    expect(m.emotion('joy')).toBeCloseTo(0.5, 12);
    m.advanceTo(0.5);
    expect(m.emotion('joy')).toBeCloseTo(1, 12);
    m.advanceTo(1.2);
    expect(m.emotion('joy')).toBe(0);
    expect(m.pad).toEqual([0, 0, 0]);
  });

  it('categorical and factor intensities add', () => {
    const m = new EmotionModel();
    m.setPAD(0.2, 0.1, 0.05); // half the joy prototype
    m.trigger('joy', 0.3);
    m.advanceTo(0.5);
    expect(m.emotion('joy')).toBeCloseTo(0.8, 12);
  });
});
