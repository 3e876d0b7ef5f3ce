/**
 * The results server (`npm start`'s, SQLite in a temporary folder, serving the built app) and one
 * Chromium, started before a file's tests and stopped after them. Call at the top level of a test file.
 */
import type { Browser } from 'playwright-core';
import { afterAll, beforeAll } from 'vitest';
import { tempDir } from '../../src/server/harness.js';
import { startServer, type RunningServer } from '../../src/server/server.js';
import { testConfig } from '../server/helpers.js';
import { buildOnce, launch } from './browser.js';

/** The repository root, with a trailing slash. */
export const ROOT = new URL('../..', import.meta.url).pathname;

/** Starts them in `beforeAll`; the getters are valid inside tests. */
export function resultsServerAndBrowser(prefix: string): {
  readonly server: RunningServer;
  readonly browser: Browser;
} {
  const tmp = tempDir(prefix);
  let server: RunningServer | undefined;
  let browser: Browser | undefined;
  beforeAll(async () => {
    buildOnce();
    server = await startServer(testConfig(tmp.dir, { distDir: `${ROOT}dist` }), () => undefined);
    browser = await launch();
  });
  afterAll(async () => {
    await browser?.close();
    await server?.close();
    tmp.cleanup();
  });
  return {
    get server() {
      if (!server) throw new Error('the results server is started in beforeAll');
      return server;
    },
    get browser() {
      if (!browser) throw new Error('Chromium is launched in beforeAll');
      return browser;
    },
  };
}
