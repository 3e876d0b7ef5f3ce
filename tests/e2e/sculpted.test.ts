/**
 * `deformation: sculpted` in real Chromium: the render command and <emoface-head> realise the feature
 * field through the bundled head's sculpted face units (its `.sculpted.glb` companion), which changes the
 * face; `regions` (the default) is unchanged — the golden images — and never fetches the companion.
 */
import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Browser } from 'playwright-core';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { defaultJob, type StimulusJob } from '../../src/cli/render-args.js';
import { resolveHeadFile } from '../../src/cli/render-batch.js';
import { openRenderSession, type RenderSession } from '../../src/cli/render.js';
import { GOLDEN_DIR } from '../../scripts/goldens.js';
import { collectErrors, launch, regionDiff, serveDist } from './browser.js';
import { meanDiff } from './pixels.js';

const male = resolveHeadFile('male');
const decode = (b: Buffer) => PNG.sync.read(b);
// The face at 1 m frontal, 256 px: brows to chin.
const FACE = { x0: 0.35, y0: 0.33, x1: 0.65, y1: 0.72 };

describe('render command: --deformation', () => {
  let session: RenderSession;
  beforeAll(async () => {
    session = await openRenderSession([male]);
  }, 180_000);
  afterAll(async () => session?.close());
  const render = async (over: Partial<StimulusJob>) =>
    decode(await session.render({ ...defaultJob(), size: 256, idle: false, ...over }, male));

  it('regions is the default and unchanged: it matches the golden images', async () => {
    for (const expression of ['angry', 'surprised']) {
      const want = decode(readFileSync(join(GOLDEN_DIR, `male-${expression}.png`)));
      expect(meanDiff(await render({ expression, deformation: 'regions' }), want)).toBeLessThan(0.5);
    }
  });

  it('sculpted changes the expressive face, not the neutral one', async () => {
    const neutralR = await render({ expression: null });
    const neutralS = await render({ expression: null, deformation: 'sculpted' });
    expect(meanDiff(neutralR, neutralS, FACE)).toBeLessThan(0.2);
    for (const expression of ['angry', 'surprised', 'joy']) {
      const r = await render({ expression });
      const s = await render({ expression, deformation: 'sculpted' });
      const moved = meanDiff(neutralS, s, FACE);
      // The sculpted expression moves the face …
      expect(moved, `${expression}: sculpted vs neutral`).toBeGreaterThan(2);
      // … and differently from the regions path.
      expect(meanDiff(r, s, FACE), `${expression}: sculpted vs regions`).toBeGreaterThan(2);
    }
  });
});

describe('render command: bad deformation input', () => {
  const run = (...args: string[]) =>
    spawnSync('npx', ['tsx', 'src/cli/render.ts', ...args], { encoding: 'utf8', timeout: 120_000 });

  it('names the allowed values, and a head without a companion', () => {
    const out = join(mkdtempSync(join(tmpdir(), 'emoface-sculpt-')), 'x.png');
    const bad = run('--deformation', 'blob', '--out', out);
    expect(bad.status).toBe(2);
    expect(bad.stderr.trim()).toBe('emoface render: --deformation must be regions or sculpted, got "blob"');
    const dir = mkdtempSync(join(tmpdir(), 'emoface-sculpt-'));
    copyFileSync(male, join(dir, 'mine.glb'));
    const lone = run('--head', join(dir, 'mine.glb'), '--deformation', 'sculpted', '--out', out);
    expect(lone.status).toBe(2);
    expect(lone.stderr).toMatch(
      /deformation sculpted: head ".*mine\.glb" has no sculpted companion .*mine\.sculpted\.glb/,
    );
  });
});

describe('<emoface-head deformation>', () => {
  let server: Awaited<ReturnType<typeof serveDist>>;
  let browser: Browser;
  beforeAll(async () => {
    server = await serveDist();
    browser = await launch();
  }, 180_000);
  afterAll(async () => {
    await browser?.close();
    await server?.close();
  });

  it('sculpted fetches the companion and changes the face; regions never fetches it', async () => {
    const page = await browser.newPage({ viewport: { width: 1100, height: 800 } });
    const errors = collectErrors(page);
    const fetched: string[] = [];
    page.on('request', (r) => fetched.push(r.url()));
    await page.goto(`${server.url}/examples/heads.html`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    const el = page.locator('#c');
    const loaded = () =>
      page.evaluate(
        () =>
          new Promise<string>((r) =>
            document.querySelector('#c')!.addEventListener('load', (e) => r((e as CustomEvent).detail.url), {
              once: true,
            }),
          ),
      );
    await page.evaluate(() => {
      const c = document.querySelector('#c')! as HTMLElement & { idle: boolean };
      c.idle = false;
      c.setAttribute('view', 'frontal');
      c.setAttribute('intensity', '2.4');
      c.setAttribute('expression', 'angry');
    });
    await page.waitForTimeout(800);
    const regions = await el.screenshot();
    expect(fetched.filter((u) => u.includes('.sculpted.glb'))).toEqual([]);

    const sculptedLoad = loaded();
    await page.evaluate(() => document.querySelector('#c')!.setAttribute('deformation', 'sculpted'));
    expect(await sculptedLoad).toMatch(/heads\/female\.glb$/);
    await page.waitForTimeout(500);
    const sculpted = await el.screenshot();
    expect(fetched.filter((u) => u.endsWith('/heads/female.sculpted.glb')).length).toBe(1);
    expect(
      await regionDiff(page, regions, sculpted, { x0: 0.3, y0: 0.25, x1: 0.7, y1: 0.75 }),
    ).toBeGreaterThan(1);

    // Back to regions: the same face as before (the rig loaded first is reused).
    const back = loaded();
    await page.evaluate(() => document.querySelector('#c')!.setAttribute('deformation', 'regions'));
    await back;
    await page.waitForTimeout(500);
    expect(
      await regionDiff(page, regions, await el.screenshot(), { x0: 0, y0: 0, x1: 1, y1: 1 }),
    ).toBeLessThan(0.2);

    // A bad value: the element says what is allowed.
    const failed = page.evaluate(
      () =>
        new Promise<string>((r) =>
          document
            .querySelector('#c')!
            .addEventListener('error', (e) => r((e as CustomEvent).detail.error.message), { once: true }),
        ),
    );
    await page.evaluate(() => document.querySelector('#c')!.setAttribute('deformation', 'clay'));
    expect(await failed).toBe('<emoface-head> attribute deformation="clay" must be regions or sculpted');
    expect(errors.filter((e) => !e.includes('deformation="clay"'))).toEqual([]);
    await page.close();
  });

  it('the viewer switches Deformation and keeps the head', async () => {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    await page.getByLabel('idle motion').uncheck();
    await page.getByRole('slider', { name: 'angry', exact: true }).fill('1');
    await page.waitForTimeout(1500); // the emotion model's mood is off; sliders act at once
    const regions = await page.locator('#face').screenshot();
    await page.getByRole('combobox', { name: 'Deformation' }).selectOption('sculpted');
    await page.waitForFunction(() => document.body.dataset.deformation === 'sculpted', null, {
      timeout: 60_000,
    });
    await page.waitForTimeout(300);
    const sculpted = await page.locator('#face').screenshot();
    expect(await page.evaluate(() => document.body.dataset.head)).toBe('male');
    expect(await regionDiff(page, regions, sculpted, { x0: 0.4, y0: 0.3, x1: 0.6, y1: 0.7 })).toBeGreaterThan(
      1,
    );
    expect(errors).toEqual([]);
    await page.close();
  });
});
