/**
 * §4 Rendering: the 60-stimulus set of the paper's protocol with the render command's batch mode
 * (`npm run -s render -- --batch spec.json --out dir`, one browser for the set) against one browser
 * launch per image (`npm run -s render -- --expression … --out …` per image, as a shell loop would).
 * Launch-per-image is timed on a sample of images (one per condition) and scaled to 60.
 */
import { spawn } from 'node:child_process';
import { mkdtempSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { DEFAULT_PROTOCOL } from '../src/study/protocol.js';
import type { Figure } from './lib/figures.js';
import { timedNpmRun, type TimedRun } from './lib/npm-run.js';
import { ROOT, type BenchOptions } from './lib/context.js';
import { mean, median, repeat, spread } from './lib/stats.js';

let rebuilds = 0;

/**
 * Runs `npm run -s render -- …args`; resolves with the wall seconds and stderr. Rejects on failure. A run
 * in which the command rebuilt dist/ (other work changed the sources meanwhile) is set aside and run
 * again, up to three times.
 */
async function render(args: readonly string[]): Promise<{ seconds: number; stderr: string }> {
  for (let attempt = 1; ; attempt++) {
    const r = await renderOnce(args);
    if (!r.rebuilt) return r;
    rebuilds++;
    if (attempt === 3)
      throw new Error('the render command rebuilt dist/ three times in a row (sources keep changing)');
  }
}

async function renderOnce(args: readonly string[]): Promise<TimedRun & { rebuilt: boolean }> {
  const r = await timedNpmRun('render', args);
  return { ...r, rebuilt: /building the app/.test(r.stderr) };
}

export async function benchRender(o: BenchOptions): Promise<Figure[]> {
  const dir = mkdtempSync(join(tmpdir(), 'emoface-bench-render-'));
  rebuilds = 0;
  try {
    const spec = join(dir, 'spec.json');
    writeFileSync(spec, JSON.stringify({ protocol: 'broekens2010' }));
    const p = DEFAULT_PROTOCOL;
    const count = p.conditions.length * p.expressions.length;
    // Warm-up: one image (builds dist/ if it is stale, warms the file cache); not timed.
    await new Promise<void>((resolve, reject) => {
      const w = spawn(
        'npm',
        ['run', '-s', 'render', '--', '--expression', 'joy', '--out', join(dir, 'warm.png')],
        {
          cwd: ROOT,
          stdio: 'ignore',
        },
      );
      w.once('exit', (c) => (c === 0 ? resolve() : reject(new Error(`warm-up render exited ${c}`))));
    });
    const inSession: number[] = [];
    const batch = await repeat(
      async (i) => {
        const out = join(dir, `batch-${i}`);
        const r = await render(['--batch', spec, '--out', out]);
        const n = readdirSync(out).filter((f) => f.endsWith('.png')).length;
        if (n !== count) throw new Error(`batch wrote ${n} images, expected ${count}`);
        const m = /rendered \d+ stimuli in ([\d.]+) s/.exec(r.stderr);
        if (m) inSession.push(Number(m[1]));
        return r.seconds;
      },
      { warmup: 0, reps: o.quick ? 1 : 2 },
    );
    const sample = p.conditions.map((c, i) => ({
      c,
      expression: p.expressions[(3 * i) % p.expressions.length]!,
    }));
    const single: number[] = [];
    for (const { c, expression } of o.quick ? sample.slice(0, 2) : sample) {
      const r = await render([
        '--head',
        c.head,
        '--expression',
        expression,
        '--intensity',
        String(p.gains[c.gain]),
        '--distance',
        String(c.distance),
        '--view',
        c.view,
        '--out',
        join(dir, `single-c${c.id}-${expression}.png`),
      ]);
      single.push(r.seconds);
    }
    const batchS = median(batch);
    const perLaunch = mean(single);
    return [
      {
        id: 'render.batchSeconds',
        section: '4 render',
        label: `batch: the ${count}-stimulus set, whole command`,
        value: batchS,
        unit: 's',
        goal: { op: '<=', value: 15 },
        detail: `${spread(batch, 1)} s (npm + tsx start, browser launch, ${count} renders, PNG writes); inside the session: ${inSession.length ? spread(inSession, 1) : 'n/a'} s`,
        digits: 1,
      },
      {
        id: 'render.batchImagesPerSecond',
        section: '4 render',
        label: 'batch: images per second',
        value: count / batchS,
        unit: 'img/s',
        better: 'higher',
        detail: `${count} ÷ median batch seconds`,
        digits: 2,
      },
      {
        id: 'render.launchPerImageSeconds',
        section: '4 render',
        label: 'one launch per image: seconds per image',
        value: perLaunch,
        unit: 's',
        better: 'lower',
        detail: `${spread(single, 2)} s over ${single.length} images (one per condition); the set would take ≈ ${(count * perLaunch).toFixed(0)} s (${(1 / perLaunch).toFixed(2)} img/s)`,
        digits: 2,
      },
      {
        id: 'render.speedup',
        section: '4 render',
        label: 'batch vs one launch per image',
        value: (count * perLaunch) / batchS,
        unit: '×',
        goal: { op: '>=', value: 4 },
        detail: `${count} × mean seconds per launched image ÷ median batch seconds; ${rebuilds} run(s) set aside because the command rebuilt dist/`,
        digits: 1,
      },
    ];
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
