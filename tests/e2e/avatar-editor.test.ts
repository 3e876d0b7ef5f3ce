/**
 * The rig editor takes the CC0 full-body ARKit avatar in real Chromium: the 1.67 m body is in metres,
 * the orientation check passes on its head, and auto-place puts the 18 anchors on its face. With its
 * map stripped, the editor fits it (residuals per expression), an anchor is corrected by a click and
 * the map refitted, and the map JSON (valid by schemas/arkit-map.schema.json) and the .glb with the map
 * embedded download (the map inside it is the one downloaded). The view frames the body's face and
 * zooms out to the whole body, and shows the avatar's own skin map (its pixels, against the same file
 * without the map; the KTX2 twin's map, transcoded, as the JPEG one). The Draco twin opens with the
 * same vertices as the uncompressed file, the meshopt + KTX2 twin opens.
 */
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import Ajv2020 from 'ajv/dist/2020.js';
import type { Browser } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { strippedFixture } from '../../bench/avatar.js';
import { collectErrors, launch, regionDiff, serveDist } from './browser.js';
import { untexturedAvatarGlb } from './untextured-glb.js';

const DIR = '.cache/avatar-editor';
type Hooks = {
  anchors(): Record<string, number[]>;
  project(f: string): [number, number] | null;
  state(): { placed: number; vertices: number; loaded: string | null };
};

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

  it('fits an ARKit avatar with no map, corrects an anchor, refits and downloads the map and the glb', async () => {
    mkdirSync(DIR, { recursive: true });
    writeFileSync(`${DIR}/mh-arkit-nomap.glb`, await strippedFixture());
    const page = await browser.newPage({ viewport: { width: 1200, height: 800 }, acceptDownloads: true });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/rig.html`);
    await page.setInputFiles('#file', `${DIR}/mh-arkit-nomap.glb`);
    await page.waitForSelector('body[data-arkit="0"]', { timeout: 90_000 });
    expect(await page.isVisible('#arkit-panel')).toBe(true);
    expect(await page.textContent('#arkit-summary')).toMatch(
      /^\d+ shapes, rank \d+.*anchors from its shapes\.$/,
    );
    // Ten expressions at 1.2 and 2.4: residual (mm) per row, the saturated shapes below it.
    const rows = await page.locator('#arkit-fits tbody tr.fit').allTextContents();
    expect(rows).toHaveLength(20);
    const committed = JSON.parse(readFileSync('public/avatars/mh-arkit.map.json', 'utf8')) as {
      fits: { id: string; gain: number; maxResidualMm: number }[];
    };
    const first = await page.locator('#arkit-fits tbody tr.fit').first().locator('td').allTextContents();
    expect(first[0]).toBe(committed.fits[0]!.id);
    expect(Number(first[3])).toBeCloseTo(committed.fits[0]!.maxResidualMm, 1);
    const saturated = await page.locator('#arkit-fits tbody tr.saturated').allTextContents();
    expect(saturated.length).toBeGreaterThan(0);
    expect(saturated[0]).toMatch(/^saturated: [a-zA-Z]+(, [a-zA-Z]+)*$/);

    // Its anchors, then move the left lip corner ~8 px right on the surface, and refit.
    await page.click('#arkit-anchors');
    await page.waitForSelector('body[data-state=rigged]', { timeout: 90_000 });
    const hooks = <T>(fn: (h: Hooks) => T) =>
      page.evaluate(`(${fn.toString()})(window.emofaceRigEditor)`) as Promise<T>;
    expect((await hooks((h) => h.state())).placed).toBe(18);
    await page.click('button[data-feature=LipCornerLeft]');
    const [x, y] = (await hooks((h) => h.project('LipCornerLeft')))!;
    const box = (await page.locator('#view').boundingBox())!;
    await page.mouse.click(box.x + x + 8, box.y + y);
    await page.click('#arkit-refit');
    await page.waitForSelector('body[data-arkit="2"]'); // the left corner and its mirror
    expect(await page.textContent('#status')).toMatch(
      /refitted with 2 corrected anchor\(s\): LipCornerLeft, LipCornerRight/,
    );
    expect(await page.textContent('#arkit-summary')).toMatch(/corrected: LipCornerLeft, LipCornerRight\.$/);
    await page.locator('#arkit-panel').scrollIntoViewIfNeeded();
    await page.screenshot({ path: `${DIR}/rig-editor-arkit.png` }); // docs/images/rig-editor-arkit.png

    const jsonDl = page.waitForEvent('download');
    await page.click('#arkit-map');
    await (await jsonDl).saveAs(`${DIR}/map.json`);
    const glbDl = page.waitForEvent('download');
    await page.click('#arkit-glb');
    await (await glbDl).saveAs(`${DIR}/mh-arkit-refit.glb`);
    expect(errors).toEqual([]);
    await page.close();

    const map = JSON.parse(readFileSync(`${DIR}/map.json`, 'utf8')) as {
      anchors: Record<string, { from: string }>;
    };
    const validate = new Ajv2020({ allErrors: true, strict: true }).compile(
      JSON.parse(readFileSync('schemas/arkit-map.schema.json', 'utf8')) as object,
    );
    expect(validate(map), JSON.stringify(validate.errors)).toBe(true);
    expect(map.anchors['LipCornerLeft']!.from).toBe('rig editor');
    expect(map.anchors['Jaw']!.from).toBe('profile:jawOpen');
    // The downloaded .glb carries that map.
    const bytes = readFileSync(`${DIR}/mh-arkit-refit.glb`);
    const jsonLen = bytes.readUInt32LE(12);
    const gltf = JSON.parse(bytes.subarray(20, 20 + jsonLen).toString()) as {
      nodes: { extras?: { emoface?: { arkitMap?: unknown } } }[];
    };
    const embedded = gltf.nodes.map((n) => n.extras?.emoface?.arkitMap).find((m) => m);
    expect(embedded).toEqual(map);
  });

  it('frames the face of the body, zooms out, and shows the avatar’s skin map', async () => {
    mkdirSync(DIR, { recursive: true });
    const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
    const errors = collectErrors(page);
    const hooks = <T>(fn: (h: Hooks) => T) =>
      page.evaluate(`(${fn.toString()})(window.emofaceRigEditor)`) as Promise<T>;
    await page.goto(`${server.url}/rig.html`);
    await page.setInputFiles('#file', 'public/avatars/mh-arkit.glb');
    await page.waitForSelector('body[data-state=loaded]', { timeout: 90_000 });
    await page.waitForTimeout(500); // the texture decodes after the mesh shows
    const view = page.locator('#view');
    const textured = await view.screenshot({ path: `${DIR}/editor-face.png` });
    await page.screenshot({ path: `${DIR}/editor-page.png` }); // docs/images/rig-editor-avatar-face.png

    // The face fills the view: brow to chin is over a third of its height (the whole 1.67 m body
    // would put them 2 % apart), and the eyes' midpoint is near the middle.
    await page.click('#auto');
    await page.waitForSelector('body[data-state=rigged]', { timeout: 90_000 });
    const box = (await view.boundingBox())!;
    const span = async () => {
      const [, yb] = (await hooks((h) => h.project('BrowInnerLeft')))!;
      const [, yj] = (await hooks((h) => h.project('Jaw')))!;
      return (yj - yb) / box.height;
    };
    const framed = await span();
    expect(framed).toBeGreaterThan(0.33);
    const [xl] = (await hooks((h) => h.project('LidUpperLeft')))!;
    const [xr] = (await hooks((h) => h.project('LidUpperRight')))!;
    expect(Math.abs((xl + xr) / 2 / box.width - 0.5)).toBeLessThan(0.05);
    // Scroll to zoom out: the whole body.
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    for (let i = 0; i < 12; i++) await page.mouse.wheel(0, 400);
    await page.waitForTimeout(300);
    const zoomed = await span();
    expect(zoomed).toBeLessThan(framed / 3);
    await view.screenshot({ path: `${DIR}/editor-zoomed-out.png` });

    // The skin map shows: the face differs from the same avatar without it.
    await page.locator('#file').setInputFiles({
      name: 'bare.glb',
      mimeType: 'model/gltf-binary',
      buffer: await untexturedAvatarGlb(),
    });
    await expect.poll(() => hooks((h) => h.state().loaded), { timeout: 90_000 }).toBe('bare.glb');
    await page.waitForTimeout(500);
    const bare = await view.screenshot({ path: `${DIR}/editor-face-bare.png` });
    // The KTX2 twin's map, transcoded by the page's Basis transcoder, shows as the JPEG one does.
    await page.setInputFiles('#file', 'public/avatars/mh-arkit.ktx2.glb');
    await expect.poll(() => hooks((h) => h.state().loaded), { timeout: 90_000 }).toBe('mh-arkit.ktx2.glb');
    const FACE = { x0: 0.42, y0: 0.3, x1: 0.58, y1: 0.7 };
    let ktx2 = bare;
    await expect
      .poll(
        async () => {
          ktx2 = await view.screenshot();
          return regionDiff(page, ktx2, bare, FACE);
        },
        { timeout: 60_000 },
      )
      .toBeGreaterThan(10); // the map transcodes after the mesh shows
    writeFileSync(`${DIR}/editor-face-ktx2.png`, ktx2);
    const diff = await regionDiff(page, textured, bare, FACE);
    const ktx2Diff = await regionDiff(page, textured, ktx2, FACE);
    console.log(`editor: KTX2 vs JPEG ${ktx2Diff.toFixed(1)} levels`);
    expect(ktx2Diff).toBeLessThan(3);
    console.log(
      `editor: face ${framed.toFixed(2)} of the view high, zoomed out ${zoomed.toFixed(3)}; skin map vs none ${diff.toFixed(1)} levels`,
    );
    expect(diff).toBeGreaterThan(10);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('opens the Draco twin (draco3d’s decoder from the app’s own assets) with the same vertices', async () => {
    const context = await browser.newContext({
      viewport: { width: 1200, height: 800 },
      serviceWorkers: 'block',
    });
    const requests: string[] = [];
    context.on('request', (r) => requests.push(r.url()));
    const page = await context.newPage();
    const errors = collectErrors(page);
    const hooks = <T>(fn: (h: Hooks) => T) =>
      page.evaluate(`(${fn.toString()})(window.emofaceRigEditor)`) as Promise<T>;
    await page.goto(`${server.url}/rig.html`);
    await page.setInputFiles('#file', 'public/avatars/mh-arkit.glb');
    await page.waitForSelector('body[data-state=loaded]', { timeout: 90_000 });
    const plain = (await hooks((h) => h.state())).vertices;
    expect(plain).toBeGreaterThan(10_000);
    await page.setInputFiles('#file', 'public/avatars/mh-arkit.draco.glb');
    await expect.poll(() => hooks((h) => h.state().loaded), { timeout: 90_000 }).toBe('mh-arkit.draco.glb');
    expect((await hooks((h) => h.state())).vertices).toBe(plain);
    expect(await page.textContent('#scale-msg')).toMatch(/^a full body 1\.67 m tall: in metres/);
    expect(requests.filter((u) => /\/assets\/draco_decoder-[\w-]+\.wasm$/.test(u)).length).toBeGreaterThan(0);
    expect(requests.filter((u) => !u.startsWith(`${server.url}/`) && !/^(blob|data):/.test(u))).toEqual([]);
    expect(errors).toEqual([]);
    await context.close();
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
