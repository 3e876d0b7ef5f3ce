import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { UsageError, parseObserveArgs } from '../../src/cli/observe-args.js';

const root = new URL('../..', import.meta.url).pathname;
const cli = (args: string[]) =>
  spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/observe.ts', ...args], {
    encoding: 'utf8',
    cwd: root,
  });

describe('observe arguments', () => {
  it('defaults: the WASM backend, min confidence 0.5', () => {
    expect(parseObserveArgs(['a.png', 'b.png', '--out', 'o'])).toEqual({
      files: ['a.png', 'b.png'],
      batch: null,
      out: 'o',
      backend: 'wasm',
      minConfidence: 0.5,
    });
  });

  it('parses --batch, --backend, --min-confidence and = forms', () => {
    expect(
      parseObserveArgs(['--batch=s.json', '--out', 'o', '--backend', 'cpu', '--min-confidence=0.3']),
    ).toEqual({
      files: [],
      batch: 's.json',
      out: 'o',
      backend: 'cpu',
      minConfidence: 0.3,
    });
  });

  it.each([
    [['a.png'], /--out <dir> is required/],
    [['--out', 'o'], /no images given/],
    [['a.png', '--batch', 's.json', '--out', 'o'], /either image files or --batch, not both/],
    [['a.png', '--out'], /--out needs a value/],
    [['a.png', '--out', 'o', '--backend', 'gpu'], /--backend must be one of wasm, cpu, webgl, got "gpu"/],
    [['a.png', '--out', 'o', '--min-confidence', '1.5'], /--min-confidence must be a number between 0 and 1/],
    [['a.png', '--out', 'o', '--min-confidence', 'x'], /--min-confidence must be a number/],
    [['a.png', '--out', 'o', '--size', '3'], /unknown option "--size"; allowed: --out, --batch/],
  ])('%j → %s', (argv, message) => {
    expect(() => parseObserveArgs(argv)).toThrow(UsageError);
    expect(() => parseObserveArgs(argv)).toThrow(message);
  });

  it('the command: bad arguments exit 2 with one line; nothing readable exits 1; nothing written', () => {
    const out = join(mkdtempSync(join(tmpdir(), 'observe-')), 'o');
    const bad = cli(['a.png', '--out', out, '--backend', 'gpu']);
    expect(bad.status).toBe(2);
    expect(bad.stderr.trim()).toBe('emoface observe: --backend must be one of wasm, cpu, webgl, got "gpu"');
    const missing = cli(['nope-1.png', 'nope-2.png', '--out', out]);
    expect(missing.status).toBe(1);
    expect(missing.stderr.trim().split('\n')).toEqual([
      'emoface observe: nope-1.png: no such file',
      'emoface observe: nope-2.png: no such file',
      'emoface observe: nothing could be read; nothing written',
    ]);
    expect(existsSync(out)).toBe(false);
  });
});
