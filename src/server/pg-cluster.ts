/**
 * A throwaway PostgreSQL cluster for the server's tests (tests/server/pg-setup.ts) and its
 * benchmark (bench/server.ts): `initdb` into a temporary directory, `pg_ctl start` on a free
 * loopback port, removed by {@link PgCluster.stop}. Uses the binaries of the installed PostgreSQL
 * (Debian's `postgresql` package: /usr/lib/postgresql/<major>/bin; or $EMOFACE_PG_BIN). As root it runs
 * them as the `postgres` user (PostgreSQL refuses to run as root). Never imported by the server itself.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { chownSync, existsSync, mkdtempSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import pg from 'pg';

/** A running throwaway cluster. */
export interface PgCluster {
  /** postgres://postgres@127.0.0.1:<port>/postgres (trust authentication, loopback only). */
  readonly url: string;
  readonly port: number;
  /** A URL of database `name` on this cluster. */
  urlOf(name: string): string;
  /** Creates an empty database (the next of a counter unless named) and returns its URL. */
  createDatabase(name?: string): Promise<string>;
  /** Stops the cluster (immediate shutdown) and removes its directory. */
  stop(): void;
}

/** The directory of initdb and pg_ctl, or undefined when PostgreSQL is not installed. */
export function pgBinDir(): string | undefined {
  const env = process.env.EMOFACE_PG_BIN;
  if (env) return existsSync(join(env, 'initdb')) ? env : undefined;
  const base = '/usr/lib/postgresql';
  if (existsSync(base)) {
    const majors = readdirSync(base)
      .filter((d) => existsSync(join(base, d, 'bin', 'initdb')))
      .sort((a, b) => Number(b) - Number(a));
    if (majors.length) return join(base, majors[0]!, 'bin');
  }
  const r = spawnSync('pg_config', ['--bindir'], { encoding: 'utf8' });
  const dir = r.status === 0 ? r.stdout.trim() : '';
  return dir && existsSync(join(dir, 'initdb')) ? dir : undefined;
}

/** A free TCP port on loopback. */
export function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address() as { port: number };
      s.close(() => resolve(port));
    });
  });
}

/**
 * Starts a cluster: initdb (trust authentication, UTF-8), then pg_ctl on a free loopback port, with
 * fsync and synchronous_commit on (the defaults: benchmarks measure real commits).
 * @throws Error naming the missing package when PostgreSQL is not installed.
 */
export async function startPgCluster(): Promise<PgCluster> {
  const bin = pgBinDir();
  if (!bin)
    throw new Error(
      'PostgreSQL is not installed (no initdb in /usr/lib/postgresql/*/bin, $EMOFACE_PG_BIN or pg_config --bindir): apt-get install postgresql',
    );
  const root = process.getuid?.() === 0;
  const dir = mkdtempSync(join(tmpdir(), 'emoface-pg-'));
  const as = (cmd: string, args: string[]) =>
    root
      ? execFileSync('runuser', ['-u', 'postgres', '--', cmd, ...args], { stdio: 'pipe' })
      : execFileSync(cmd, args, { stdio: 'pipe' });
  if (root) {
    const id = (flag: string) => Number(execFileSync('id', [flag, 'postgres'], { encoding: 'utf8' }).trim());
    chownSync(dir, id('-u'), id('-g'));
  }
  const data = join(dir, 'data');
  const port = await freePort();
  try {
    as(join(bin, 'initdb'), [
      '-D',
      data,
      '-A',
      'trust',
      '-U',
      'postgres',
      '-E',
      'UTF8',
      '--no-sync',
      '--locale=C.UTF-8',
    ]);
    const conf = [
      `port = ${port}`,
      "listen_addresses = '127.0.0.1'",
      `unix_socket_directories = '${dir}'`,
      'max_connections = 200',
      'shared_buffers = 64MB',
    ];
    writeFileSync(join(data, 'postgresql.conf'), conf.join('\n') + '\n', { flag: 'a' });
    as(join(bin, 'pg_ctl'), ['-D', data, '-l', join(dir, 'log'), '-w', '-t', '60', 'start']);
  } catch (err) {
    rmSync(dir, { recursive: true, force: true });
    const e = err as { stderr?: Buffer; message: string };
    throw new Error(`could not start a PostgreSQL cluster in ${dir}: ${e.stderr?.toString() || e.message}`);
  }
  const urlOf = (name: string) => `postgres://postgres@127.0.0.1:${port}/${name}`;
  let n = 0;
  return {
    url: urlOf('postgres'),
    port,
    urlOf,
    async createDatabase(name = `emoface_${process.pid}_${++n}`) {
      const c = new pg.Client({ connectionString: urlOf('postgres') });
      await c.connect();
      try {
        await c.query(`CREATE DATABASE "${name}"`);
      } finally {
        await c.end();
      }
      return urlOf(name);
    },
    stop() {
      try {
        as(join(bin, 'pg_ctl'), ['-D', data, '-m', 'immediate', '-w', 'stop']);
      } catch {
        /* already stopped */
      }
      rmSync(dir, { recursive: true, force: true });
    },
  };
}
