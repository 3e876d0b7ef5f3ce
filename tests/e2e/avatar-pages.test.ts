/**
 * The CC0 ARKit avatar in the viewer (?head=, the Head select, Open a file) and in <emoface-head>, in
 * real Chromium: its face moves with the expression, and a file with no face gets one line naming the
 * rig editor while the head shown before stays.
 */
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { collectErrors, launch, regionDiff, serveDist } from './browser.js';
import { noFaceGlb } from './no-face-glb.js';

let server: Awaited<ReturnType<typeof serveDist>>;
let browser: Browser;
beforeAll(async () => {
  server = await serveDist();
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
  await server?.close();
});

// The avatar's face at 1 m frontal in a 1280 × 800 viewer window (its eyes are where the bundled heads' are).
const MOUTH = { x0: 0.42, y0: 0.55, x1: 0.58, y1: 0.66 };
const ALL = { x0: 0, y0: 0, x1: 1, y1: 1 };
const shot = async (page: Page) => {
  await page.waitForTimeout(300);
  return page.locator('#face').screenshot();
};

describe('the ARKit avatar in the viewer', () => {
  it('opens by URL, moves the mouth for joy, and reports a file with no face in one line', async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/?head=avatars/mh-arkit.meshopt.glb`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    expect(await page.evaluate(() => document.body.dataset.head)).toBe('avatars/mh-arkit.meshopt.glb');
    await page.getByLabel('idle motion').uncheck();
    const neutral = await shot(page);
    await page.getByRole('slider', { name: 'joy', exact: true }).fill('1');
    const joy = await shot(page);
    expect(await regionDiff(page, neutral, joy, MOUTH)).toBeGreaterThan(3);
    await page.getByRole('slider', { name: 'joy', exact: true }).fill('0');

    // Open a file that has no face: one line in the status, the avatar stays.
    await page
      .locator('#open')
      .setInputFiles({ name: 'box.glb', mimeType: 'model/gltf-binary', buffer: await noFaceGlb() });
    await page.waitForSelector('body[data-error]');
    const status = (await page.locator('#status').textContent())!;
    expect(status.split('\n').length).toBe(1);
    expect(status).toMatch(/neither an emoface rig .* nor ARKit blendshapes .* rig editor/);
    expect(await page.evaluate(() => document.body.dataset.head)).toBe('avatars/mh-arkit.meshopt.glb');
    // (the emotion model's mood still fades from the joy, so the face is close to neutral, not equal)
    expect(await regionDiff(page, neutral, await shot(page), ALL)).toBeLessThan(2);

    // The Head select offers the bundled avatar.
    await page.getByRole('combobox', { name: 'Head' }).selectOption('avatar');
    await page.waitForFunction(() => document.body.dataset.head === 'avatar');
    expect(errors).toEqual([]);
    await page.close();
  });
});

describe('the ARKit avatar in <emoface-head>', () => {
  it('loads from a URL and shows the expression', async () => {
    const page = await browser.newPage({ viewport: { width: 1100, height: 800 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/examples/heads.html`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    const el = page.locator('#c');
    const loaded = page.evaluate(
      () =>
        new Promise<string>((r) =>
          document
            .querySelector('#c')!
            .addEventListener('load', (e) => r((e as CustomEvent).detail.url), { once: true }),
        ),
    );
    await page.evaluate(() => {
      const c = document.querySelector('#c')! as HTMLElement & { idle: boolean };
      c.idle = false;
      c.setAttribute('view', 'frontal');
      c.setAttribute('head', '../avatars/mh-arkit.vrm');
    });
    expect(await loaded).toMatch(/avatars\/mh-arkit\.vrm$/);
    await page.waitForTimeout(400);
    const neutral = await el.screenshot();
    await page.waitForTimeout(300);
    const still = await el.screenshot();
    await page.evaluate(() => {
      const c = document.querySelector('#c')!;
      c.setAttribute('intensity', '2.4');
      c.setAttribute('expression', 'surprised');
    });
    await page.waitForTimeout(700);
    const surprised = await el.screenshot();
    const noise = await regionDiff(page, neutral, still, ALL);
    const moved = await regionDiff(page, neutral, surprised, ALL);
    expect(noise).toBeLessThan(0.1);
    expect(moved).toBeGreaterThan(0.3);
    expect(moved).toBeGreaterThan(5 * noise);
    expect(errors).toEqual([]);
    await page.close();
  });
});

describe('a KTX2-textured avatar, decoded by the app’s own transcoder', () => {
  it(
    'loads in the viewer and in the element under the examples’ strict page policy, nothing from another origin; a worker without eval, one line',
    { timeout: 240_000 },
    async () => {
      // Service workers blocked so that every fetch, the transcoder's included, is seen here.
      const context = await browser.newContext({
        viewport: { width: 1100, height: 800 },
        serviceWorkers: 'block',
      });
      const requests: string[] = [];
      context.on('request', (r) => requests.push(r.url()));
      const page = await context.newPage();
      const errors = collectErrors(page);
      await page.goto(`${server.url}/?head=avatars/mh-arkit.ktx2.glb`);
      await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
      expect(await page.evaluate(() => document.body.dataset.head)).toBe('avatars/mh-arkit.ktx2.glb');
      expect(await page.evaluate(() => document.body.dataset.error)).toBeUndefined();
      // The Basis Universal transcoder came from the app's own assets.
      expect(requests.filter((u) => /\/assets\/basis_transcoder-[\w-]+\.wasm$/.test(u)).length).toBe(1);
      const foreign = requests.filter(
        (u) => !u.startsWith(`${server.url}/`) && !u.startsWith('blob:') && !u.startsWith('data:'),
      );
      expect(foreign).toEqual([]);
      expect(errors).toEqual([]);

      // The examples carry the app server's strict page policy (a meta tag: script-src 'self'
      // 'wasm-unsafe-eval'); the transcoder runs in its own same-origin worker, which that policy does
      // not reach (vite preview sends the worker no policy), so the element loads the file.
      const inElement = (p: Page) =>
        p.evaluate(
          () =>
            new Promise<string>((resolve) => {
              const c = document.querySelector('#c')!;
              c.addEventListener('load', () => resolve('loaded'), { once: true });
              c.addEventListener('error', (e) => resolve(String((e as CustomEvent).detail.error)), {
                once: true,
              });
              c.setAttribute('head', '../avatars/mh-arkit.ktx2.glb');
            }),
        );
      await page.goto(`${server.url}/examples/heads.html`);
      await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
      expect(await inElement(page)).toBe('loaded');
      expect(errors).toEqual([]);
      await page.close();

      // A server that gives the worker script the pages' strict policy too: one line, not a hang.
      const strict = await context.newPage();
      await strict.route(/\/assets\/ktx2-worker-[\w-]+\.js$/, async (route) => {
        const response = await route.fetch();
        await route.fulfill({
          response,
          headers: {
            ...response.headers(),
            'content-security-policy': "script-src 'self' 'wasm-unsafe-eval'",
          },
        });
      });
      await strict.goto(`${server.url}/examples/heads.html`);
      await strict.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
      const message = await inElement(strict);
      expect(message.split('\n').length).toBe(1);
      expect(message).toMatch(/worker script .* forbids 'unsafe-eval'.*WebP or PNG/);
      await context.close();
    },
  );
});
