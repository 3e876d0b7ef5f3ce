import { describe, expect, it } from 'vitest';
import { recognitionCoefficient } from '../../src/cli/observe-quality.js';

describe('recognitionCoefficient (the paper: target / (average × number of labels))', () => {
  it('one target: 0.5 of intensities summing to 1 over 4 labels gives 0.5', () => {
    // average = 1 / 4 = 0.25; 0.5 / (0.25 × 4) = 0.5
    expect(recognitionCoefficient([0.5, 0.1, 0.1, 0.3], [0])).toBeCloseTo(0.5, 12);
  });

  it('ratings that do not sum to 1: 0.6 / (0.24 × 5) = 0.5', () => {
    // sum 1.2, average 0.24
    expect(recognitionCoefficient([0.6, 0.2, 0.2, 0.2, 0], [0])).toBeCloseTo(0.5, 12);
  });

  it('a blend read as two labels sums them: (0.3 + 0.3) / (0.2 × 4) = 0.75', () => {
    expect(recognitionCoefficient([0.3, 0.3, 0.1, 0.1], [0, 1])).toBeCloseTo(0.75, 12);
  });

  it("reproduces Table 4 from its (rounded) averages and targets over the paper's 10 labels", () => {
    const ten = (average: number, target: number) => {
      // ten labels with mean `average`, the first one `target`
      const rest = (average * 10 - target) / 9;
      return [target, ...Array<number>(9).fill(rest)];
    };
    // afraid: 0.531 / (0.092 × 10) = 0.5772 (paper 0.576, from unrounded means)
    expect(recognitionCoefficient(ten(0.092, 0.531), [0])).toBeCloseTo(0.5772, 4);
    // sad: 0.588 / (0.069 × 10) = 0.8522 (paper 0.848)
    expect(recognitionCoefficient(ten(0.069, 0.588), [0])).toBeCloseTo(0.8522, 4);
    // frustrated: 0.154 / (0.085 × 10) = 0.1812 (paper 0.181)
    expect(recognitionCoefficient(ten(0.085, 0.154), [0])).toBeCloseTo(0.1812, 4);
  });

  it('all intensity on the target gives 1; none gives 0', () => {
    expect(recognitionCoefficient([0, 0, 1], [2])).toBe(1);
    expect(recognitionCoefficient([0, 0, 1], [0])).toBe(0);
  });

  it('rejects bad input, naming the value and what is allowed', () => {
    expect(() => recognitionCoefficient([], [0])).toThrow(/no labels/);
    expect(() => recognitionCoefficient([0.5, -0.1], [0])).toThrow(
      /intensities\[1\] is -0.1; allowed: finite numbers ≥ 0/,
    );
    expect(() => recognitionCoefficient([0.5, NaN], [0])).toThrow(/intensities\[1\] is NaN/);
    expect(() => recognitionCoefficient([0.5, 0.5], [])).toThrow(/no target label/);
    expect(() => recognitionCoefficient([0.5, 0.5], [2])).toThrow(/target index 2; allowed: integers 0–1/);
    expect(() => recognitionCoefficient([0.5, 0.5], [0, 0])).toThrow(/repeated target/);
    expect(() => recognitionCoefficient([0, 0], [0])).toThrow(/all intensities are 0/);
  });
});
