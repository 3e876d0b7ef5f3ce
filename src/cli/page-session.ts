/**
 * One built page of the app (dist/) open in headless Chromium, served on loopback with extra files
 * outside dist/: the render command's and the observer's session. It builds the app when the page is
 * stale, collects the page's errors, and closes the browser and the server together.
 */
import { execFileSync } from 'node:child_process';
import { existsSync, readdirSync, statSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { chromium, type Browser, type Page } from 'playwright-core';
import { chromiumLaunchOptions } from './chromium.js';

const ROOT = resolve(import.meta.dirname, '../..');

/** Newest modification time (ms) of the files under the given paths. */
function newest(paths: string[]): number {
  let t = 0;
  const walk = (p: string) => {
    if (!existsSync(p)) return;
    const s = statSync(p);
    if (s.isDirectory()) for (const f of readdirSync(p)) walk(join(p, f));
    else t = Math.max(t, s.mtimeMs);
  };
  paths.forEach(walk);
  return t;
}

/**
 * Builds the app (vite build) when the built page is missing or older than the sources.
 * @param name the page, relative to dist/ (default `render.html`; the observer uses `observe.html`)
 */
export function ensureBuild(name = 'render.html'): void {
  const page = join(ROOT, 'dist', name);
  const sources = newest(
    ['src', 'public', 'render.html', 'observe.html', 'index.html', 'study.html', 'vite.config.ts'].map((p) =>
      join(ROOT, p),
    ),
  );
  if (existsSync(page) && statSync(page).mtimeMs >= sources) return;
  process.stderr.write('emoface render: building the app (vite build)…\n');
  execFileSync(
    process.execPath,
    [join(ROOT, 'node_modules/vite/bin/vite.js'), 'build', '--logLevel', 'error'],
    { cwd: ROOT, stdio: ['ignore', 'ignore', 'inherit'] },
  );
}

/** An open page; see the module comment. */
export interface PageSession {
  readonly page: Page;
  /** The loopback server's base URL (no trailing slash). */
  readonly url: string;
  readonly browserVersion: string;
  /** Throws naming `what` when the page has reported errors since it opened. */
  check(what: string): void;
  /** Closes the browser and the server. */
  close(): Promise<void>;
}

/** Options of {@link openDistPage}. */
export interface PageSessionOptions {
  /** Extra files served under fixed URL paths (URL path → file). Default none. */
  readonly extra?: ReadonlyMap<string, string>;
  /** Page viewport (CSS px); default playwright's. */
  readonly viewport?: { readonly width: number; readonly height: number };
  /** Count `console.error` messages as page errors too. Default false. */
  readonly consoleErrors?: boolean;
}

/**
 * Builds the app if needed, serves dist/ and opens `name` in headless Chromium, resolving once the page
 * says `body[data-ready=true]` (60 s at most). On failure the browser and server are closed.
 */
export async function openDistPage(name: string, o: PageSessionOptions = {}): Promise<PageSession> {
  const launchOptions = chromiumLaunchOptions();
  ensureBuild(name);
  // Loaded on first use, so a command that never opens a page does not load the server code.
  const { startStaticServer } = await import('../server/static.js');
  const server = await startStaticServer(join(ROOT, 'dist'), o.extra ? { extra: o.extra } : {});
  let browser: Browser | null = null;
  try {
    browser = await chromium.launch(launchOptions);
    const page = await browser.newPage(o.viewport ? { viewport: o.viewport, deviceScaleFactor: 1 } : {});
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    if (o.consoleErrors) page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    await page.goto(`${server.url}/${name}`);
    await page.waitForSelector('body[data-ready=true]', { state: 'attached', timeout: 60_000 });
    const b = browser;
    return {
      page,
      url: server.url,
      browserVersion: b.version(),
      check(what) {
        if (errors.length) throw new Error(`the ${what} page reported: ${errors.join('; ')}`);
      },
      async close() {
        await b.close();
        await server.close();
      },
    };
  } catch (err) {
    await browser?.close();
    await server.close();
    throw err;
  }
}

/** The bytes of a base64 `data:` URL (what the pages hand back for images and videos). */
export function dataUrlBytes(url: string): Buffer {
  return Buffer.from(url.slice(url.indexOf(',') + 1), 'base64');
}
