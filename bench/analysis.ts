/**
 * §5 Analysis: wall time of the full report (`emoface-analysis report`, every table, statistic and
 * figure) for n = 19 and n = 1000 simulated participants. The participants come from the study's own
 * simulator (src/study/simulate.ts, one results file each, as the study writes them); making them is not
 * timed. CPU time (user + system of the report process) is reported beside the wall time.
 */
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { DEFAULT_PROTOCOL } from '../src/study/protocol.js';
import { simulateParticipant } from '../src/study/simulate.js';
import type { Figure } from './lib/figures.js';
import { ROOT, type BenchOptions } from './lib/context.js';
import { median, repeat, spread } from './lib/stats.js';

const VENV = join(ROOT, 'analysis/.venv/bin');

/** Times one report with the venv's python: wall and CPU seconds (getrusage of the child). */
function report(input: string, out: string): Promise<{ wall: number; cpu: number }> {
  const script = [
    'import resource, subprocess, sys, time',
    't = time.perf_counter()',
    'r = subprocess.run(sys.argv[1:])',
    'w = time.perf_counter() - t',
    'u = resource.getrusage(resource.RUSAGE_CHILDREN)',
    'print(w, u.ru_utime + u.ru_stime)',
    'sys.exit(r.returncode)',
  ].join('\n');
  return new Promise((resolve, reject) => {
    const p = spawn(
      join(VENV, 'python'),
      ['-c', script, join(VENV, 'emoface-analysis'), 'report', input, '--out', out, '-q'],
      {
        cwd: ROOT,
        stdio: ['ignore', 'pipe', 'pipe'],
      },
    );
    let stdout = '';
    let stderr = '';
    p.stdout.on('data', (c: Buffer) => (stdout += c.toString()));
    p.stderr.on('data', (c: Buffer) => (stderr += c.toString()));
    p.once('exit', (code) => {
      const [wall, cpu] = (stdout.trim().split('\n').pop() ?? '').split(/\s+/).map(Number);
      if (code !== 0 || !Number.isFinite(wall))
        reject(new Error(`report exited ${code}: ${stderr.slice(-500)}`));
      else resolve({ wall: wall!, cpu: cpu! });
    });
  });
}

/** Writes `n` simulated participants' results files into a new folder. */
function simulate(dir: string, n: number): string {
  const out = join(dir, `n${n}`);
  mkdirSync(out);
  for (let i = 0; i < n; i++) {
    const doc = simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: `bench-${i}`, seed: i + 1 });
    writeFileSync(join(out, `p${String(i).padStart(4, '0')}.json`), JSON.stringify(doc));
  }
  return out;
}

export async function benchAnalysis(o: BenchOptions): Promise<Figure[]> {
  if (!existsSync(join(VENV, 'emoface-analysis')))
    throw new Error(
      'analysis/.venv is missing: run `bash analysis/run-tests.sh` or `npm run analyze -- --help` once',
    );
  const dir = mkdtempSync(join(tmpdir(), 'emoface-bench-analysis-'));
  try {
    const figures: Figure[] = [];
    for (const n of o.quick ? [19] : [19, 1000]) {
      const input = simulate(dir, n);
      const cpu: number[] = [];
      const wall = await repeat(
        async (i) => {
          const r = await report(input, join(dir, `report-${n}-${i}`));
          if (i >= 0) cpu.push(r.cpu);
          return r.wall;
        },
        // n = 1000 takes minutes on a shared 2-core machine: no warm-up, one run.
        n > 100 ? { warmup: 0, reps: 1 } : { warmup: 1, reps: o.quick ? 1 : 3 },
      );
      figures.push({
        id: `analysis.report.${n}`,
        section: '5 analysis',
        label: `full report, n = ${n} simulated participants`,
        value: median(wall),
        unit: 's',
        // Issue 18: n = 1000 in at most 60 s (107 s before the compiled schema check).
        ...(n === 1000 ? { goal: { op: '<=' as const, value: 60 } } : {}),
        better: 'lower',
        detail: `wall ${spread(wall, 1)} s; CPU ${spread(cpu, 1)} s (python start, validation, statistics, figures)`,
        digits: 1,
      });
    }
    return figures;
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
