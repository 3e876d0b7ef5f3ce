/**
 * The production install, step by step as docs/server.md ("Production install") tells an operator:
 *  1. a clean clone of the repository at HEAD (committed files only, as CI sees them: no dist/, no
 *     dist-server/, no node_modules; commit first to test a change) gets the development install (this
 *     checkout's node_modules) and runs `npm run release`;
 *  2. the tarball is unpacked elsewhere and `npm ci --omit=dev` installs it (from the npm cache where
 *     it can: --prefer-offline), compiling better-sqlite3;
 *  3. the compiled server runs under plain node, with no TypeScript tooling and no vite on disk:
 *     health, the study page, one participant's trial acknowledged and in the admin export, then
 *     SIGTERM and exit 0.
 * About two minutes on a 2-core machine, most of it the C compiler on SQLite.
 */
import { execFileSync } from 'node:child_process';
import {
  existsSync,
  mkdirSync,
  mkdtempSync,
  readFileSync,
  readdirSync,
  renameSync,
  rmSync,
  statSync,
  symlinkSync,
} from 'node:fs';
import { builtinModules } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { ADMIN, call, createSession, participant, tempDir } from '../../src/server/harness.js';
import { SERVER_NODE_FLAGS } from '../../src/server/node-flags.js';
import { childServers } from './children.js';
import { ROOT, exportAll } from './helpers.js';

const spawnServer = childServers();
let tmp = '';
let prod = ''; // the unpacked release, installed
const data = tempDir('emoface-prod-data-');
let installLog = '';
let head = '';

/** A clean plain-node environment: nothing of this test run's module resolution leaks in. */
const PLAIN = { NODE_OPTIONS: '', NODE_PATH: '', EMOFACE_NO_BUILD: '' };
const COMPILED = ['dist-server/server/main.js'];

const run = (cmd: string, args: string[], cwd: string) =>
  execFileSync(cmd, args, {
    cwd,
    encoding: 'utf8',
    stdio: ['ignore', 'pipe', 'pipe'],
    env: { ...process.env, ...PLAIN, npm_config_loglevel: 'warn' },
  });

/** Bytes of the files under `dir`, each hard-linked file once (as du counts them); links not followed. */
function du(dir: string, seen = new Set<number>()): number {
  let n = 0;
  for (const e of readdirSync(dir, { withFileTypes: true })) {
    const p = join(dir, e.name);
    if (e.isDirectory()) n += du(p, seen);
    else if (e.isFile()) {
      const st = statSync(p);
      if (!seen.has(st.ino)) n += st.size;
      seen.add(st.ino);
    }
  }
  return n;
}

beforeAll(() => {
  tmp = mkdtempSync(join(tmpdir(), 'emoface-prod-'));
  const tree = join(tmp, 'clone');
  head = execFileSync('git', ['-C', ROOT, 'rev-parse', 'HEAD'], { encoding: 'utf8' }).trim();
  execFileSync('git', ['clone', '--quiet', '--no-checkout', ROOT, tree]);
  execFileSync('git', ['-C', tree, 'checkout', '--quiet', head]);
  expect(existsSync(join(tree, 'dist'))).toBe(false);
  symlinkSync(join(ROOT, 'node_modules'), join(tree, 'node_modules')); // the build machine's `npm install`
  const released = run('npm', ['run', 'release'], tree);
  const tarball = /release: (\S+\.tgz)/.exec(released)?.[1];
  expect(tarball, released).toBeDefined();

  const opt = join(tmp, 'opt');
  mkdirSync(opt);
  run('tar', ['-xzf', tarball!], opt);
  const [unpacked] = readdirSync(opt);
  prod = join(opt, unpacked!);
  const t0 = performance.now();
  installLog = run(
    'npm',
    ['ci', '--omit=dev', '--ignore-scripts=false', '--prefer-offline', '--no-audit', '--no-fund'],
    prod,
  );
  console.log(`npm ci --omit=dev: ${((performance.now() - t0) / 1000).toFixed(0)} s`);
}, 400_000);
afterAll(() => {
  if (tmp) rmSync(tmp, { recursive: true, force: true });
  data.cleanup();
});

describe('the production install (npm run release → npm ci --omit=dev → node)', () => {
  it('holds the builds and the run-time dependencies, and no development tool', () => {
    for (const f of ['dist/index.html', 'dist/study.html', COMPILED[0]!, 'schemas/results.schema.json'])
      expect(existsSync(join(prod, f)), f).toBe(true);
    expect(existsSync(join(prod, 'src')), 'no TypeScript sources in a release').toBe(false);
    const release = JSON.parse(readFileSync(join(prod, 'release.json'), 'utf8')) as Record<string, unknown>;
    expect(release).toMatchObject({ commit: head, dirty: false });

    const nm = join(prod, 'node_modules');
    expect(existsSync(join(nm, 'better-sqlite3/build/Release/better_sqlite3.node')), installLog).toBe(true);
    expect(existsSync(join(nm, 'pg/package.json'))).toBe(true);
    const probe = `import pg from 'pg'; import Database from 'better-sqlite3';
      console.log(typeof pg.Pool, new Database(':memory:').prepare('select 41 + 1 as n').get().n);`;
    expect(run(process.execPath, ['--input-type=module', '-e', probe], prod).trim()).toBe('function 42');
    for (const tool of [
      'tsx',
      'vite',
      'typescript',
      'vitest',
      'esbuild',
      'rolldown',
      'eslint',
      'three',
      'ajv',
    ])
      expect(existsSync(join(nm, tool)), `${tool} is a development tool`).toBe(false);
    // Every installed package is one the lockfile has outside the development dependencies.
    const lock = JSON.parse(readFileSync(join(prod, 'package-lock.json'), 'utf8')) as {
      packages: Record<string, { dev?: boolean; link?: boolean }>;
    };
    const installed = JSON.parse(readFileSync(join(nm, '.package-lock.json'), 'utf8')) as {
      packages: Record<string, unknown>;
    };
    const paths = Object.keys(installed.packages);
    for (const p of paths) expect(lock.packages[p]?.dev, p).not.toBe(true);
    const packages = paths.filter((p) => p.startsWith('node_modules/') && !lock.packages[p]?.link);
    const mib = du(nm) / 2 ** 20;
    console.log(`production node_modules: ${packages.length} packages, ${mib.toFixed(1)} MiB`);
    expect(mib).toBeLessThan(40); // better-sqlite3 with its build (~28 MiB) and pg: a new dependency shows here
  });

  it('the compiled server imports only node built-ins and deploy/package.json’s dependencies', () => {
    const runtime = Object.keys(
      (JSON.parse(readFileSync(join(prod, 'deploy/package.json'), 'utf8')) as { dependencies: object })
        .dependencies,
    );
    const dir = join(prod, 'dist-server/server');
    const specifiers = new Set<string>();
    for (const f of readdirSync(dir).filter((f) => f.endsWith('.js'))) {
      const code = readFileSync(join(dir, f), 'utf8');
      for (const re of [
        /^\s*(?:import|export)\b[^'"]*?from\s*["']([^"']+)["']/gm,
        /\b(?:import|require)\(\s*["']([^"']+)["']\s*\)/g,
      ])
        for (const m of code.matchAll(re)) specifiers.add(m[1]!);
    }
    const bare = [...specifiers].filter((s) => !s.startsWith('.') && !s.startsWith('node:'));
    expect(bare.filter((s) => !builtinModules.includes(s) && !runtime.includes(s.split('/')[0]!))).toEqual(
      [],
    );
    expect(bare).toEqual(expect.arrayContaining(runtime)); // the audit reads the bundle's imports at all
  });

  it('serves health, the study, one participant’s trial into the admin export; SIGTERM exits 0', async () => {
    const server = await spawnServer(data.dir, PLAIN, { cwd: prod, args: COMPILED });
    expect(server.output()).not.toMatch(/building/);
    expect((await call(server.url, 'GET', '/api/health')).json).toEqual({ ok: true });
    const page = await call(server.url, 'GET', '/study.html');
    expect(page.status).toBe(200);
    expect(page.headers.get('content-type')).toMatch(/text\/html/);
    const script = /<script type="module"[^>]* src="([^"]+)"/.exec(page.text)?.[1];
    expect(script, page.text).toBeDefined();
    expect((await call(server.url, 'GET', script!)).status).toBe(200);
    expect((await call(server.url, 'GET', '/api/openapi.json')).json.openapi).toBe('3.1.0');
    expect((await call(server.url, 'GET', '/api/schemas/results.schema.json')).status).toBe(200);

    const p = participant('production-1');
    const s = await createSession(server.url, p.body);
    const put = await call(server.url, 'PUT', `/api/sessions/${s.sessionId}/trials/0`, {
      token: s.token,
      body: p.trials[0],
    });
    expect(put.status).toBe(201);
    const [doc] = (await exportAll(server.url)).results;
    expect(doc!.participant.id).toBe('production-1');
    expect(doc!.trials).toEqual([p.trials[0]]);

    server.proc.kill('SIGTERM');
    await server.exited;
    expect(server.proc.exitCode, server.output()).toBe(0);
    expect(server.output()).toMatch(/SIGTERM, closing/);
  });

  it('`npm start` runs the compiled server; without a build it says what to do', async () => {
    const pkg = JSON.parse(readFileSync(join(prod, 'package.json'), 'utf8')) as {
      scripts: { start: string };
    };
    expect(pkg.scripts.start).toBe(`node ${SERVER_NODE_FLAGS.join(' ')} scripts/start.js`);
    const start = ['scripts/start.js']; // spawnServer puts SERVER_NODE_FLAGS before it, as npm start does
    const server = await spawnServer(data.dir, PLAIN, { cwd: prod, args: start });
    const list = await call(server.url, 'GET', '/api/admin/sessions', { token: ADMIN });
    expect(list.json.sessions).toHaveLength(1); // the same data directory as the test above
    server.proc.kill('SIGTERM');
    await server.exited;
    expect(server.proc.exitCode).toBe(0);

    renameSync(join(prod, 'dist'), join(prod, 'dist-away'));
    try {
      await expect(spawnServer(data.dir, PLAIN, { cwd: prod, args: start })).rejects.toThrow(
        /holds no built app and vite is not installed here .*npm run release/,
      );
    } finally {
      renameSync(join(prod, 'dist-away'), join(prod, 'dist'));
    }
    renameSync(join(prod, 'dist-server'), join(prod, 'dist-server-away'));
    try {
      await expect(spawnServer(data.dir, PLAIN, { cwd: prod, args: start })).rejects.toThrow(
        /no server to start here: tsx is not installed .*no compiled server/,
      );
    } finally {
      renameSync(join(prod, 'dist-server-away'), join(prod, 'dist-server'));
    }
  });
});
