/**
 * The rig editor end to end: an unrigged head (the bundled male with its morph targets and emoface
 * extras stripped) is loaded through the file input; the anchors are auto-placed, then placed again by
 * clicks in the guided order (the right side mirrored); one is moved by a click on the surface (its
 * mirror follows); the rigged .glb and rig JSON are downloaded, and the exported head renders all ten
 * expressions through the render command's session, each unlike neutral. The export re-opens with its
 * rig JSON, and a bundled head opens with its rig, keeping all 18 regions from the file.
 */
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import Ajv2020 from 'ajv/dist/2020.js';
import { PNG } from 'pngjs';
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { defaultJob } from '../../src/cli/render-args.js';
import { resolveHeadFile } from '../../src/cli/render-batch.js';
import { openRenderSession } from '../../src/cli/render.js';
import { EXPRESSION_IDS } from '../../src/engine/index.js';
import { GUIDED_ORDER } from '../../src/rig/params.js';
import { collectErrors, launch, serveDist } from './browser.js';

const DIR = '.cache/rig-editor';
const STRIPPED = `${DIR}/plainhead.glb`;
const EXPORTED = `${DIR}/plainhead-rigged.glb`;

interface Hooks {
  state(): { loaded: string | null; placed: number; fromFile: string[] };
  anchors(): Record<string, [number, number, number]>;
  project(f: string): [number, number] | null;
}
const hooks = <T>(page: Page, fn: (h: Hooks) => T) =>
  page.evaluate(
    (src) => (0, eval)(src)((window as unknown as { emofaceRigEditor: Hooks }).emofaceRigEditor),
    fn.toString(),
  ) as Promise<T>;

let server: { url: string; close: () => Promise<void> };
let browser: Browser;

beforeAll(async () => {
  mkdirSync(DIR, { recursive: true });
  const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
  const doc = await io.readBinary(new Uint8Array(readFileSync('public/heads/male.glb')));
  for (const m of doc.getRoot().listMeshes()) {
    for (const p of m.listPrimitives()) for (const t of p.listTargets()) p.removeTarget(t);
    m.setExtras({});
  }
  for (const n of doc.getRoot().listNodes()) n.setExtras({});
  writeFileSync(STRIPPED, await io.writeBinary(doc));
  server = await serveDist();
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
  await server?.close();
});

describe('rig editor', () => {
  it('rigs an unrigged head: load, auto-place, guided clicks, move one anchor, export; the export renders all ten expressions', async () => {
    const page = await browser.newPage({ viewport: { width: 1200, height: 800 }, acceptDownloads: true });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/rig.html`);
    await page.setInputFiles('#file', STRIPPED);
    await page.waitForSelector('body[data-state=loaded]');
    expect(await page.textContent('#scale-msg')).toMatch(/fine/);
    expect(await page.textContent('#orient-msg')).toMatch(/standard/);

    await page.click('#auto');
    await page.waitForSelector('body[data-state=rigged]');
    expect((await hooks(page, (h) => h.state())).placed).toBe(18);

    // Guided placement: clicking where the automatic anchors are, in the guided order (10 clicks with
    // mirroring), puts all 18 back within 3 mm.
    const auto = await hooks(page, (h) => h.anchors());
    const view = (await page.locator('#view').boundingBox())!;
    await page.click('#guided');
    for (const f of GUIDED_ORDER) {
      const [px, py] = (await page.evaluate(
        (g) => (window as unknown as { emofaceRigEditor: Hooks }).emofaceRigEditor.project(g),
        f,
      ))!;
      await page.mouse.click(view.x + px, view.y + py);
    }
    const clicked = await hooks(page, (h) => h.anchors());
    for (const [f, p] of Object.entries(auto))
      expect(Math.hypot(...p.map((x, k) => x - clicked[f]![k]!)), f).toBeLessThan(0.003);
    expect(await page.textContent('#status')).toMatch(/all 18 anchors placed/);

    // Move the left cheek anchor: select it, click 25 px (about 1 cm) to the right of it on the surface.
    const before = await hooks(page, (h) => h.anchors());
    await page.click('button[data-feature=CheekLeft]');
    const [x, y] = (await hooks(page, (h) => h.project('CheekLeft')))!;
    const box = (await page.locator('#view').boundingBox())!;
    await page.mouse.click(box.x + x + 25, box.y + y + 6);
    const after = await hooks(page, (h) => h.anchors());
    expect(after['CheekLeft']).not.toEqual(before['CheekLeft']);
    expect(after['CheekRight']![0]).toBeCloseTo(-after['CheekLeft']![0], 3); // mirrored
    expect(after['Jaw']).toEqual(before['Jaw']);

    await page.selectOption('#heat', 'all');
    await page.screenshot({ path: `${DIR}/rig-editor-regions.png` });
    await page.selectOption('#heat', 'selected');
    await page.click('button[data-expression=joy]');
    await page.screenshot({ path: `${DIR}/rig-editor.png` });

    const glb = page.waitForEvent('download');
    await page.click('#export-glb');
    await (await glb).saveAs(EXPORTED);
    const json = page.waitForEvent('download');
    await page.click('#export-rig');
    await (await json).saveAs(`${DIR}/plainhead-rigged.rig.json`);
    expect(errors).toEqual([]);
    await page.close();

    const rig = JSON.parse(readFileSync(`${DIR}/plainhead-rigged.rig.json`, 'utf8')) as object;
    const validate = new Ajv2020({ allErrors: true, strict: true }).compile(
      JSON.parse(readFileSync('schemas/rig.schema.json', 'utf8')) as object,
    );
    expect(validate(rig), JSON.stringify(validate.errors)).toBe(true);

    const file = resolveHeadFile(EXPORTED);
    const session = await openRenderSession([file]);
    try {
      const shot = async (expression: string | null) =>
        PNG.sync.read(
          await session.render({ ...defaultJob(), head: file, expression, size: 160, idle: false }, file),
        );
      const neutral = await shot(null);
      const mean = (a: PNG, b: PNG) =>
        a.data.reduce((s, v, i) => s + (i % 4 === 3 ? 0 : Math.abs(v - b.data[i]!)), 0) /
        ((a.data.length * 3) / 4);
      for (const id of EXPRESSION_IDS) expect(mean(await shot(id), neutral), id).toBeGreaterThan(0.3);
    } finally {
      await session.close();
    }
  });

  it('re-opens the exported head with its rig JSON to continue editing', async () => {
    const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/rig.html`);
    await page.setInputFiles('#file', EXPORTED);
    await page.waitForSelector('body[data-state]');
    await page.setInputFiles('#file', `${DIR}/plainhead-rigged.rig.json`);
    await page.waitForFunction(() =>
      document.getElementById('status')?.textContent?.startsWith('rig imported'),
    );
    const rig = JSON.parse(readFileSync(`${DIR}/plainhead-rigged.rig.json`, 'utf8')) as {
      anchors: { feature: string; position: number[] }[];
    };
    const anchors = await hooks(page, (h) => h.anchors());
    for (const a of rig.anchors)
      a.position.forEach((x, k) => expect(anchors[a.feature]![k], a.feature).toBeCloseTo(x, 5));
    expect(errors).toEqual([]);
    await page.close();
  });

  it('opens a bundled head with its rig JSON, keeping every region from the file', async () => {
    const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/rig.html`);
    await page.click('button[data-bundled=female]');
    await page.waitForSelector('body[data-state=rigged]');
    const s = await hooks(page, (h) => h.state());
    expect(s.placed).toBe(18);
    expect(s.fromFile).toHaveLength(18);
    // Without a heat map the preview shows the head's skin detail and expression wrinkles.
    await page.selectOption('#heat', 'off');
    await page.click('button[data-expression=surprised]');
    await page.waitForTimeout(500); // the skin images decode asynchronously
    await page.screenshot({ path: `${DIR}/rig-editor-bundled-surprised.png` });
    expect(errors).toEqual([]);
    await page.close();
  });
});
