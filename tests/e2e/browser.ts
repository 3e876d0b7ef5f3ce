/**
 * Shared setup of the browser tests: one production build, served by `vite preview` on a free loopback
 * port, and Debian's chromium driven by playwright-core (nothing is downloaded).
 */
import { execFileSync } from 'node:child_process';
import { chromium, type Browser, type ConsoleMessage, type Page } from 'playwright-core';
import { preview, type PreviewServer } from 'vite';
import { chromiumLaunchOptions } from '../../src/cli/chromium.js';

const root = new URL('../..', import.meta.url).pathname;
let built = false;

/** Builds the app once per test process (`vite build`). */
export function buildOnce(): void {
  if (built) return;
  execFileSync(process.execPath, [`${root}node_modules/vite/bin/vite.js`, 'build', '--logLevel', 'warn'], {
    cwd: root,
    stdio: 'inherit',
  });
  built = true;
}

/** Serves dist/ on 127.0.0.1 at a free port. */
export async function serveDist(): Promise<{ url: string; close: () => Promise<void> }> {
  buildOnce();
  const server: PreviewServer = await preview({
    root,
    logLevel: 'warn',
    preview: { port: 0, host: '127.0.0.1', strictPort: false },
  });
  const url = server.resolvedUrls?.local[0];
  if (!url) throw new Error('vite preview did not report a URL');
  return { url: url.replace(/\/$/, ''), close: () => server.close() };
}

/** Launches chromium headless (the project's flags; `$CHROMIUM_PATH` or /usr/bin/chromium). */
export async function launch(): Promise<Browser> {
  return chromium.launch(chromiumLaunchOptions());
}

/** Collects console errors and page errors of a page (GPU driver performance warnings are not errors). */
export function collectErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('console', (m: ConsoleMessage) => {
    if (m.type() === 'error') errors.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  return errors;
}

/** Mean absolute RGB difference (0–255) of two PNG screenshots inside a box given as fractions of the image. */
export async function regionDiff(
  page: Page,
  a: Buffer,
  b: Buffer,
  box: { x0: number; y0: number; x1: number; y1: number },
): Promise<number> {
  return page.evaluate(
    async ({ a, b, box }) => {
      const decode = async (b64: string) => {
        const blob = await (await fetch(`data:image/png;base64,${b64}`)).blob();
        const bmp = await createImageBitmap(blob);
        const c = new OffscreenCanvas(bmp.width, bmp.height);
        const ctx = c.getContext('2d')!;
        ctx.drawImage(bmp, 0, 0);
        return ctx.getImageData(0, 0, bmp.width, bmp.height);
      };
      const [ia, ib] = await Promise.all([decode(a), decode(b)]);
      const x0 = Math.floor(box.x0 * ia.width),
        x1 = Math.ceil(box.x1 * ia.width);
      const y0 = Math.floor(box.y0 * ia.height),
        y1 = Math.ceil(box.y1 * ia.height);
      let sum = 0;
      let n = 0;
      for (let y = y0; y < y1; y++)
        for (let x = x0; x < x1; x++) {
          const i = 4 * (y * ia.width + x);
          for (let k = 0; k < 3; k++) sum += Math.abs(ia.data[i + k]! - ib.data[i + k]!);
          n += 3;
        }
      return sum / n;
    },
    { a: a.toString('base64'), b: b.toString('base64'), box },
  );
}
