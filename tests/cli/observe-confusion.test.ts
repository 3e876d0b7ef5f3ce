import { describe, expect, it } from 'vitest';
import {
  confusionOf,
  markdownTable,
  qualityOf,
  topLabel,
  type Observation,
  type Probabilities,
} from '../../src/cli/observe-confusion.js';
import type { StimulusExpression } from '../../src/cli/observe-labels.js';

const p = (over: Partial<Probabilities>): Probabilities => ({
  neutral: 0,
  happy: 0,
  sad: 0,
  angry: 0,
  fearful: 0,
  disgusted: 0,
  surprised: 0,
  ...over,
});
const obs = (
  file: string,
  expression: StimulusExpression | null,
  probabilities: Probabilities,
): Observation => ({
  file,
  expression,
  probabilities,
  top: topLabel(probabilities),
});

const observations = [
  obs('a-joy.png', 'joy', p({ happy: 0.8, neutral: 0.2 })),
  obs('b-joy.png', 'joy', p({ happy: 0.4, neutral: 0.6 })),
  obs('c-evil.png', 'evil', p({ happy: 0.3, angry: 0.5, disgusted: 0.2 })),
  obs('d-neutral.png', 'neutral', p({ neutral: 0.9, sad: 0.1 })),
  obs('photo.png', null, p({ surprised: 1 })),
];

describe('observer confusion and quality', () => {
  it('top label: the most probable, the first in label order on ties', () => {
    expect(topLabel(p({ sad: 0.6, angry: 0.4 }))).toBe('sad');
    expect(topLabel(p({ happy: 0.5, surprised: 0.5 }))).toBe('happy');
  });

  it('rows in the paper order (neutral first), only known expressions, mean probabilities and top counts', () => {
    const c = confusionOf(observations);
    expect(c.expressions).toEqual(['neutral', 'joy', 'evil']);
    expect(c.n).toEqual([1, 2, 1]);
    // joy: neutral (0.2 + 0.6) / 2 = 0.4, happy (0.8 + 0.4) / 2 = 0.6
    expect(c.probabilities[1]![0]).toBeCloseTo(0.4, 12);
    expect(c.probabilities[1]![1]).toBeCloseTo(0.6, 12);
    for (const row of c.probabilities) expect(row.reduce((s, x) => s + x, 0)).toBeCloseTo(1, 12);
    // joy: one image topped happy, one neutral
    expect(c.top[1]).toEqual([1, 1, 0, 0, 0, 0, 0]);
  });

  it('quality = target / (average × 7); a blend counts its components', () => {
    const q = qualityOf(confusionOf(observations));
    // joy: target happy 0.6, average 1/7 → 0.6 / (1/7 × 7) = 0.6; top-1 1 of 2
    expect(q.joy!.quality).toBeCloseTo(0.6, 12);
    expect(q.joy!.average).toBeCloseTo(1 / 7, 12);
    expect(q.joy!.top1).toBe(0.5);
    // evil = happy + angry: 0.3 + 0.5 = 0.8, and its top (angry) is a hit
    expect(q.evil!.targets).toEqual(['happy', 'angry']);
    expect(q.evil!.target).toBeCloseTo(0.8, 12);
    expect(q.evil!.quality).toBeCloseTo(0.8, 12);
    expect(q.evil!.top1).toBe(1);
    expect(q.neutral!.quality).toBeCloseTo(0.9, 12);
    expect(Object.keys(q)).toEqual(['neutral', 'joy', 'evil']);
  });

  it('no known expression: an empty table', () => {
    const c = confusionOf([obs('photo.png', null, p({ surprised: 1 }))]);
    expect(c.expressions).toEqual([]);
    expect(qualityOf(c)).toEqual({});
  });

  it('markdown: a header, one row per expression, targets in bold', () => {
    const c = confusionOf(observations);
    const md = markdownTable(c, qualityOf(c)).trim().split('\n');
    expect(md[0]).toBe(
      '| expression | neutral | happy | sad | angry | fearful | disgusted | surprised | n | top-1 | quality |',
    );
    expect(md).toHaveLength(2 + 3);
    expect(md[3]).toBe(
      '| joy | 0.400 | **0.600** | 0.000 | 0.000 | 0.000 | 0.000 | 0.000 | 2 | 0.500 | 0.600 |',
    );
    expect(md[4]).toBe(
      '| evil | 0.000 | **0.300** | 0.000 | **0.500** | 0.000 | 0.200 | 0.000 | 1 | 1.000 | 0.800 |',
    );
  });
});
