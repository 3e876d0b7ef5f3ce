import { describe, expect, it } from 'vitest';
import { BASIC_EXPRESSIONS, BLEND_WEIGHTS, EXPRESSION_IDS } from '../../src/engine/index.js';
import {
  OBSERVER_LABELS,
  OBSERVER_TARGETS,
  STIMULUS_EXPRESSIONS,
  expressionFromFileName,
  stimulusExpression,
} from '../../src/cli/observe-labels.js';

describe('observer label mapping', () => {
  it('has the seven face-api labels in its output order', () => {
    expect(OBSERVER_LABELS).toEqual([
      'neutral',
      'happy',
      'sad',
      'angry',
      'fearful',
      'disgusted',
      'surprised',
    ]);
  });

  it('maps neutral and every one of the ten ids', () => {
    expect(STIMULUS_EXPRESSIONS).toEqual(['neutral', ...EXPRESSION_IDS]);
    expect(Object.keys(OBSERVER_TARGETS).sort()).toEqual([...STIMULUS_EXPRESSIONS].sort());
    expect(OBSERVER_TARGETS).toEqual({
      neutral: ['neutral'],
      joy: ['happy'],
      sad: ['sad'],
      angry: ['angry'],
      surprised: ['surprised'],
      disgusted: ['disgusted'],
      afraid: ['fearful'],
      enthusiastic: ['happy', 'surprised'],
      furious: ['angry', 'surprised'],
      frustrated: ['sad', 'angry'],
      evil: ['happy', 'angry'],
    });
  });

  it('reads each blend as exactly its engine components (BLEND_WEIGHTS)', () => {
    const basic = Object.fromEntries(BASIC_EXPRESSIONS.map((b) => [b, OBSERVER_TARGETS[b][0]]));
    for (const [blend, weights] of Object.entries(BLEND_WEIGHTS)) {
      const components = Object.keys(weights).map((b) => basic[b]);
      expect([...OBSERVER_TARGETS[blend as keyof typeof OBSERVER_TARGETS]].sort(), blend).toEqual(
        components.sort(),
      );
    }
  });

  it('reads expression names and aliases, case-insensitive', () => {
    expect(stimulusExpression('Neutral')).toBe('neutral');
    expect(stimulusExpression('evil')).toBe('evil');
    expect(stimulusExpression('happy')).toBe('joy');
    expect(stimulusExpression('fear')).toBe('afraid');
    expect(stimulusExpression('male')).toBeNull();
  });

  it("reads the expression from the render command's file names", () => {
    expect(expressionFromFileName('male-joy-2.4.png')).toBe('joy');
    expect(expressionFromFileName('stimuli/c3-frustrated.png')).toBe('frustrated');
    expect(expressionFromFileName('female-neutral.png')).toBe('neutral');
    expect(expressionFromFileName('/x/y/male_Evil_1.2_lateral.PNG')).toBe('evil');
    expect(expressionFromFileName('frames/joy-0012.png')).toBe('joy');
    expect(expressionFromFileName('portrait.png')).toBeNull();
    expect(expressionFromFileName('joyful.png')).toBeNull();
  });
});
