import { mkdirSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { manifestExpressions, resolveInputs } from '../../src/cli/observe-input.js';

function fixture() {
  const dir = mkdtempSync(join(tmpdir(), 'observe-input-'));
  const set = join(dir, 'set');
  mkdirSync(set);
  for (const f of ['c1-joy.png', 'c1-odd.png', 'blank.png', 'notes.txt']) writeFileSync(join(set, f), 'x');
  writeFileSync(
    join(set, 'manifest.json'),
    JSON.stringify({
      stimuli: [
        { file: 'c1-joy.png', expression: 'joy' },
        { file: 'c1-odd.png', expression: 'evil' },
        { file: 'blank.png', expression: null },
      ],
    }),
  );
  writeFileSync(join(dir, 'female-sad-1.2.png'), 'x');
  writeFileSync(join(dir, 'photo.png'), 'x');
  return { dir, set };
}

describe('observe inputs', () => {
  it('reads expressions from the render manifest (null is neutral) before the file name', () => {
    const { set } = fixture();
    const m = manifestExpressions(set, () => {});
    expect(Object.fromEntries(m)).toEqual({
      'c1-joy.png': 'joy',
      'c1-odd.png': 'evil',
      'blank.png': 'neutral',
    });
  });

  it('expands directories to their PNGs (sorted), reads file names, and sets aside missing paths', () => {
    const { dir, set } = fixture();
    const { inputs, skipped } = resolveInputs(
      [set, join(dir, 'female-sad-1.2.png'), join(dir, 'photo.png'), join(dir, 'gone.png')],
      () => {},
    );
    expect(inputs.map((i) => [i.file.slice(dir.length + 1), i.expression, i.expressionFrom])).toEqual([
      ['set/blank.png', 'neutral', 'manifest'],
      ['set/c1-joy.png', 'joy', 'manifest'],
      ['set/c1-odd.png', 'evil', 'manifest'],
      ['female-sad-1.2.png', 'sad', 'file name'],
      ['photo.png', null, null],
    ]);
    expect(skipped).toEqual([{ file: join(dir, 'gone.png'), reason: 'no such file' }]);
  });

  it('an empty directory and a broken manifest each get one line', () => {
    const dir = mkdtempSync(join(tmpdir(), 'observe-input-'));
    mkdirSync(join(dir, 'empty'));
    writeFileSync(join(dir, 'manifest.json'), '{ not json');
    writeFileSync(join(dir, 'male-angry.png'), 'x');
    const lines: string[] = [];
    const { inputs, skipped } = resolveInputs([join(dir, 'empty'), join(dir, 'male-angry.png')], (l) =>
      lines.push(l),
    );
    expect(skipped).toEqual([{ file: join(dir, 'empty'), reason: 'a directory with no .png files' }]);
    expect(inputs.map((i) => i.expression)).toEqual(['angry']);
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/manifest\.json: ignored, not valid JSON/);
  });
});
