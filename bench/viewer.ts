/**
 * §8 Viewer: the frame time of the viewer page (index.html, production build) in headless Chromium
 * (WebGL through SwiftShader, on the CPU), male head at 1 m frontal, angry at slider 1 × gain 2.4 (the
 * wrinkles follow the feature field: glabella furrows, nose-root lines), idle motion off, under the
 * `studio` light (skin textures, wrinkles, key/fill/rim) and under `flat` (the earlier look).
 *
 * A frame is the interval between successive requestAnimationFrame timestamps while the viewer's own
 * loop draws every frame: what a user of the viewer sees. Headless rAF runs on a virtual ~60 Hz clock,
 * so the floor is ≈ 16.7 ms; above it the interval is the cost of a frame on this CPU.
 */
import { rmSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { startStaticServer } from '../src/server/static.js';
import { buildPages, launch } from './lib/browser.js';
import type { BenchOptions } from './lib/context.js';
import type { Figure } from './lib/figures.js';
import { median, percentile } from './lib/stats.js';

const LIGHTS = ['studio', 'flat'] as const;
/** Viewer window, CSS px (device scale 1). */
const VIEWPORT = { width: 1280, height: 800 };

/**
 * rAF intervals (ms) of `n` frames after `warmup` unmeasured ones. A string, not a function: tsx would
 * wrap a named inner function in a helper the page does not have.
 */
function frameIntervals(page: Page, warmup: number, n: number): Promise<number[]> {
  return page.evaluate<number[]>(`new Promise((done) => {
    const ts = [];
    let seen = 0;
    const tick = (t) => {
      if (seen++ >= ${warmup}) ts.push(t);
      if (ts.length > ${n}) done(ts.slice(1).map((x, i) => x - ts[i]));
      else requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  })`);
}

export async function benchViewer(o: BenchOptions): Promise<Figure[]> {
  const frames = o.quick ? 60 : 300;
  const dist = await buildPages(null);
  const server = await startStaticServer(dist);
  const browser = await launch();
  try {
    const page = await browser.newPage({ viewport: VIEWPORT, deviceScaleFactor: 1 });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    await page.goto(`${server.url}/`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    await page.getByLabel('idle motion').uncheck();
    await page.getByRole('slider', { name: 'angry', exact: true }).fill('1');
    const canvas = await page.evaluate(() => {
      const c = document.querySelector('canvas#face') as HTMLCanvasElement;
      return `${c.width} × ${c.height}`;
    });
    const figures: Figure[] = [];
    const medians: Record<string, number> = {};
    for (const light of LIGHTS) {
      await page.getByRole('combobox', { name: 'Light' }).selectOption(light);
      await page.waitForSelector(`body[data-light=${light}]`);
      const dt = await frameIntervals(page, 30, frames);
      medians[light] = median(dt);
      figures.push(
        {
          id: `viewer.frameMs.${light}`,
          section: '8 viewer',
          label: `viewer frame time, ${light} light, median`,
          value: median(dt),
          unit: 'ms',
          better: 'lower',
          detail: `${frames} rAF intervals after 30 warm-up frames, canvas ${canvas} px, male head 1 m frontal, angry 1 × gain 2.4, idle off; mean ${(dt.reduce((s, x) => s + x, 0) / dt.length).toFixed(1)} ms, max ${Math.max(...dt).toFixed(1)} ms (${(1000 / median(dt)).toFixed(1)} frames/s at the median)`,
          digits: 1,
        },
        {
          id: `viewer.frameMsP95.${light}`,
          section: '8 viewer',
          label: `viewer frame time, ${light} light, p95`,
          value: percentile(dt, 95),
          unit: 'ms',
          better: 'lower',
          detail: `95th percentile (nearest rank) of the same ${frames} intervals`,
          digits: 1,
        },
      );
    }
    figures.push({
      id: 'viewer.studioOverFlat',
      section: '8 viewer',
      label: 'viewer frame time, studio ÷ flat (medians)',
      value: medians.studio! / medians.flat!,
      unit: '×',
      better: 'lower',
      detail: `what the studio light, skin textures and wrinkles cost per frame over the flat look on SwiftShader; headless rAF's floor is ≈ 16.7 ms, so a ratio near 1 with both near it says only that both fit a 60 Hz frame`,
      digits: 2,
    });
    if (errors.length) throw new Error(`the viewer reported: ${errors.join('; ')}`);
    return figures;
  } finally {
    await browser.close();
    await server.close();
    rmSync(dist, { recursive: true, force: true });
  }
}
