/** The server as a child process (`node --import tsx src/server/main.ts`), as `npm start` runs it. */
import { spawn, type ChildProcess } from 'node:child_process';
import { ADMIN, ROOT } from './helpers.js';

/** A running child server. */
export interface ChildServer {
  readonly proc: ChildProcess;
  readonly url: string;
  readonly output: () => string;
  /** Waits for the process to exit. */
  readonly exited: Promise<void>;
}

/** Starts the server on a free loopback port over `dataDir`; resolves once it prints its URL. */
export function spawnServer(dataDir: string, env: Record<string, string> = {}): Promise<ChildServer> {
  const proc = spawn(process.execPath, ['--import', 'tsx', 'src/server/main.ts'], {
    cwd: ROOT,
    env: {
      ...process.env,
      PORT: '0',
      HOST: '127.0.0.1',
      EMOFACE_DATA: dataDir,
      EMOFACE_ADMIN_TOKEN: ADMIN,
      EMOFACE_NO_BUILD: '1',
      EMOFACE_RATE_LIMIT: '0',
      ...env,
    },
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let out = '';
  const exited = new Promise<void>((r) => proc.once('exit', () => r()));
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      proc.kill('SIGKILL');
      reject(new Error(`server did not start in 30 s:\n${out}`));
    }, 30_000);
    const onData = (c: Buffer) => {
      out += c.toString();
      const m = /listening on (http:\/\/127\.0\.0\.1:\d+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({ proc, url: m[1]!, output: () => out, exited });
      }
    };
    proc.stdout!.on('data', onData);
    proc.stderr!.on('data', (c: Buffer) => (out += c.toString()));
    proc.once('exit', (code, signal) => {
      clearTimeout(timer);
      reject(new Error(`server exited (${code ?? signal}) before listening:\n${out}`));
    });
  });
}
