import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { collectErrors, launch, regionDiff, serveDist } from './browser.js';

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

// Boxes as fractions of the canvas, for the male head at 1 m frontal in a 1280 × 800 window.
const MOUTH = { x0: 0.43, y0: 0.55, x1: 0.57, y1: 0.64 };
const BROWS = { x0: 0.4, y0: 0.34, x1: 0.6, y1: 0.4 };

const shot = async (page: Page) => {
  await page.waitForTimeout(250); // a few frames at the new state
  return page.locator('#face').screenshot();
};
const setSlider = (page: Page, name: string, value: number) =>
  page.getByRole('slider', { name, exact: true }).fill(String(value));

// Each viewer test loads and renders both heads on SwiftShader: ≈ 95 s alone on a loaded 2-core machine.
describe('viewer', { timeout: 240_000 }, () => {
  it('shows a head, moves the mouth for joy and the brows for surprise, and logs no error', async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    await page.getByLabel('idle motion').uncheck(); // a still face, so only the expression changes pixels
    const neutral = await shot(page);
    await setSlider(page, 'joy', 1);
    const joy = await shot(page);
    await setSlider(page, 'joy', 0);
    await setSlider(page, 'surprised', 1);
    const surprised = await shot(page);
    await setSlider(page, 'surprised', 0);
    const back = await shot(page);

    if (process.env.EMOFACE_DEBUG)
      for (const [n, b] of Object.entries({ neutral, joy, surprised }))
        (await import('node:fs')).writeFileSync(`/tmp/v-${n}.png`, b);
    const joyMouth = await regionDiff(page, neutral, joy, MOUTH);
    const joyBrows = await regionDiff(page, neutral, joy, BROWS);
    const surBrows = await regionDiff(page, neutral, surprised, BROWS);
    const surMouth = await regionDiff(page, neutral, surprised, MOUTH);
    expect(joyMouth).toBeGreaterThan(3);
    expect(joyMouth).toBeGreaterThan(3 * joyBrows);
    expect(surBrows).toBeGreaterThan(2);
    expect(surBrows).toBeGreaterThan(3 * joyBrows);
    expect(surMouth).toBeGreaterThan(2); // the jaw drops
    // Back to neutral: the same image as before.
    expect(await regionDiff(page, neutral, back, { x0: 0, y0: 0, x1: 1, y1: 1 })).toBeLessThan(0.05);

    // The Light select: flat is the look before the presets (a different image); back to studio, the same.
    expect(await page.evaluate(() => document.body.dataset.light)).toBe('studio');
    await page.getByRole('combobox', { name: 'Light' }).selectOption('flat');
    await page.waitForSelector('body[data-light=flat]');
    const flat = await shot(page);
    expect(await regionDiff(page, neutral, flat, { x0: 0, y0: 0, x1: 1, y1: 1 })).toBeGreaterThan(1);
    await page.getByRole('combobox', { name: 'Light' }).selectOption('studio');
    const studio = await shot(page);
    expect(await regionDiff(page, neutral, studio, { x0: 0, y0: 0, x1: 1, y1: 1 })).toBeLessThan(0.05);

    // WebGL context loss: the viewer stops drawing, then recovers and redraws the same face.
    await page.evaluate(() => {
      const gl = document.querySelector<HTMLCanvasElement>('#face')!.getContext('webgl2')!;
      const ext = gl.getExtension('WEBGL_lose_context')!;
      ext.loseContext();
      setTimeout(() => ext.restoreContext(), 300);
    });
    await page.waitForTimeout(1500);
    const restored = await shot(page);
    expect(await regionDiff(page, neutral, restored, { x0: 0, y0: 0, x1: 1, y1: 1 })).toBeLessThan(0.05);

    // Female head, lateral view, an event and PAD input run without errors.
    await page.getByRole('combobox', { name: 'Head' }).selectOption('female');
    await page.waitForSelector('body[data-head=female]');
    await page.getByRole('button', { name: '1 m lateral' }).click();
    await page.getByRole('button', { name: 'angry 0.3' }).click();
    await page.getByRole('slider', { name: 'pleasure' }).fill('0.4');
    await page.getByLabel('show anchors').check();
    await page.waitForTimeout(500);
    const lateral = await shot(page);
    expect(await regionDiff(page, neutral, lateral, { x0: 0, y0: 0, x1: 1, y1: 1 })).toBeGreaterThan(1);
    expect(errors, errors.join('\n')).toEqual([]);
    await page.close();
  });
});
