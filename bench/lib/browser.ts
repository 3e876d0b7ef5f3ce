/** Headless Chromium and bench pages for the browser benchmarks. */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, type Browser } from 'playwright-core';
import { chromiumPath } from '../../src/cli/render.js';
import { serveStatic } from '../../src/cli/static-server.js';
import { ROOT } from './context.js';

/** The flags every headless run of the project uses (WebGL through SwiftShader). */
export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
];

/** Launches a fresh (cold) headless Chromium. */
export function launch(): Promise<Browser> {
  return chromium.launch({ executablePath: chromiumPath(), args: CHROMIUM_ARGS });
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
  const server = await serveStatic(dir);
  return {
    url: server.url,
    close: async () => {
      await server.close();
      rmSync(dir, { recursive: true, force: true });
    },
  };
}
