/**
 * Every example page and the <emoface-head> element in a real browser: no console errors, the face
 * reacts to tagged messages and PAD input, expression events fire, several heads share one stage and
 * removing them stops the loop and frees the renderer.
 */
import { writeFileSync } from 'node:fs';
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

const ALL = { x0: 0, y0: 0, x1: 1, y1: 1 };
// The mouth of a head at 0.6 m frontal, as fractions of the element.
const MOUTH = { x0: 0.35, y0: 0.55, x1: 0.65, y1: 0.72 };

async function open(path: string): Promise<{ page: Page; errors: string[] }> {
  const page = await browser.newPage({ viewport: { width: 1100, height: 800 } });
  const errors = collectErrors(page);
  await page.goto(`${server.url}/${path}`);
  await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
  return { page, errors };
}

/** Resolves in the page with the detail of the next `type` event of the element matching `selector`. */
const nextEvent = (page: Page, selector: string, type: string) =>
  page.evaluate(
    ({ selector, type }) =>
      new Promise<{ id: string; intensity: number; time: number }>((resolve) =>
        document
          .querySelector(selector)!
          .addEventListener(type, (e) => resolve((e as CustomEvent).detail), { once: true }),
      ),
    { selector, type },
  );

describe('examples', () => {
  it('agent: a tagged reply moves the face, fires expressionstart/end and builds the mood', async () => {
    const { page, errors } = await open('examples/agent.html');
    const face = page.locator('emoface-head');
    // A still face: no idle motion, and wait for the greeting's [joy, 0.3] to finish.
    await page.evaluate(() => (document.querySelector('emoface-head')!.idle = false));
    await page.waitForFunction(
      () => document.querySelector('emoface-head')!.model.active().length === 0,
      null,
      {
        timeout: 20_000,
      },
    );
    const before = await face.screenshot();
    const started = nextEvent(page, 'emoface-head', 'expressionstart');
    const ended = nextEvent(page, 'emoface-head', 'expressionend');
    await page.getByRole('textbox', { name: 'Message' }).fill('I won the lottery!');
    await page.getByRole('button', { name: 'Send' }).click();
    expect(await started).toMatchObject({ id: 'joy', intensity: 1.6 });
    await page.waitForTimeout(600); // onset 0.4 s, hold 0.8 s
    const during = await face.screenshot();
    if (process.env.EMOFACE_DEBUG)
      for (const [n, b] of Object.entries({ before, during })) writeFileSync(`/tmp/agent-${n}.png`, b);
    expect(await regionDiff(page, before, during, MOUTH)).toBeGreaterThan(3);
    const end = await ended;
    expect(end.id).toBe('joy');
    expect(page.getByRole('log').getByText('That is wonderful news!')).toBeTruthy();
    const joyMood = Number(await page.locator('#mood output[data-id=joy]').textContent());
    expect(joyMood).toBeGreaterThan(0.05);
    expect(errors, errors.join('\n')).toEqual([]);
    await page.close();
  });

  it('pad: a PAD preset changes the face; idle motion honours prefers-reduced-motion', async () => {
    const { page, errors } = await open('examples/pad.html');
    const face = page.locator('emoface-head');
    // Neutral (no mood building up yet). prefers-reduced-motion: idle keeps blinking (eyes) but the head and gaze stay still; the element
    // follows the setting while it runs.
    await page.emulateMedia({ reducedMotion: 'reduce' });
    await page.waitForTimeout(200);
    const still1 = await face.screenshot();
    await page.waitForTimeout(1200);
    const still2 = await face.screenshot();
    expect(await regionDiff(page, still1, still2, MOUTH)).toBeLessThan(0.05);
    await page.emulateMedia({ reducedMotion: 'no-preference' });
    await page.waitForTimeout(200);
    const moving1 = await face.screenshot();
    await page.waitForTimeout(1200);
    const moving2 = await face.screenshot();
    expect(await regionDiff(page, moving1, moving2, MOUTH)).toBeGreaterThan(0.2); // the same box moves without it
    await page.evaluate(() => (document.querySelector('emoface-head')!.idle = false));
    await page.waitForTimeout(200);
    const before = await face.screenshot();
    await page.getByRole('button', { name: 'angry' }).click();
    await page.waitForTimeout(300);
    const angry = await face.screenshot();
    if (process.env.EMOFACE_DEBUG)
      for (const [n, b] of Object.entries({ before, angry })) writeFileSync(`/tmp/pad-${n}.png`, b);
    expect(await regionDiff(page, before, angry, ALL)).toBeGreaterThan(1);
    expect(Number(await page.locator('#intensities output[data-id=angry]').textContent())).toBeCloseTo(1, 2);

    expect(errors, errors.join('\n')).toEqual([]);
    await page.close();
  });

  it('heads: three elements on one stage, attributes reflect, events fire, removal cleans up', async () => {
    const { page, errors } = await open('examples/heads.html');
    await expect
      .poll(() => page.locator('#info').textContent())
      .toContain('3 heads on the shared stage; renderer on');
    // Every head was drawn: its canvas is not one flat colour.
    const spread = await page.evaluate(() =>
      [...document.querySelectorAll('emoface-head')].map((el) => {
        const c = el.shadowRoot!.querySelector('canvas')!;
        const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
        let lo = 255;
        let hi = 0;
        for (let i = 0; i < d.length; i += 4) {
          lo = Math.min(lo, d[i]!);
          hi = Math.max(hi, d[i]!);
        }
        return hi - lo;
      }),
    );
    expect(
      spread.every((s) => s > 40),
      String(spread),
    ).toBe(true);

    // The light preset: flat differs from the default studio; back to studio looks as before.
    const first = page.locator('emoface-head').first();
    await page.evaluate(() => (document.querySelector('emoface-head')!.idle = false));
    await page.waitForTimeout(1500);
    const studio = await first.screenshot();
    const lightAttr = await page.evaluate(() => {
      const el = document.querySelector('emoface-head')!;
      el.light = 'flat';
      return el.getAttribute('light');
    });
    expect(lightAttr).toBe('flat');
    await page.waitForTimeout(300);
    const flat = await first.screenshot();
    await page.evaluate(() => (document.querySelector('emoface-head')!.light = 'studio'));
    await page.waitForTimeout(300);
    const studioAgain = await first.screenshot();
    expect(await regionDiff(page, studio, flat, ALL)).toBeGreaterThan(1);
    expect(await regionDiff(page, studio, studioAgain, ALL)).toBeLessThan(0.3);

    // Attributes ⇄ properties.
    const reflected = await page.evaluate(() => {
      const el = document.querySelector('emoface-head')!;
      el.expression = 'sad';
      el.setAttribute('intensity', '2');
      el.setMood({ joy: 0.25 });
      el.idle = false;
      return {
        expression: el.getAttribute('expression'),
        intensity: el.intensity,
        mood: el.getAttribute('mood'),
        idle: el.hasAttribute('idle'),
        head: el.head,
      };
    });
    expect(reflected).toEqual({
      expression: 'sad',
      intensity: 2,
      mood: 'joy 0.25',
      idle: false,
      head: 'male',
    });

    // Events from every head (they bubble to the section).
    await page.getByRole('button', { name: 'surprised 1' }).click();
    await expect.poll(() => page.locator('#events-log li').count()).toBe(3);
    await expect.poll(() => page.locator('#events-log li').count(), { timeout: 5_000 }).toBe(6); // …and their ends
    // A bad value is an error event naming it, not a silent no-op.
    const bad = await page.evaluate(() => {
      try {
        document.querySelector('emoface-head')!.trigger('smug', 1);
        return '';
      } catch (e) {
        return (e as Error).message;
      }
    });
    expect(bad).toMatch(/smug/);

    await page.getByRole('button', { name: 'Remove the third head' }).click();
    await expect.poll(() => page.locator('#info').textContent()).toContain('2 heads');
    await page.evaluate(() => document.querySelectorAll('emoface-head').forEach((h) => h.remove()));
    await expect
      .poll(() => page.locator('#info').textContent())
      .toContain('0 heads on the shared stage; renderer off');
    expect(errors, errors.join('\n')).toEqual([]);
    await page.close();
  });
});
