import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { beforeAll, describe, expect, it } from 'vitest';
import { OBSERVER_LABELS } from '../../src/cli/observe-labels.js';
import { defaultJob } from '../../src/cli/render-args.js';
import { resolveHeadFile } from '../../src/cli/render-batch.js';
import { openRenderSession } from '../../src/cli/render.js';

const root = new URL('../..', import.meta.url).pathname;
const dir = mkdtempSync(join(tmpdir(), 'observe-e2e-'));
const cli = (args: string[]) =>
  spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/observe.ts', ...args], {
    encoding: 'utf8',
    cwd: root,
    timeout: 110_000,
  });
const at = (f: string) => join(dir, f);

beforeAll(async () => {
  // neutral and joy at 2.4 on the male head, frontal at 1 m (the render defaults), no idle motion
  const male = resolveHeadFile('male');
  const session = await openRenderSession([male]);
  try {
    for (const [name, expression] of [
      ['male-neutral.png', null],
      ['male-joy-2.4.png', 'joy'],
    ] as const)
      writeFileSync(
        at(name),
        await session.render({ ...defaultJob(), size: 384, idle: false, expression }, male),
      );
  } finally {
    await session.close();
  }
  const grey = new PNG({ width: 256, height: 256 });
  grey.data.fill(0x80);
  writeFileSync(at('grey.png'), PNG.sync.write(grey));
  writeFileSync(at('notes.png'), 'not a picture\n');
}, 180_000);

describe('npm run observe (face-api expression net in headless Chromium)', () => {
  it('observes the faces; a missing file, a non-image and a face-less image get one line each; exit 0', () => {
    const out = at('out');
    const r = cli(
      ['male-neutral.png', 'male-joy-2.4.png', 'grey.png', 'notes.png', 'gone.png', '--out', out].map((a) =>
        a.endsWith('.png') ? at(a) : a,
      ),
    );
    expect(r.status, r.stderr).toBe(0);
    const lines = r.stderr.split('\n');
    expect(lines.filter((l) => l.includes('gone.png'))).toEqual([
      `emoface observe: ${at('gone.png')}: no such file`,
    ]);
    expect(lines.filter((l) => l.includes('notes.png'))).toEqual([
      `emoface observe: ${at('notes.png')}: not an image (the browser cannot decode it)`,
    ]);
    expect(lines.filter((l) => l.includes('grey.png'))).toEqual([
      `emoface observe: ${at('grey.png')}: no face detected (256×256 px, min confidence 0.5)`,
    ]);

    const o = JSON.parse(readFileSync(join(out, 'observations.json'), 'utf8'));
    expect(o.model).toMatchObject({
      name: expect.stringContaining('face-api'),
      version: '1.7.15',
      backend: 'wasm',
    });
    expect(o.images.map((i: { file: string; expression: string }) => [i.file, i.expression])).toEqual([
      [at('male-neutral.png'), 'neutral'],
      [at('male-joy-2.4.png'), 'joy'],
    ]);
    for (const img of o.images) {
      expect(Object.keys(img.probabilities)).toEqual([...OBSERVER_LABELS]);
      const values = Object.values(img.probabilities) as number[];
      expect(values.reduce((s, x) => s + x, 0)).toBeCloseTo(1, 9);
      for (const x of values) expect(x).toBeGreaterThanOrEqual(0);
      expect(img.probabilities[img.top]).toBe(Math.max(...values));
      expect(img.score).toBeGreaterThan(0.5);
    }
    expect(o.skipped.map((s: { file: string }) => s.file)).toEqual([
      at('gone.png'),
      at('grey.png'),
      at('notes.png'),
    ]);
    expect(o.confusion.labels).toEqual([...OBSERVER_LABELS]);
    expect(o.confusion.expressions).toEqual(['neutral', 'joy']);
    expect(o.confusion.n).toEqual([1, 1]);
    expect(Object.keys(o.quality)).toEqual(['neutral', 'joy']);
    expect(o.quality.joy.quality).toBeCloseTo(o.images[1].probabilities.happy, 9);

    const png = PNG.sync.read(readFileSync(join(out, 'confusion.png')));
    expect(png.width).toBeGreaterThan(600);
    expect(png.height).toBeGreaterThan(150);
    expect(readFileSync(join(out, 'observations.md'), 'utf8')).toContain(
      '| expression | neutral | happy | sad | angry | fearful | disgusted | surprised | n | top-1 | quality |',
    );
  });

  it('exits 1 and writes nothing when no image shows a face', () => {
    const out = at('none');
    const r = cli([at('grey.png'), at('notes.png'), '--out', out]);
    expect(r.status).toBe(1);
    expect(r.stderr).toContain('no face was found in any image; nothing written');
    expect(existsSync(join(out, 'observations.json'))).toBe(false);
  });

  it('--batch renders the spec with the render command, then observes it, expressions from the manifest', () => {
    const spec = at('spec.json');
    writeFileSync(
      spec,
      JSON.stringify({
        defaults: { size: 384, idle: false },
        stimuli: [{ name: 'first', expression: 'surprised' }],
      }),
    );
    const out = at('batch');
    const r = cli(['--batch', spec, '--out', out]);
    expect(r.status, r.stderr).toBe(0);
    expect(existsSync(join(out, 'first.png'))).toBe(true);
    expect(existsSync(join(out, 'manifest.json'))).toBe(true);
    const o = JSON.parse(readFileSync(join(out, 'observations.json'), 'utf8'));
    expect(o.images).toHaveLength(1);
    expect(o.images[0].expression).toBe('surprised');
    expect(o.confusion.expressions).toEqual(['surprised']);
  });
});
