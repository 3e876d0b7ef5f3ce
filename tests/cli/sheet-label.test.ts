import { describe, expect, it } from 'vitest';
import { wrapLabel } from '../../src/cli/sheet-label.js';

/** A monospace stand-in: 10 px per character. */
const mono = (t: string) => t.length * 10;

describe('contact-sheet labels', () => {
  it('keeps a label that fits on one line', () => {
    expect(wrapLabel('joy-2.4', 100, mono)).toEqual(['joy-2.4']);
  });

  it('breaks a long batch name after its separators, each line within the cell, nothing dropped', () => {
    const label = 'female-old-african_disgusted_2.4_lateral_3m';
    const lines = wrapLabel(label, 120, mono);
    expect(lines).toEqual(['female-old-', 'african_', 'disgusted_', '2.4_lateral_', '3m']);
    for (const l of lines) expect(mono(l)).toBeLessThanOrEqual(120);
    expect(lines.join('')).toBe(label);
  });

  it('breaks a piece without separators between characters', () => {
    expect(wrapLabel('abcdefghijkl', 50, mono)).toEqual(['abcde', 'fghij', 'kl']);
  });

  it('trims the space a line ends with', () => {
    expect(wrapLabel('angry high male', 80, mono)).toEqual(['angry', 'high', 'male']);
  });

  it('refuses a width that is not positive, naming it', () => {
    expect(() => wrapLabel('x', 0, mono)).toThrow(/width must be > 0 pixels, got 0/);
  });
});
