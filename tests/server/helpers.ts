/** Shared setup of the server tests: temp data directories, an in-process server, simulated participants. */
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { request, type Agent } from 'node:http';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import Ajv2020 from 'ajv/dist/2020.js';
import addFormats from 'ajv-formats';
import type { ServerConfig } from '../../src/server/config.js';
import { startServer, type RunningServer } from '../../src/server/server.js';
import { readSchema } from '../../src/server/validate.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import type { ResultsDocument, TrialRecord } from '../../src/study/session.js';
import { simulateParticipant } from '../../src/study/simulate.js';

export const ROOT = new URL('../..', import.meta.url).pathname;
export const ADMIN = 'test-admin-token-0123456789abcdef';

/** A fresh temporary directory; removed by the returned cleanup. */
export function tempDir(prefix = 'emoface-server-'): { dir: string; cleanup: () => void } {
  const dir = mkdtempSync(join(tmpdir(), prefix));
  return { dir, cleanup: () => rmSync(dir, { recursive: true, force: true }) };
}

/** A test configuration: loopback, a free port, no build, no rate limit unless asked. */
export function testConfig(dataDir: string, over: Partial<ServerConfig> = {}): ServerConfig {
  return {
    port: 0,
    host: '127.0.0.1',
    dataDir,
    distDir: join(ROOT, 'tests/server/fixtures/site'),
    adminToken: ADMIN,
    rateLimitPerMinute: 0,
    trustProxy: false,
    corsOrigins: [],
    noBuild: true,
    ...over,
  };
}

/** Starts an in-process server on a temp data directory (or `dataDir`). */
export async function startTest(
  over: Partial<ServerConfig> = {},
  dataDir?: string,
): Promise<RunningServer & { dataDir: string; cleanup: () => Promise<void> }> {
  const tmp = dataDir ? undefined : tempDir();
  const dir = dataDir ?? tmp!.dir;
  const logs: string[] = [];
  const s = await startServer(testConfig(dir, over), (m) => logs.push(m));
  return Object.assign(s, {
    dataDir: dir,
    logs,
    cleanup: async () => {
      await s.close();
      tmp?.cleanup();
    },
  });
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

/** The admin JSON export. */
export async function exportAll(
  base: string,
): Promise<{ results: ResultsDocument[] } & Record<string, unknown>> {
  const r = await call(base, 'GET', '/api/admin/export.json', { token: ADMIN });
  if (r.status !== 200) throw new Error(`export: ${r.status} ${r.text}`);
  return r.json as { results: ResultsDocument[] };
}

/** A validator of schemas/results-export.schema.json, compiled independently of the server's. */
export function exportValidator() {
  const ajv = new Ajv2020({ allErrors: true, strict: true });
  addFormats(ajv);
  for (const f of ['protocol.schema.json', 'results.schema.json', 'results-export.schema.json'])
    ajv.addSchema(readSchema(f));
  return ajv.getSchema('https://emoface.dev/schemas/results-export.schema.json')!;
}

/** Percentile (0–100) of a list of numbers, nearest rank. */
export function percentile(xs: readonly number[], p: number): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.max(0, Math.ceil((p / 100) * s.length) - 1))]!;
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
