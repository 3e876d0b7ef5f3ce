/**
 * The rig editor takes the CC0 full-body ARKit avatar in real Chromium: the 1.67 m body is in metres,
 * the orientation check passes on its head, and auto-place puts the 18 anchors on its face.
 */
import type { Browser } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { collectErrors, launch, serveDist } from './browser.js';

let server: { url: string; close: () => Promise<void> };
let browser: Browser;
beforeAll(async () => {
  server = await serveDist();
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
  await server?.close();
});

describe('rig editor with a full-body avatar', () => {
  it('recognises metres, checks the head, auto-places on the face', async () => {
    const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/rig.html`);
    await page.setInputFiles('#file', 'public/avatars/mh-arkit.glb');
    await page.waitForSelector('body[data-state=loaded]', { timeout: 90_000 });
    expect(await page.textContent('#scale-msg')).toMatch(/^a full body 1\.67 m tall: in metres/);
    expect(await page.textContent('#orient-msg')).toMatch(/standard/);
    await page.click('#auto');
    await page.waitForSelector('body[data-state=rigged]', { timeout: 90_000 });
    const placed = await page.evaluate(
      () =>
        (window as unknown as { emofaceRigEditor: { state(): { placed: number } } }).emofaceRigEditor.state()
          .placed,
    );
    expect(placed).toBe(18);
    // The anchors are on the face: all within the top 0.3 m of the 1.67 m body.
    const anchors = await page.evaluate(() =>
      (
        window as unknown as { emofaceRigEditor: { anchors(): Record<string, number[]> } }
      ).emofaceRigEditor.anchors(),
    );
    for (const [f, p] of Object.entries(anchors)) expect(p[1]!, f).toBeGreaterThan(1.37);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('opens the meshopt + KTX2 twin (glTF-Transform with three’s meshopt decoder)', async () => {
    const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/rig.html`);
    await page.setInputFiles('#file', 'public/avatars/mh-arkit.ktx2.glb');
    await page.waitForSelector('body[data-state=loaded]', { timeout: 90_000 });
    expect(await page.textContent('#scale-msg')).toMatch(/^a full body 1\.67 m tall: in metres/);
    expect(errors).toEqual([]);
    await page.close();
  });
});
