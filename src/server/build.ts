import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';

/** What the viewer and study are built from, relative to the repo root (src/server and tests are not). */
const SOURCES = ['index.html', 'study.html', 'vite.config.ts', 'package.json', 'src', 'public', 'schemas'];
const SKIP = new Set(['server', 'node_modules', '.git']);

function newestMtime(path: string): number {
  let st;
  try {
    st = statSync(path);
  } catch {
    return 0;
  }
  if (!st.isDirectory()) return st.mtimeMs;
  let newest = 0;
  for (const e of readdirSync(path, { withFileTypes: true })) {
    if (SKIP.has(e.name)) continue;
    newest = Math.max(newest, newestMtime(join(path, e.name)));
  }
  return newest;
}

/** Root-level *.html pages (vite's entry points). */
function rootPages(root: string): string[] {
  return readdirSync(root).filter((f) => f.endsWith('.html'));
}

/**
 * Why the app needs building, or undefined when dist/ is up to date: dist/index.html is missing or
 * older than the newest file among the pages, src/ (without src/server), public/, schemas/ and the
 * vite config.
 */
export function buildReason(root: string, distDir: string): string | undefined {
  const built = newestMtime(join(distDir, 'index.html'));
  if (built === 0) return `${distDir} has no build yet`;
  const sources = [...new Set([...SOURCES, ...rootPages(root)])];
  const newest = Math.max(...sources.map((s) => newestMtime(join(root, s))));
  return newest > built ? 'sources changed since the last build' : undefined;
}

/** `root`'s node_modules/.bin/vite, or undefined where vite is not installed (a production install, `npm ci --omit=dev`). */
export function viteBin(root: string): string | undefined {
  const vite = join(root, 'node_modules', '.bin', 'vite');
  return existsSync(vite) ? vite : undefined;
}

/** Runs `vite build` in `root` (output inherited); throws when it fails. */
export function runBuild(root: string): void {
  const vite = viteBin(root);
  if (vite === undefined) throw new Error(`vite is not installed in ${root} (did you run npm install?)`);
  const r = spawnSync(vite, ['build'], { cwd: root, stdio: 'inherit' });
  if (r.error) throw new Error(`could not run ${vite}: ${r.error.message} (did you run npm install?)`);
  if (r.status !== 0) throw new Error(`vite build failed (exit ${r.status ?? r.signal})`);
}

/**
 * Makes sure `distDir` holds the built app before the server starts. A development install (vite
 * in node_modules) builds it when {@link buildReason} says so. A production install has no vite:
 * it serves the dist/ that came with the release as it is (its sources, if any, are not looked at),
 * and throws, saying where a build comes from, when there is none.
 * @param log Where the "building …" line goes.
 */
export function ensureBuilt(root: string, distDir: string, log: (line: string) => void): void {
  if (viteBin(root) === undefined) {
    if (existsSync(join(distDir, 'index.html'))) return;
    throw new Error(
      `${distDir} holds no built app and vite is not installed here (a production install): ` +
        'unpack a release made by `npm run release` (docs/server.md, "Production install"), ' +
        'or run `npm install` for a development install that builds it',
    );
  }
  const reason = buildReason(root, distDir);
  if (reason === undefined) return;
  log(`emoface: building the app (${reason}) …`);
  runBuild(root);
}
