/**
 * §6 Observer: the machine observer (`npm run -s observe`, docs/observer.md) on the paper's 60 stimuli
 * (the broekens2010 protocol's render batch), whole command: npm + tsx start, Chromium, the model, 60
 * images. The stimuli are rendered first and not timed here (that is §4 render).
 */
import { mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { DEFAULT_PROTOCOL } from '../src/study/protocol.js';
import type { BenchOptions } from './lib/context.js';
import type { Figure } from './lib/figures.js';
import { timedNpmRun } from './lib/npm-run.js';
import { median, repeat, spread } from './lib/stats.js';

interface Observations {
  readonly model: { readonly backend: string };
  readonly timing: { readonly setupSeconds: number; readonly secondsPerImage: number };
  readonly images: readonly unknown[];
}

export async function benchObserve(o: BenchOptions): Promise<Figure[]> {
  const dir = mkdtempSync(join(tmpdir(), 'emoface-bench-observe-'));
  try {
    const spec = join(dir, 'spec.json');
    writeFileSync(spec, JSON.stringify({ protocol: 'broekens2010' }));
    const stimuli = join(dir, 'stimuli');
    await timedNpmRun('render', ['--batch', spec, '--out', stimuli]);
    const pngs = readdirSync(stimuli)
      .filter((f) => f.endsWith('.png'))
      .map((f) => join(stimuli, f));
    const count = DEFAULT_PROTOCOL.conditions.length * DEFAULT_PROTOCOL.expressions.length;
    if (pngs.length !== count) throw new Error(`the batch wrote ${pngs.length} images, expected ${count}`);
    let last: Observations | null = null;
    const runs = await repeat(
      async (i) => {
        const out = join(dir, `observed-${i}`);
        const r = await timedNpmRun('observe', [...pngs, '--out', out]);
        last = JSON.parse(readFileSync(join(out, 'observations.json'), 'utf8')) as Observations;
        return r.seconds;
      },
      { warmup: 0, reps: o.quick ? 1 : 2 },
    );
    const obs = last as Observations | null;
    if (!obs) throw new Error('observe wrote no observations.json');
    o.facts['observe.backend'] = obs.model.backend;
    return [
      {
        id: 'observe.batchSeconds',
        section: '9 observe',
        label: `observer: the ${count}-stimulus set, whole command`,
        value: median(runs),
        unit: 's',
        goal: { op: '<=', value: 60 },
        detail: `${spread(runs, 1)} s; backend ${obs.model.backend}; model set-up ${obs.timing.setupSeconds} s, ${obs.timing.secondsPerImage} s per image; ${obs.images.length} of ${count} images with a detected face`,
        digits: 1,
      },
    ];
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
