import { describe, expect, it } from 'vitest';
import { resolveTiming, type EmotionModelEvent } from '../../src/engine/index.js';
import { OBSERVED_ATTRIBUTES, faceLabel } from '../../src/element/attributes.js';
import { FaceState } from '../../src/element/face.js';

/** The element's per-frame state, without a DOM (node environment). */
describe('<emoface-head> face state (src/element/face.ts)', () => {
  it('triggers with the element timing and reports start and end', () => {
    const events: EmotionModelEvent[] = [];
    const face = new FaceState((e) => events.push(e));
    face.timing = resolveTiming({ onset: 0.1, hold: 0.1, decay: 0.1 });
    expect(face.trigger('happy', 0.5)).toBe('joy');
    for (let i = 0; i < 10; i++) face.step(0.05);
    expect(events.map((e) => [e.type, e.id])).toEqual([
      ['start', 'joy'],
      ['end', 'joy'],
    ]);
    expect(events[0]!.intensity).toBe(0.5);
  });

  it('keeps reporting events from a reset model', () => {
    const events: string[] = [];
    const face = new FaceState((e) => events.push(`${e.type} ${e.id}`));
    const before = face.model;
    face.resetModel(5, { sad: 0.4 });
    expect(face.model).not.toBe(before);
    expect(face.model.mood().sad).toBeCloseTo(0.4);
    face.trigger('angry', 1);
    expect(events).toEqual(['start angry']);
  });

  it('turns idle motion on and off', () => {
    const face = new FaceState(() => {});
    expect(face.hasIdle).toBe(false);
    face.setIdle({ seed: 3, reduceMotion: true });
    expect(face.hasIdle).toBe(true);
    face.setIdle(null);
    expect(face.hasIdle).toBe(false);
  });

  it('names the element from its head and expression', () => {
    expect(faceLabel('male', 'joy')).toBe('male face, joy');
    expect(faceLabel('https://x.test/h.glb', null)).toBe('face');
    expect(OBSERVED_ATTRIBUTES).toContain('mood-gain');
  });
});
