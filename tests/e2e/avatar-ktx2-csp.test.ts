/**
 * The KTX2-textured CC0 avatar in the viewer served by the results server (`npm start`'s server, in
 * process), under its real Content-Security-Policy: the page's policy stays strict (no 'unsafe-eval'),
 * the Basis transcoder runs in its same-origin worker under that script's own policy, and the skin shows
 * its decoded texture — the face looks like the WebP twin's and not like the same avatar without its map.
 * The rig editor, served the same way, opens the Draco twin (its decoder a same-origin script, no eval).
 */
import { writeFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { SECURITY_HEADERS, TRANSCODER_WORKER_CSP } from '../../src/server/http.js';
import { resultsServerAndBrowser } from './results-server.js';
import { regionDiff } from './browser.js';
import { untexturedAvatarGlb } from './untextured-glb.js';

const env = resultsServerAndBrowser('emoface-e2e-ktx2-');

/** The avatar's face (cheeks, nose, lips) at 1 m frontal in the 1280 × 800 viewer. */
const FACE = { x0: 0.44, y0: 0.36, x1: 0.56, y1: 0.66 };

async function shot(page: Page): Promise<Buffer> {
  await page.waitForTimeout(400);
  return page.locator('#face').screenshot();
}

describe('a KTX2-textured avatar under the results server’s CSP', () => {
  it(
    'decodes its texture in the transcoder’s own worker; the page keeps its strict policy',
    { timeout: 240_000 },
    async () => {
      const context = await env.browser.newContext({
        viewport: { width: 1280, height: 800 },
        serviceWorkers: 'block',
      });
      const page = await context.newPage();
      const csp: string[] = [];
      const errors: string[] = [];
      page.on('console', (m) => {
        if (m.type() !== 'error') return;
        (/Content Security Policy|unsafe-eval/.test(m.text()) ? csp : errors).push(m.text());
      });
      page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
      const policies = new Map<string, string | undefined>();
      context.on('response', (r) =>
        policies.set(new URL(r.url()).pathname, r.headers()['content-security-policy']),
      );

      const open = async (head: string) => {
        await page.goto(`${env.server.url}/?head=${head}`);
        await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
        await expect
          .poll(() => page.evaluate(() => document.body.dataset.head), { timeout: 60_000 })
          .toBe(head);
        expect(await page.evaluate(() => document.body.dataset.error)).toBeUndefined();
        await page.getByLabel('idle motion').uncheck();
        return shot(page);
      };
      const ktx2 = await open('avatars/mh-arkit.ktx2.glb');

      // The page: the server's strict policy. The worker script: its own.
      const pagePolicy = policies.get('/');
      expect(pagePolicy).toBe(SECURITY_HEADERS['Content-Security-Policy']);
      expect(pagePolicy).not.toContain("'unsafe-eval'");
      const workers = [...policies.keys()].filter((p) => /^\/assets\/ktx2-worker-[\w-]+\.js$/.test(p));
      expect(workers.length).toBe(1);
      expect(policies.get(workers[0]!)).toBe(TRANSCODER_WORKER_CSP);
      expect(policies.get('/avatars/mh-arkit.ktx2.glb')).toBe(pagePolicy);

      const webp = await open('avatars/mh-arkit.meshopt.glb');
      // The same avatar without its skin map, through the Open button.
      await page.locator('#open').setInputFiles({
        name: 'bare.glb',
        mimeType: 'model/gltf-binary',
        buffer: await untexturedAvatarGlb(),
      });
      await expect
        .poll(() => page.evaluate(() => document.body.dataset.head), { timeout: 60_000 })
        .toBe('bare.glb');
      const bare = await shot(page);
      const debug = process.env.EMOFACE_DEBUG;
      if (debug)
        for (const [n, b] of Object.entries({ ktx2, webp, bare }))
          writeFileSync(`${debug}/ktx2-csp-${n}.png`, b);

      const twins = await regionDiff(page, ktx2, webp, FACE);
      const missing = await regionDiff(page, ktx2, bare, FACE);
      console.log(
        `face: KTX2 vs WebP ${twins.toFixed(2)}, KTX2 vs no map ${missing.toFixed(2)} (levels of 255)`,
      );
      expect(twins).toBeLessThan(2);
      expect(missing).toBeGreaterThan(10);
      expect(missing).toBeGreaterThan(8 * twins);
      expect(csp, csp.join('\n')).toEqual([]);
      expect(errors, errors.join('\n')).toEqual([]);
      await context.close();
    },
  );

  it('the rig editor opens the Draco twin under the same policy', { timeout: 180_000 }, async () => {
    const page = await env.browser.newPage({ viewport: { width: 1200, height: 800 } });
    const problems: string[] = [];
    page.on('console', (m) => {
      if (m.type() === 'error') problems.push(m.text());
    });
    page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
    const res = await page.goto(`${env.server.url}/rig.html`);
    expect(res?.headers()['content-security-policy']).toBe(SECURITY_HEADERS['Content-Security-Policy']);
    await page.setInputFiles('#file', 'public/avatars/mh-arkit.draco.glb');
    await page.waitForSelector('body[data-state=loaded]', { timeout: 90_000 });
    expect(await page.textContent('#scale-msg')).toMatch(/^a full body 1\.67 m tall: in metres/);
    expect(problems, problems.join('\n')).toEqual([]);
    await page.close();
  });
});
