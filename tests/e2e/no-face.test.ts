/**
 * A file with no face (neither an emoface rig nor ARKit blendshapes) in the study and in
 * <emoface-head>, in real Chromium: one line that says what is missing and names the rig editor, and
 * nothing half-renders. (The viewer: tests/e2e/avatar-pages.test.ts; the render command:
 * tests/e2e/avatar.test.ts.)
 */
import { readFileSync } from 'node:fs';
import type { Browser } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { launch, serveDist } from './browser.js';
import { noFaceGlb } from './no-face-glb.js';

let server: Awaited<ReturnType<typeof serveDist>>;
let browser: Browser;
let box: Buffer;
beforeAll(async () => {
  box = await noFaceGlb();
  server = await serveDist();
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
  await server?.close();
});

const MISSING =
  /neither an emoface rig \(a "Face" mesh with the Table 1 targets\) nor ARKit blendshapes .*: rig it in the rig editor \(rig\.html\)/;

/**
 * The study page with the paper's protocol whose heads are `heads` (merged over its own), every
 * `box*.glb` served as the faceless box; resolves once the error screen shows, with its list items.
 */
async function studyErrorItems(heads: Record<string, string>) {
  const context = await browser.newContext({
    viewport: { width: 1280, height: 800 },
    serviceWorkers: 'block',
  });
  const page = await context.newPage();
  const protocol = JSON.parse(readFileSync('src/study/protocols/broekens2010.json', 'utf8')) as {
    heads: Record<string, string>;
  };
  protocol.heads = { ...protocol.heads, ...heads };
  await page.route('**/box-protocol.json', (r) => r.fulfill({ json: protocol }));
  await page.route('**/box*.glb', (r) => r.fulfill({ body: box, contentType: 'model/gltf-binary' }));
  await page.goto(
    `${server.url}/study.html?protocol=${encodeURIComponent(`${server.url}/box-protocol.json`)}`,
  );
  const alert = page.getByRole('alert');
  await alert.waitFor({ timeout: 60_000 });
  const items = await alert.locator('li').allTextContents();
  return { context, page, items };
}

describe('a file with no face', () => {
  it('stops the study before it starts, in one line naming the head and the rig editor', async () => {
    const { context, page, items } = await studyErrorItems({ female: 'box.glb' });
    expect(items).toHaveLength(1);
    expect(items[0]!.split('\n')).toHaveLength(1);
    expect(items[0]).toMatch(/^head "female" \(box\.glb\): /);
    expect(items[0]).toMatch(MISSING);
    // No trial, no canvas: nothing half-renders.
    expect(await page.locator('canvas').count()).toBe(0);
    await context.close();
  });

  it('names every head that cannot be loaded, one line each, not only the first', async () => {
    const { context, page, items: shown } = await studyErrorItems({ male: 'box.glb', female: 'box2.glb' });
    const items = [...shown].sort();
    expect(items).toHaveLength(2);
    expect(items[0]).toMatch(/^head "female" \(box2\.glb\): /);
    expect(items[1]).toMatch(/^head "male" \(box\.glb\): /);
    for (const item of items) expect(item).toMatch(MISSING);
    expect(await page.locator('canvas').count()).toBe(0);
    await context.close();
  });

  it('in <emoface-head>: an error event and one status line naming the rig editor', async () => {
    const page = await browser.newPage({ viewport: { width: 1100, height: 800 } });
    await page.route('**/box.glb', (r) => r.fulfill({ body: box, contentType: 'model/gltf-binary' }));
    await page.goto(`${server.url}/examples/heads.html`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    const message = await page.evaluate(
      () =>
        new Promise<string>((resolve) => {
          const c = document.querySelector('#c')!;
          c.addEventListener('error', (e) => resolve(((e as CustomEvent).detail.error as Error).message), {
            once: true,
          });
          c.setAttribute('head', '../box.glb');
        }),
    );
    expect(message.split('\n')).toHaveLength(1);
    expect(message).toMatch(MISSING);
    const status = await page.evaluate(
      () =>
        document.querySelector('#c')!.shadowRoot!.querySelector('[role=status], .status')?.textContent ??
        null,
    );
    expect(status).toBe(message);
    await page.close();
  });
});
