import { describe, expect, it } from 'vitest';
import { DEFAULT_PROTOCOL, ProtocolError, parseProtocol } from '../../src/study/protocol.js';

const clone = () => JSON.parse(JSON.stringify(DEFAULT_PROTOCOL));

describe("the default protocol (the paper's)", () => {
  it('has the six conditions, with condition 5 low / male / 3 m (the paper lists 4 twice)', () => {
    const c = DEFAULT_PROTOCOL.conditions.map((x) => [x.id, x.gain, x.head, x.distance, x.view]);
    expect(c).toEqual([
      [1, 'high', 'male', 1, 'frontal'],
      [2, 'high', 'male', 3, 'frontal'],
      [3, 'high', 'female', 1, 'frontal'],
      [4, 'low', 'male', 1, 'frontal'],
      [5, 'low', 'male', 3, 'frontal'],
      [6, 'high', 'male', 1, 'lateral'],
    ]);
    expect(DEFAULT_PROTOCOL.gains).toEqual({ high: 2.4, low: 1.2 });
    expect(DEFAULT_PROTOCOL.timing).toEqual({ onset: 0.4, hold: 0.3, decay: 0.3 });
    expect(DEFAULT_PROTOCOL.idle).toBe(true);
  });

  it('rates ten labels on 5 points (1 = not at all … 5 = very strongly) plus naturalness', () => {
    expect(DEFAULT_PROTOCOL.labels.map((l) => l.id)).toEqual(DEFAULT_PROTOCOL.expressions);
    expect(DEFAULT_PROTOCOL.expressions).toHaveLength(10);
    expect(DEFAULT_PROTOCOL.scale).toEqual({
      points: 5,
      anchors: { '1': 'not at all', '5': 'very strongly' },
    });
    expect(DEFAULT_PROTOCOL.naturalness.points).toBe(5);
    expect(DEFAULT_PROTOCOL.screen).toEqual({ minWidth: 1024, minHeight: 768 });
  });
});

describe('parseProtocol', () => {
  it('lists every schema problem, naming the field', () => {
    const p = clone();
    p.gains.high = -1;
    delete p.texts.welcome;
    p.conditions[2].view = 'oblique';
    p.extra = 1;
    try {
      parseProtocol(p, { source: 'my.json' });
      expect.unreachable();
    } catch (err) {
      expect(err).toBeInstanceOf(ProtocolError);
      const e = err as ProtocolError;
      expect(e.problems).toEqual(
        expect.arrayContaining([
          '(document): unknown property "extra"',
          'gains.high: must be > 0',
          'texts: missing required "welcome"',
          'conditions[2].view: "oblique" is not allowed; must be one of "frontal", "lateral"',
        ]),
      );
      expect(e.message).toMatch(/^my\.json is invalid:\n {2}- /);
    }
  });

  it('checks consistency: unknown heads, gains, expressions, practice conditions, duplicate ids', () => {
    const p = clone();
    p.conditions[0].head = 'robot';
    p.conditions[1].gain = 'medium';
    p.conditions[2].id = 1;
    p.expressions[0] = 'contempt';
    p.expressions[1] = 'sadness';
    p.practice[0].conditionId = 99;
    p.labels[1].id = 'joy';
    expect(() => parseProtocol(p)).toThrow(ProtocolError);
    try {
      parseProtocol(p);
    } catch (err) {
      expect((err as ProtocolError).problems).toEqual([
        'conditions[0].head: "robot" is not one of the heads: male, female',
        'conditions[1].gain: "medium" is not one of the gains: high, low',
        'conditions[2].id: 1 is used twice',
        'expressions[0]: unknown expression "contempt"; known: joy, sad, angry, surprised, disgusted, afraid, enthusiastic, furious, frustrated, evil',
        'expressions[1]: use the canonical id "sad" instead of "sadness"',
        'labels[1].id: "joy" is used twice',
        'practice[0].conditionId: 99 is not a condition id',
      ]);
    }
  });

  it("accepts a researcher's variant without code changes: 7-point scale, blocked order, no practice", () => {
    const p = clone();
    p.id = 'my-study';
    p.scale = { points: 7, anchors: { '1': 'none', '7': 'extreme' } };
    p.order.trials = 'blocked-latin-square';
    p.practice = [];
    p.gains = { strong: 3 };
    p.conditions = [{ id: 1, gain: 'strong', head: 'female', distance: 2, view: 'frontal' }];
    p.expressions = ['joy', 'evil'];
    expect(parseProtocol(p).scale.points).toBe(7);
  });

  it('takes a light preset: studio or flat; absent means studio; anything else names the allowed values', () => {
    expect(DEFAULT_PROTOCOL.light ?? 'studio').toBe('studio');
    const p = clone();
    p.light = 'flat';
    expect(parseProtocol(p).light).toBe('flat');
    p.light = 'spot';
    expect(() => parseProtocol(p)).toThrow('light: "spot" is not allowed; must be one of "studio", "flat"');
  });
});
