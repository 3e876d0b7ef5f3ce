/**
 * An ARKit avatar whose file embeds no map, in real Chromium: the viewer (open a file, ?head= URL) and
 * <emoface-head> solve the map at load and render it as the same file with its embedded map does; the
 * map is then found in the page's memory cache and, in a new page, in the browser's Cache Storage.
 * (The render command: tests/e2e/avatar.test.ts.)
 */
import type { Browser, BrowserContext, Page } from 'playwright-core';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { strippedFixture } from '../../bench/avatar.js';
import { collectErrors, launch, serveDist } from './browser.js';
import { meanDiff } from './pixels.js';

let server: Awaited<ReturnType<typeof serveDist>>;
let browser: Browser;
let nomap: Buffer;
beforeAll(async () => {
  nomap = Buffer.from(await strippedFixture());
  server = await serveDist();
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
  await server?.close();
});

/** A context where avatars/mh-arkit.nomap.glb is the fixture with its map stripped. */
async function context(): Promise<BrowserContext> {
  const c = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  await c.route('**/avatars/mh-arkit.nomap.glb', (r) =>
    r.fulfill({ body: nomap, contentType: 'model/gltf-binary' }),
  );
  return c;
}
const MOUTH = { x0: 0.42, y0: 0.55, x1: 0.58, y1: 0.66 };
/** The viewer's canvas below its status line (which says where the map came from). */
const FACE = { x0: 0, y0: 0.1, x1: 1, y1: 1 };
const png = (b: Buffer) => PNG.sync.read(b);
const viewerShot = async (page: Page) => {
  await page.waitForTimeout(300);
  return png(await page.locator('#face').screenshot());
};
const status = (page: Page) => page.locator('#status').textContent();

describe('an ARKit avatar without an embedded map in the viewer', () => {
  it(
    'is solved at load, renders as with its map, then comes from the caches',
    { timeout: 300_000 },
    async () => {
      const ctx = await context();
      const page = await ctx.newPage();
      const errors = collectErrors(page);
      await page.goto(`${server.url}/?head=avatars/mh-arkit.glb`);
      await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
      expect(await page.evaluate(() => document.body.dataset.arkitMap)).toBeUndefined(); // embedded
      await page.getByLabel('idle motion').uncheck();
      await page.getByRole('slider', { name: 'joy', exact: true }).fill('1');
      const embedded = await viewerShot(page);

      // Open the same avatar without its map, as a file.
      await page
        .locator('#open')
        .setInputFiles({ name: 'nomap.glb', mimeType: 'model/gltf-binary', buffer: nomap });
      await page.waitForFunction(() => document.body.dataset.head === 'nomap.glb', undefined, {
        timeout: 60_000,
      });
      expect(await page.evaluate(() => document.body.dataset.arkitMap)).toBe('solved');
      expect(await status(page)).toMatch(/^ARKit map solved at load \(\d+ ms\)$/);
      const solved = await viewerShot(page);
      expect(meanDiff(embedded, solved, FACE)).toBeLessThan(0.05);
      expect(meanDiff(embedded, solved, MOUTH)).toBeLessThan(0.2);
      // And it smiles: the solved map moves the mouth.
      await page.getByRole('slider', { name: 'joy', exact: true }).fill('0');
      expect(meanDiff(solved, await viewerShot(page), MOUTH)).toBeGreaterThan(3);

      // The same bytes again: the page's memory cache.
      await page
        .locator('#open')
        .setInputFiles({ name: 'again.glb', mimeType: 'model/gltf-binary', buffer: nomap });
      await page.waitForFunction(() => document.body.dataset.head === 'again.glb', undefined, {
        timeout: 60_000,
      });
      expect(await page.evaluate(() => document.body.dataset.arkitMap)).toBe('memory');
      expect(await status(page)).toMatch(/^ARKit map from the page cache \(\d+ ms\)$/);

      // A new page of the same browser profile, by URL: Cache Storage.
      const next = await ctx.newPage();
      await next.goto(`${server.url}/?head=avatars/mh-arkit.nomap.glb`);
      await next.waitForSelector('body[data-head]', { timeout: 60_000 });
      expect(await next.evaluate(() => document.body.dataset.arkitMap)).toBe('browser-cache');
      expect(
        await next.evaluate(async () =>
          (await caches.open('emoface-arkit-maps')).keys().then((k) => k.length),
        ),
      ).toBe(1);
      expect(errors).toEqual([]);
      await ctx.close();
    },
  );
});

describe('an ARKit avatar without an embedded map in <emoface-head>', () => {
  it('is solved at load and renders as with its map', { timeout: 300_000 }, async () => {
    const ctx = await context();
    const page = await ctx.newPage();
    const errors = collectErrors(page);
    await page.goto(`${server.url}/examples/heads.html`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    // A clip of the page, not locator.screenshot: three animated heads keep the page from being 'stable'.
    const elementShot = async () =>
      png(await page.screenshot({ clip: (await page.locator('#c').boundingBox())! }));
    const show = async (head: string) => {
      const loaded = page.evaluate(
        () =>
          new Promise<string>((r) =>
            document
              .querySelector('#c')!
              .addEventListener('load', (e) => r((e as CustomEvent).detail.url), { once: true }),
          ),
      );
      await page.evaluate((head) => {
        const c = document.querySelector('#c')! as HTMLElement & { idle: boolean };
        c.idle = false;
        c.setAttribute('view', 'frontal');
        c.setAttribute('intensity', '2.4');
        c.setAttribute('expression', 'joy');
        c.setAttribute('head', head);
      }, head);
      expect(await loaded).toContain(head.replace('../', ''));
      await page.waitForTimeout(900);
      return elementShot();
    };
    const embedded = await show('../avatars/mh-arkit.glb');
    const solved = await show('../avatars/mh-arkit.nomap.glb');
    expect(meanDiff(embedded, solved)).toBeLessThan(0.05);
    await page.evaluate(() => document.querySelector('#c')!.removeAttribute('expression'));
    await page.waitForTimeout(1200);
    expect(meanDiff(solved, await elementShot())).toBeGreaterThan(0.3);
    expect(errors).toEqual([]);
    await ctx.close();
  });
});
