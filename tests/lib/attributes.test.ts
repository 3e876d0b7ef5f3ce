import { describe, expect, it } from 'vitest';
import { EmofaceError } from '../../src/engine/index.js';
import {
  OBSERVED_ATTRIBUTES,
  formatMood,
  headUrl,
  parseDeformation,
  parseDistance,
  parseLight,
  parseMood,
  parseTiming,
} from '../../src/element/attributes.js';
import { EmofaceHeadElement } from '../../src/element/index.js';

describe('<emoface-head> attribute parsing', () => {
  it('reads moods in either spelling and writes them back', () => {
    expect(parseMood('sad 0.4, joy:0.1')).toEqual({ sad: 0.4, joy: 0.1 });
    expect(parseMood('angry')).toEqual({ angry: 1 });
    expect(parseMood('')).toEqual({});
    expect(parseMood(null)).toEqual({});
    expect(formatMood({ sad: 0.4, joy: 0, afraid: 1 })).toBe('sad 0.4, afraid 1');
    expect(parseMood(formatMood({ sad: 0.4, afraid: 1 }))).toEqual({ sad: 0.4, afraid: 1 });
  });

  it('names bad values', () => {
    expect(() => parseMood('sad -1')).toThrow(EmofaceError);
    expect(() => parseMood('sad -1')).toThrow(/mood="sad -1": sad must be a finite number ≥ 0, got -1/);
    expect(() => parseMood('sad 0.4 0.2')).toThrow(/cannot read "sad 0.4 0.2"/);
    expect(() => parseTiming('0.4 0.3')).toThrow(/three durations/);
    expect(() => parseDistance('0')).toThrow(/distance="0" must be a distance in metres > 0/);
    expect(parseDistance(null)).toBe(1);
    expect(() => headUrl(' ', 'heads/', 'http://x/')).toThrow(/male or female or a .glb URL/);
  });

  it('reads the light preset: studio by default, flat, and names a bad one', () => {
    expect(OBSERVED_ATTRIBUTES).toContain('light');
    expect(parseLight(null)).toBe('studio');
    expect(parseLight('')).toBe('studio');
    expect(parseLight('flat')).toBe('flat');
    expect(() => parseLight('spot')).toThrow(EmofaceError);
    expect(() => parseLight('spot')).toThrow(/light="spot" must be studio or flat/);
  });

  it('reads the deformation: regions by default, sculpted, anything else named in the error', () => {
    expect(OBSERVED_ATTRIBUTES).toContain('deformation');
    expect(parseDeformation(null)).toBe('regions');
    expect(parseDeformation('')).toBe('regions');
    expect(parseDeformation('sculpted')).toBe('sculpted');
    expect(() => parseDeformation('blend')).toThrow(EmofaceError);
    expect(() => parseDeformation('blend')).toThrow(/deformation="blend" must be regions or sculpted/);
  });

  it('reads timings', () => {
    expect(parseTiming('0.4 0.8 0.5')).toEqual({ onset: 0.4, hold: 0.8, decay: 0.5 });
    expect(parseTiming(null)).toBeUndefined();
  });

  it('resolves built-in heads against the heads base and other heads as URLs', () => {
    expect(headUrl('male', 'heads/', 'http://x/app/page.html')).toBe('http://x/app/heads/male.glb');
    expect(headUrl('female', '/static/emoface', 'http://x/app/')).toBe('http://x/static/emoface/female.glb');
    expect(headUrl('https://cdn.example/h.glb', 'heads/', 'http://x/')).toBe('https://cdn.example/h.glb');
    expect(headUrl('../mine/rigged.glb', 'heads/', 'http://x/a/b.html')).toBe('http://x/mine/rigged.glb');
  });

  it('imports outside a browser (server-side rendering) without registering anything', () => {
    expect(typeof EmofaceHeadElement).toBe('function');
    expect(EmofaceHeadElement.headsBase).toBe('heads/');
  });
});
