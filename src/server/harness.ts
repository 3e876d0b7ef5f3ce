/**
 * Drives the results server on loopback, for its tests (tests/server/, tests/e2e/) and its benchmark
 * (bench/server.ts): the server as a child process the way `npm start` runs it, simulated participants,
 * a fetch client and a lean keep-alive one, CPU time from /proc, temporary data directories.
 * Never imported by the server itself.
 */
import { spawn, type ChildProcess } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { request, type Agent } from 'node:http';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { DEFAULT_PROTOCOL } from '../study/protocol.js';
import type { ResultsDocument, TrialRecord } from '../study/session.js';
import { simulateParticipant } from '../study/simulate.js';
import { SERVER_NODE_FLAGS } from './node-flags.js';

const ROOT = new URL('../..', import.meta.url).pathname;

/** The admin token of every harness server (32 characters; never a real deployment's). */
export const ADMIN = 'test-admin-token-0123456789abcdef';

/** A fresh temporary directory; removed by the returned cleanup. */
export function tempDir(prefix = 'emoface-server-'): { dir: string; cleanup: () => void } {
  const dir = mkdtempSync(join(tmpdir(), prefix));
  return { dir, cleanup: () => rmSync(dir, { recursive: true, force: true }) };
}

/** A simulated participant's session: the create body (no trials) and the trials to PUT. */
export function participant(id: string): {
  body: Omit<ResultsDocument, 'trials'>;
  trials: TrialRecord[];
  doc: ResultsDocument;
} {
  const doc = simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: id });
  const { trials, ...rest } = doc;
  const body = { ...rest, session: { ...rest.session, completedAt: null } };
  return { body, trials, doc };
}

/** The response of {@link call}. */
export interface Reply {
  status: number;
  headers: Headers;
  json: Record<string, unknown>;
  text: string;
}

/** One request to the server; the body is sent as JSON unless it is a string. */
export async function call(
  base: string,
  method: string,
  path: string,
  o: { token?: string; body?: unknown; headers?: Record<string, string> } = {},
): Promise<Reply> {
  const headers: Record<string, string> = { ...o.headers };
  if (o.token !== undefined) headers.authorization = `Bearer ${o.token}`;
  let body: string | undefined;
  if (o.body !== undefined) {
    body = typeof o.body === 'string' ? o.body : JSON.stringify(o.body);
    headers['content-type'] ??= 'application/json';
  }
  const res = await fetch(base + path, { method, headers, ...(body !== undefined ? { body } : {}) });
  const text = await res.text();
  let json: Record<string, unknown> = {};
  try {
    json = JSON.parse(text) as Record<string, unknown>;
  } catch {
    /* not JSON (CSV, HTML) */
  }
  return { status: res.status, headers: res.headers, json, text };
}

/** Creates a session for `body`; returns its id and token. Throws unless 201. */
export async function createSession(
  base: string,
  body: unknown,
): Promise<{ sessionId: string; token: string }> {
  const r = await call(base, 'POST', '/api/sessions', { body });
  if (r.status !== 201) throw new Error(`create session: ${r.status} ${r.text}`);
  return r.json as { sessionId: string; token: string };
}

/** CPU time (user + system, ms) a process has used, from /proc on Linux; NaN elsewhere. */
export function cpuMs(pid: number | undefined): number {
  const stat = `/proc/${pid}/stat`;
  if (pid === undefined || !existsSync(stat)) return NaN;
  const f = readFileSync(stat, 'utf8').split(') ')[1]!.split(' ');
  return ((Number(f[11]) + Number(f[12])) * 1000) / 100; // clock ticks of 10 ms
}

/** A lean JSON PUT/POST over a keep-alive agent (fetch costs the client more CPU than the server spends). */
export function send(
  agent: Agent,
  url: URL,
  method: string,
  path: string,
  token: string,
  body?: unknown,
): Promise<number> {
  const text = body === undefined ? '' : JSON.stringify(body);
  return new Promise((resolve, reject) => {
    const req = request(
      {
        agent,
        host: url.hostname,
        port: url.port,
        method,
        path,
        headers: {
          authorization: `Bearer ${token}`,
          ...(text ? { 'content-type': 'application/json', 'content-length': Buffer.byteLength(text) } : {}),
        },
      },
      (res) => {
        res.resume();
        res.on('end', () => resolve(res.statusCode ?? 0));
      },
    );
    req.on('error', reject);
    req.end(text);
  });
}

/** A running child server. */
export interface ChildServer {
  readonly proc: ChildProcess;
  readonly url: string;
  readonly output: () => string;
  /** Waits for the process to exit. */
  readonly exited: Promise<void>;
}

/** Which server {@link spawnServer} starts, and where. */
export interface SpawnOptions {
  /** Working directory, i.e. the install whose dist/ and data it uses. Default: this repository. */
  readonly cwd?: string;
  /**
   * Arguments of `node` after {@link SERVER_NODE_FLAGS}, which every server started here runs with.
   * Default `['--import', 'tsx', 'src/server/main.ts']`: the source, as `npm start` runs it in a
   * development install; `['dist-server/server/main.js']` is the compiled server.
   */
  readonly args?: readonly string[];
}

/**
 * Starts the server (by default from source, as `npm start` runs it in a development install) on a free
 * loopback port over `dataDir`, with the {@link ADMIN} token, no build, no rate limit and no session or
 * connection limit (`env` overrides; `EMOFACE_NO_BUILD: ''` keeps the build check); resolves once it
 * prints its URL, rejects after 30 s or when it exits first.
 */
export function spawnServer(
  dataDir: string,
  env: Record<string, string> = {},
  options: SpawnOptions = {},
): Promise<ChildServer> {
  const proc = spawn(
    process.execPath,
    [...SERVER_NODE_FLAGS, ...(options.args ?? ['--import', 'tsx', 'src/server/main.ts'])],
    {
      cwd: options.cwd ?? ROOT,
      env: {
        ...process.env,
        PORT: '0',
        HOST: '127.0.0.1',
        EMOFACE_DATA: dataDir,
        EMOFACE_ADMIN_TOKEN: ADMIN,
        EMOFACE_NO_BUILD: '1',
        EMOFACE_RATE_LIMIT: '0',
        EMOFACE_SESSIONS_PER_HOUR: '0',
        EMOFACE_MAX_CONNECTIONS: '0',
        ...env,
      },
      stdio: ['ignore', 'pipe', 'pipe'],
    },
  );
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
