/**
 * Shared setup of the server tests: an in-process server, the admin export and its validator. The rest
 * (child server, participants, clients, temp directories) is src/server/harness.ts, shared with the bench.
 */
import { join } from 'node:path';
import pg from 'pg';
import { inject } from 'vitest';
import Ajv2020 from 'ajv/dist/2020.js';
import addFormats from 'ajv-formats';
import type { ServerConfig } from '../../src/server/config.js';
import { startServer, type RunningServer } from '../../src/server/server.js';
import { ADMIN, call, tempDir } from '../../src/server/harness.js';
import { readSchema } from '../../src/server/validate.js';
import type { ResultsDocument } from '../../src/study/session.js';

export const ROOT = new URL('../..', import.meta.url).pathname;

/** A test configuration: loopback, a free port, no build, no rate limit unless asked. */
export function testConfig(dataDir: string, over: Partial<ServerConfig> = {}): ServerConfig {
  return {
    port: 0,
    host: '127.0.0.1',
    dataDir,
    distDir: join(ROOT, 'tests/server/fixtures/site'),
    adminToken: ADMIN,
    rateLimitPerMinute: 0,
    sessionsPerHour: 0,
    maxDataMb: 0,
    maxConnectionsPerClient: 0,
    trustProxy: false,
    corsOrigins: [],
    databaseUrl: undefined,
    sessionSecret: undefined,
    headCatalogue: undefined,
    noBuild: true,
    ...over,
  };
}

/**
 * The store these tests run on: 'postgres' in vitest's `postgres` project (vitest.config.ts), on the
 * throwaway cluster of tests/server/pg-setup.ts; 'sqlite' otherwise.
 */
export const STORE: 'sqlite' | 'postgres' =
  process.env.EMOFACE_TEST_STORE === 'postgres' ? 'postgres' : 'sqlite';

const databases = new Map<string, string>();
let created = 0;

/** A new empty database on the test cluster; its URL. */
export async function freshDatabase(): Promise<string> {
  const admin = inject('pgUrl');
  if (!admin) throw new Error('no PostgreSQL cluster for this run (tests/server/pg-setup.ts)');
  const name = `t_${process.pid}_${Date.now().toString(36)}_${++created}`;
  const c = new pg.Client({ connectionString: admin });
  await c.connect();
  try {
    await c.query(`CREATE DATABASE "${name}"`);
  } finally {
    await c.end();
  }
  return admin.replace(/\/[^/]*$/, `/${name}`);
}

/**
 * The environment that puts a server on this run's store for `dataDir`: nothing for SQLite (the data
 * directory is the store); for PostgreSQL, EMOFACE_DATABASE_URL of a database of its own, the same
 * one each time for the same `dataDir` (a restarted server finds its data).
 */
export async function storeEnv(dataDir: string): Promise<Record<string, string>> {
  if (STORE === 'sqlite') return {};
  let url = databases.get(dataDir);
  if (url === undefined) {
    url = await freshDatabase();
    databases.set(dataDir, url);
  }
  return { EMOFACE_DATABASE_URL: url };
}

/** Starts an in-process server on a temp data directory (or `dataDir`), on this run's {@link STORE}. */
export async function startTest(
  over: Partial<ServerConfig> = {},
  dataDir?: string,
): Promise<RunningServer & { dataDir: string; cleanup: () => Promise<void> }> {
  const tmp = dataDir ? undefined : tempDir();
  const dir = dataDir ?? tmp!.dir;
  const logs: string[] = [];
  const env = await storeEnv(dir);
  const s = await startServer(testConfig(dir, { databaseUrl: env.EMOFACE_DATABASE_URL, ...over }), (m) =>
    logs.push(m),
  );
  return Object.assign(s, {
    dataDir: dir,
    logs,
    cleanup: async () => {
      await s.close();
      tmp?.cleanup();
    },
  });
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
  for (const f of [
    'heads.schema.json',
    'protocol.schema.json',
    'results.schema.json',
    'results-export.schema.json',
  ])
    ajv.addSchema(readSchema(f));
  return ajv.getSchema('https://emoface.dev/schemas/results-export.schema.json')!;
}

/** The message `fn` throws, or `'accepted'` when it returns (for tables of refused inputs). */
export function thrownMessage(fn: () => void): string {
  try {
    fn();
  } catch (err) {
    return (err as Error).message;
  }
  return 'accepted';
}
