/**
 * `npm run release`: the results server as one tarball for a production machine,
 * `release/emoface-server-<version>.tgz` (unpacks to `emoface-server-<version>/`). Run it where the
 * development install is (`npm install`): it builds the app (vite.config.ts → dist/) and the server
 * (vite.server.config.ts → dist-server/), then packs them with what a production install needs:
 * package.json and package-lock.json (so `npm ci --omit=dev` installs exactly the locked run-time
 * dependencies of deploy/package.json and nothing else), scripts/start.js (`npm start`), schemas/ (read
 * at run time) and the docs. No TypeScript sources, no build tools. `release.json` in it names the
 * commit it was built from. docs/server.md, "Production install", says what to do with it.
 */
import { execFileSync } from 'node:child_process';
import { cpSync, existsSync, mkdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { build } from 'vite';

/** What a production install needs besides the two builds, relative to the repository root. */
export const RELEASE_FILES = [
  'package.json',
  'package-lock.json',
  'deploy',
  'scripts/start.js',
  'schemas',
  'README.md',
  'docs/server.md',
  'dist',
  'dist-server',
] as const;

const root = new URL('..', import.meta.url).pathname;

function git(args: string[]): string | undefined {
  try {
    return execFileSync('git', ['-C', root, ...args], {
      encoding: 'utf8',
      stdio: ['ignore', 'pipe', 'ignore'],
    }).trim();
  } catch {
    return undefined; // not a git checkout (e.g. a source tarball)
  }
}

async function main(): Promise<void> {
  const { version } = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')) as { version: string };
  const name = `emoface-server-${version}`;
  console.log('release: building the app (dist/) …');
  await build({ root, configFile: join(root, 'vite.config.ts'), logLevel: 'warn' });
  console.log('release: building the server (dist-server/) …');
  await build({ root, configFile: join(root, 'vite.server.config.ts'), logLevel: 'warn' });

  const out = join(root, 'release');
  const stage = join(out, name);
  rmSync(stage, { recursive: true, force: true });
  mkdirSync(stage, { recursive: true });
  for (const f of RELEASE_FILES) {
    if (!existsSync(join(root, f))) throw new Error(`release: ${f} is missing in ${root}`);
    cpSync(join(root, f), join(stage, f), { recursive: true });
  }
  const commit = git(['rev-parse', 'HEAD']);
  const dirty =
    commit === undefined ? undefined : git(['status', '--porcelain', '--untracked-files=no']) !== '';
  writeFileSync(
    join(stage, 'release.json'),
    JSON.stringify(
      { name: 'emoface-server', version, commit: commit ?? null, dirty: dirty ?? null },
      null,
      2,
    ) + '\n',
  );
  const tarball = join(out, `${name}.tgz`);
  execFileSync('tar', ['-C', out, '-czf', tarball, name]);
  rmSync(stage, { recursive: true, force: true });
  const mb = (statSync(tarball).size / 2 ** 20).toFixed(1);
  console.log(`release: ${tarball} (${mb} MiB${dirty ? '; built from uncommitted changes' : ''})`);
}

main().catch((err: unknown) => {
  console.error(`release: ${(err as Error).message}`);
  process.exit(1);
});
