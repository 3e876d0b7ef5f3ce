/** What every benchmark shares: the repo root, options, and the machine it runs on. */
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg, totalmem } from 'node:os';
import { resolve } from 'node:path';
import { chromiumExecutable } from '../../src/cli/chromium.js';

export const ROOT = resolve(import.meta.dirname, '../..');

/** Options of a benchmark run. */
export interface BenchOptions {
  /** Fewer repetitions (the regression check). */
  readonly quick: boolean;
  /** Collects facts found along the way (Chromium version, WebGL renderer). */
  readonly facts: Record<string, string>;
}

/** The machine, as docs/benchmarks.md records it. */
export function machine(): Record<string, string | number> {
  let cpu = cpus()[0]?.model ?? 'unknown';
  try {
    const m = /^model name\s*:\s*(.+)$/m.exec(readFileSync('/proc/cpuinfo', 'utf8'));
    if (m) cpu = m[1]!;
  } catch {
    /* not Linux */
  }
  let chromium = 'not found';
  try {
    chromium = execFileSync(chromiumExecutable(), ['--version'], {
      encoding: 'utf8',
      timeout: 20_000,
      stdio: ['ignore', 'pipe', 'ignore'],
    }).trim();
  } catch {
    /* reported as not found */
  }
  return {
    nproc: availableParallelism(),
    cpu,
    memoryGiB: Math.round((totalmem() / 2 ** 30) * 10) / 10,
    loadAverage1m: Math.round(loadavg()[0]! * 100) / 100,
    node: process.version,
    chromium,
  };
}
