/** Headless Chromium and bench pages for the browser benchmarks. */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, type Browser } from 'playwright-core';
import { chromiumLaunchOptions } from '../../src/cli/chromium.js';
import { startStaticServer } from '../../src/server/static.js';
import { ROOT } from './context.js';

/** Launches a fresh (cold) headless Chromium (the project's flags: WebGL through SwiftShader). */
export async function launch(): Promise<Browser> {
  return chromium.launch(chromiumLaunchOptions());
}

/**
 * Builds pages with vite into a temporary folder (the repo's dist/ is left alone): `config` null builds
 * the production app with vite.config.ts; otherwise only the given bench inputs. Returns the folder.
 */
export async function buildPages(inputs: Record<string, string> | null): Promise<string> {
  const { build } = await import('vite');
  const outDir = mkdtempSync(join(tmpdir(), 'emoface-bench-build-'));
  await build({
    root: ROOT,
    logLevel: 'error',
    ...(inputs ? { configFile: false } : {}),
    build: {
      outDir,
      emptyOutDir: true,
      target: 'es2022',
      ...(inputs
        ? {
            rollupOptions: {
              input: Object.fromEntries(Object.entries(inputs).map(([k, v]) => [k, join(ROOT, v)])),
            },
          }
        : {}),
    },
  });
  return outDir;
}

/** Builds bench pages and serves them on 127.0.0.1 (the render command's static server). */
export async function serveBenchPages(
  inputs: Record<string, string>,
): Promise<{ url: string; close: () => Promise<void> }> {
  const dir = await buildPages(inputs);
  const server = await startStaticServer(dir);
  return {
    url: server.url,
    close: async () => {
      await server.close();
      rmSync(dir, { recursive: true, force: true });
    },
  };
}
