/**
 * `npm run bench -- start`: how long the results server takes from `node` to listening, compiled
 * (dist-server/server/main.js, as a production install runs it; built first with `npm run build:server`)
 * and from source under tsx (a development install's `npm start`). Each start is a fresh process on an
 * empty SQLite data directory, to the line that prints its URL; the two are alternated, median of the
 * repetitions. Driven by src/server/harness.ts like the tests.
 */
import { execFileSync } from 'node:child_process';
import { loadavg } from 'node:os';
import { spawnServer, tempDir } from '../src/server/harness.js';
import type { BenchOptions } from './lib/context.js';
import { ROOT } from './lib/context.js';
import type { Figure } from './lib/figures.js';
import { median } from './lib/stats.js';

const VARIANTS = [
  { key: 'compiled', label: 'compiled, plain node', args: ['dist-server/server/main.js'] },
  { key: 'tsx', label: 'from source under tsx', args: ['--import', 'tsx', 'src/server/main.ts'] },
] as const;

/** Start-up time of the server, compiled and under tsx. */
export async function benchStart(o: BenchOptions): Promise<Figure[]> {
  execFileSync('npm', ['run', 'build:server'], { cwd: ROOT, stdio: ['ignore', 'ignore', 'inherit'] });
  const reps = o.quick ? 3 : 9;
  const load0 = loadavg()[0]!.toFixed(1);
  const ms: Record<string, number[]> = { compiled: [], tsx: [] };
  for (let i = 0; i < reps; i++)
    for (const v of VARIANTS) {
      const tmp = tempDir('emoface-bench-start-');
      try {
        const t0 = performance.now();
        const child = await spawnServer(tmp.dir, {}, { args: v.args });
        ms[v.key]!.push(performance.now() - t0);
        child.proc.kill('SIGTERM');
        await child.exited;
      } finally {
        tmp.cleanup();
      }
    }
  const load = `load average ${load0} → ${loadavg()[0]!.toFixed(1)} (2 cores shared)`;
  return VARIANTS.map((v) => {
    const xs = ms[v.key]!;
    return {
      id: `start.server.${v.key}`,
      section: '6 server',
      label: `server start to listening, ${v.label}`,
      value: median(xs),
      unit: 'ms',
      better: 'lower',
      detail: `median of ${xs.length} starts (min ${Math.min(...xs).toFixed(0)}, max ${Math.max(...xs).toFixed(0)} ms), empty SQLite data directory; ${load}`,
      digits: 0,
    } satisfies Figure;
  });
}
