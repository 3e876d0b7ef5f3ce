import { describe, expect, it } from 'vitest';
import { batchFixture } from './batch-fixture.js';
import { UsageError, parseRenderArgs } from '../../src/cli/render-args.js';
import { LIGHT_PRESETS, parseLightPreset } from '../../src/render/light-preset.js';

const { expand, protocolFile: protocolWith } = batchFixture('light');
const protocolFile = (v: string | undefined) => protocolWith('light', v);

describe('light presets', () => {
  it('are studio (the default) and flat; anything else is an error naming the value and the allowed ones', () => {
    expect(LIGHT_PRESETS).toEqual(['studio', 'flat']);
    expect(parseLightPreset('flat')).toBe('flat');
    expect(() => parseLightPreset('Studio', 'light')).toThrow('light must be studio or flat, got "Studio"');
  });
});

describe('render --light', () => {
  it('defaults to studio; --light flat and --light=studio are read', () => {
    expect(parseRenderArgs(['--out', 'a.png']).job.light).toBe('studio');
    expect(parseRenderArgs(['--light', 'flat', '--out', 'a.png']).job.light).toBe('flat');
    expect(parseRenderArgs(['--light=studio', '--out', 'a.png']).job.light).toBe('studio');
  });

  it.each([
    [['--light', 'spot', '--out', 'a.png'], '--light must be studio or flat, got "spot"'],
    [['--light', '--out', 'a.png'], '--light must be studio or flat, got "--out"'],
  ])('%j is a usage error naming the value and the allowed ones', (argv, message) => {
    expect(() => parseRenderArgs(argv)).toThrow(UsageError);
    expect(() => parseRenderArgs(argv)).toThrow(message);
  });
});

describe('batch spec light', () => {
  it('is read from defaults and from each stimulus', () => {
    const jobs = expand({
      defaults: { light: 'flat' },
      stimuli: [{ name: 'a' }, { name: 'b', light: 'studio' }],
    });
    expect(jobs.map((j) => j.job.light)).toEqual(['flat', 'studio']);
  });

  it('a bad value names the field and the allowed values', () => {
    expect(() => expand({ stimuli: [{ name: 'a', light: 'spot' }] })).toThrow(
      /stimuli\/0\/light: must be equal to one of the allowed values \("studio", "flat"\)/,
    );
  });

  it("a protocol's stimuli take the protocol's light unless the spec or the command line names one", () => {
    const flat = protocolFile('flat');
    const lights = (spec: object, argv: string[] = []) => new Set(expand(spec, argv).map((j) => j.job.light));
    expect(lights({ protocol: flat })).toEqual(new Set(['flat']));
    expect(lights({ protocol: protocolFile(undefined) })).toEqual(new Set(['studio']));
    expect(lights({ protocol: flat, defaults: { light: 'studio' } })).toEqual(new Set(['studio']));
    expect(lights({ protocol: flat }, ['--light', 'studio'])).toEqual(new Set(['studio']));
  });
});
