import { spawnSync } from 'node:child_process';
import { describe, expect, it } from 'vitest';
import { FEATURES } from '../../src/engine/index.js';
import { fixtureVector, readTable1Csv } from './fixture.js';

const rows = readTable1Csv();
const cli = (...args: string[]) =>
  spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/expression.ts', ...args], {
    encoding: 'utf8',
    cwd: new URL('../..', import.meta.url).pathname,
  });

describe('npm run -s expression', { timeout: 60_000 }, () => {
  it('evil --intensity 2.4 prints the numbers derived from Table 1: 2.4 × (½ happy + ½ angry)', () => {
    const r = cli('evil', '--intensity', '2.4');
    expect(r.status).toBe(0);
    expect(r.stderr).toBe('');
    const doc = JSON.parse(r.stdout);
    expect(Object.keys(doc)).toEqual(['expression', 'intensity', 'mood', 'frame', 'features']);
    expect(doc).toMatchObject({ expression: 'evil', intensity: 2.4, mood: false, frame: 'table1-zxy-m' });
    expect(Object.keys(doc.features)).toEqual([...FEATURES]);
    for (const f of FEATURES) {
      const j = fixtureVector(rows, 'joy', f);
      const a = fixtureVector(rows, 'angry', f);
      const expected = j.map((v, k) => Number((2.4 * (0.5 * v + 0.5 * a[k]!)).toPrecision(12)) || 0);
      expect(doc.features[f], f).toEqual(expected);
    }
    // Exact printed decimals, with no floating-point noise.
    expect(doc.features.LipCornerLeft).toEqual([-0.006, 0.006, -0.0084]);
    expect(doc.features.BrowInnerLeft).toEqual([0, -0.0156, 0.0144]);
    expect(r.stdout).not.toMatch(/99999|00000\d/);
  });

  it('defaults to intensity 1, accepts aliases, and --mood closes the jaw', () => {
    const plain = JSON.parse(cli('surprise').stdout);
    expect(plain.expression).toBe('surprised');
    expect(plain.intensity).toBe(1);
    expect(plain.features.Jaw).toEqual([-0.005, 0, 0.01]);
    const mood = JSON.parse(cli('surprised', '--mood').stdout);
    expect(mood.mood).toBe(true);
    expect(mood.features.Jaw).toEqual([0, 0, 0]);
    expect(mood.features.BrowInnerLeft).toEqual([0, 0, -0.005]);
  });

  it.each([
    [['contempt'], /unknown expression "contempt"; allowed: joy/],
    [['joy', '--intensity', '-1'], /--intensity must be a finite number ≥ 0, got "-1"/],
    [['joy', '--intensity', 'abc'], /got "abc"/],
    [['joy', '--intensity'], /needs a value/],
    [['joy', '--bogus'], /unknown option --bogus/],
    [[], /missing expression id/],
  ])('%j exits 2 with the error on stderr and nothing on stdout', (args, message) => {
    const r = cli(...args);
    expect(r.status).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr).toMatch(message);
  });
});
