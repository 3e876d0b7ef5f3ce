/** Runs a package.json script as a user would, timed: `npm run -s <script> -- …args`. */
import { spawn } from 'node:child_process';
import { ROOT } from './context.js';

/** What a timed run left: wall seconds (npm + tsx start included) and its stderr. */
export interface TimedRun {
  readonly seconds: number;
  readonly stderr: string;
}

/** Runs `npm run -s <script> -- …args` in the repo root; rejects naming the command when it exits non-zero. */
export function timedNpmRun(script: string, args: readonly string[]): Promise<TimedRun> {
  return new Promise((resolve, reject) => {
    const t0 = performance.now();
    const p = spawn('npm', ['run', '-s', script, '--', ...args], {
      cwd: ROOT,
      stdio: ['ignore', 'ignore', 'pipe'],
    });
    let stderr = '';
    p.stderr.on('data', (c: Buffer) => (stderr += c.toString()));
    p.once('exit', (code) => {
      const seconds = (performance.now() - t0) / 1000;
      if (code !== 0) reject(new Error(`${script} ${args.join(' ')} exited ${code}: ${stderr.slice(-500)}`));
      else resolve({ seconds, stderr });
    });
  });
}
