import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { UsageError, parseColour, parseRenderArgs } from '../../src/cli/render-args.js';

const root = new URL('../..', import.meta.url).pathname;
const cli = (args: string[], env: NodeJS.ProcessEnv = {}) =>
  spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/render.ts', ...args], {
    encoding: 'utf8',
    cwd: root,
    env: { ...process.env, ...env },
  });

describe('render arguments', () => {
  it('defaults: male, neutral, gain 2.4, 1 m frontal, mid-hold (0.55 s), 512 px, seed 1, idle on, grey, studio light, regions', () => {
    const a = parseRenderArgs(['--out', 'x.png']);
    expect(a.job).toEqual({
      head: 'male',
      expression: null,
      intensity: 2.4,
      mood: null,
      moodIntensity: 1,
      distance: 1,
      yaw: 0,
      view: 'frontal',
      time: 0.55,
      size: 512,
      seed: 1,
      idle: true,
      background: 0x808080,
      light: 'studio',
      deformation: 'regions',
    });
  });

  it('--deformation: regions or sculpted, anything else named', () => {
    expect(parseRenderArgs(['--deformation', 'sculpted', '--out', 'x.png']).job.deformation).toBe('sculpted');
    expect(parseRenderArgs(['--deformation=regions', '--out', 'x.png']).job.deformation).toBe('regions');
    expect(() => parseRenderArgs(['--deformation', 'clay', '--out', 'x.png'])).toThrow(
      '--deformation must be regions or sculpted, got "clay"',
    );
  });

  it('parses every option, aliases and = forms', () => {
    const a = parseRenderArgs([
      '--head=female',
      '--expression',
      'happy',
      '--intensity',
      '1.2',
      '--mood',
      'sad',
      '--distance',
      '3',
      '--view',
      'lateral',
      '--time',
      '0.2',
      '--size',
      '256',
      '--seed',
      '7',
      '--no-idle',
      '--background',
      '#fff',
      '--out',
      'o.png',
    ]);
    expect(a.job).toMatchObject({
      head: 'female',
      expression: 'joy',
      intensity: 1.2,
      mood: 'sad',
      distance: 3,
      yaw: 90,
      view: 'lateral',
      time: 0.2,
      size: 256,
      seed: 7,
      idle: false,
      background: 0xffffff,
    });
    expect(parseRenderArgs(['--yaw', '45', '--out', 'o.png']).job).toMatchObject({ yaw: 45, view: null });
    const seq = parseRenderArgs([
      '--expression',
      'joy',
      '--fps',
      '30',
      '--duration',
      '1',
      '--out',
      'f/joy.png',
    ]);
    expect([seq.fps, seq.duration, seq.frames]).toEqual([30, 1, null]);
  });

  it.each([
    [['--expression', 'contempt', '--out', 'a.png'], /unknown expression "contempt"; allowed: neutral, joy/],
    [['--intensity', 'abc', '--out', 'a.png'], /--intensity must be a number from 0 to 10, got "abc"/],
    [['--intensity', '-1', '--out', 'a.png'], /--intensity must be/],
    [['--size', '12.5', '--out', 'a.png'], /--size must be an integer/],
    [['--distance', '0', '--out', 'a.png'], /--distance must be a distance in metres/],
    [['--view', 'top', '--out', 'a.png'], /--view must be frontal or lateral, got "top"/],
    [['--background', 'blurple', '--out', 'a.png'], /--background must be a colour/],
    [['--expression', 'joy'], /--out <file.png> is required/],
    [['--out', 'a.jpg'], /--out must end in .png/],
    [['--fps', '30', '--out', 'a.png'], /--fps needs --duration/],
    [['--frames', '3', '--out', 'a.png'], /need --fps/],
    [['--sheet', '--out', 'a.png'], /--sheet needs --batch/],
    [['--wat', '--out', 'a.png'], /unknown option --wat/],
  ])('%j is a usage error', (argv, message) => {
    expect(() => parseRenderArgs(argv)).toThrow(UsageError);
    expect(() => parseRenderArgs(argv)).toThrow(message);
  });

  it('parses colours', () => {
    expect(parseColour('#102030')).toBe(0x102030);
    expect(parseColour('0xABCDEF')).toBe(0xabcdef);
    expect(parseColour('#abc')).toBe(0xaabbcc);
    expect(parseColour('white')).toBe(0xffffff);
  });
});

describe('npm run -s render: errors', { timeout: 60_000 }, () => {
  const dir = mkdtempSync(join(tmpdir(), 'emoface-render-'));
  it.each([
    [['--expression', 'contempt'], /unknown expression "contempt"/],
    [['--head', 'missing.glb'], /no such file "missing.glb"/],
    [['--size', 'big'], /--size must be/],
  ])('%j: a one-line message, exit 2, no image', (args, message) => {
    const out = join(dir, `${args.join('_')}.png`);
    const r = cli([...args, '--out', out]);
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(message);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(existsSync(out)).toBe(false);
  });

  it('a bad batch spec names the field', () => {
    const spec = join(dir, 'spec.json');
    writeFileSync(spec, JSON.stringify({ stimuli: [{ name: 'a', expression: 'joy', intensity: 'high' }] }));
    const r = cli(['--batch', spec, '--out', join(dir, 'batch')]);
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/stimuli\/0\/intensity: must be number/);
    writeFileSync(spec, JSON.stringify({ stimuli: [{ name: 'a', expression: 'nope' }] }));
    expect(cli(['--batch', spec, '--out', join(dir, 'batch')]).stderr).toMatch(
      /stimuli\[0\]\.expression: unknown expression "nope"/,
    );
    expect(existsSync(join(dir, 'batch'))).toBe(false);
  });

  it('a missing Chromium names the package to install', () => {
    const out = join(dir, 'nochrome.png');
    const r = cli(['--out', out], { CHROMIUM_PATH: '/nonexistent/chromium' });
    expect(r.status).toBe(1);
    expect(r.stderr).toMatch(/install the Debian package "chromium"/);
    expect(existsSync(out)).toBe(false);
  });
});
