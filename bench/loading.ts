/**
 * §2 Loading: bytes transferred to load the study page (study.html) with both heads, as the real server
 * (`npm start`, src/server) serves them, and the time to the first rendered face in a cold headless
 * Chromium on localhost.
 *
 * The app is built into a temporary folder (the production vite.config.ts; the repo's dist/ is left
 * alone) and served by src/server/main.ts as a child process. The figure is what it sends (it
 * compresses with brotli or gzip by Accept-Encoding); gzip and brotli sizes computed here are beside it.
 */
import { spawn } from 'node:child_process';
import { mkdirSync, readFileSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { brotliCompressSync, constants, gzipSync } from 'node:zlib';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS, EXTMeshoptCompression } from '@gltf-transform/extensions';
import { buildPages, launch } from './lib/browser.js';
import type { Figure } from './lib/figures.js';
import { ROOT, type BenchOptions } from './lib/context.js';
import { median, repeat, spread } from './lib/stats.js';

const ADMIN = 'bench-admin-token-0123456789abcdef';

/** Starts src/server/main.ts with `cwd` as its root (serving `cwd`/dist); resolves with its URL. */
function startServer(cwd: string): Promise<{ url: string; stop: () => Promise<void> }> {
  const proc = spawn(
    process.execPath,
    ['--import', import.meta.resolve('tsx'), join(ROOT, 'src/server/main.ts')],
    {
      cwd,
      env: {
        ...process.env,
        PORT: '0',
        HOST: '127.0.0.1',
        EMOFACE_DATA: join(cwd, 'data'),
        EMOFACE_ADMIN_TOKEN: ADMIN,
        EMOFACE_NO_BUILD: '1',
      },
      stdio: ['ignore', 'pipe', 'pipe'],
    },
  );
  let out = '';
  const exited = new Promise<void>((r) => proc.once('exit', () => r()));
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`server did not start in 60 s:\n${out}`)), 60_000);
    proc.stdout.on('data', (c: Buffer) => {
      out += c.toString();
      const m = /listening on (http:\/\/127\.0\.0\.1:\d+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({
          url: m[1]!,
          stop: async () => {
            proc.kill('SIGTERM');
            await exited;
          },
        });
      }
    });
    proc.stderr.on('data', (c: Buffer) => (out += c.toString()));
    proc.once('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`server exited (${code}) before listening:\n${out}`));
    });
  });
}

/** Instrumentation injected before the page's scripts: the time of the first WebGL draw call and of clicks. */
const INIT = `(() => {
  window.__bench = { firstDraw: null, clicks: [] };
  for (const C of [window.WebGLRenderingContext, window.WebGL2RenderingContext]) {
    if (!C) continue;
    for (const name of ['drawElements', 'drawArrays', 'drawElementsInstanced', 'drawArraysInstanced', 'drawRangeElements']) {
      const orig = C.prototype[name];
      if (!orig) continue;
      C.prototype[name] = function (...args) {
        if (window.__bench.firstDraw === null) window.__bench.firstDraw = performance.now();
        return orig.apply(this, args);
      };
    }
  }
  for (const type of ['click', 'submit']) document.addEventListener(type, () => window.__bench.clicks.push(performance.now()), true);
  window.__bench.screens = [];
  new MutationObserver(() => {
    const h = document.querySelector('.trial-screen') ? 'trial' : document.querySelector('section.screen h1')?.textContent;
    const last = window.__bench.screens[window.__bench.screens.length - 1];
    if (h && (!last || last.key !== h)) window.__bench.screens.push({ key: h, t: performance.now() });
  }).observe(document, { childList: true, subtree: true });
})();`;

/**
 * What the heads would weigh with EXT_meshopt_compression (glTF-Transform, FILTER method, no other
 * change) and then gzip: bytes, raw and gzipped. A measured estimate for the heads pipeline's owner;
 * the page would also need the meshopt decoder (GLTFLoader.setMeshoptDecoder).
 */
async function meshoptSizes(files: readonly string[]): Promise<{ raw: number; gzip: number } | null> {
  // meshoptimizer comes with @gltf-transform/extensions (not a direct dependency): skip when absent.
  let MeshoptEncoder, MeshoptDecoder;
  try {
    ({ MeshoptEncoder, MeshoptDecoder } = await import('meshoptimizer'));
  } catch {
    return null;
  }
  await MeshoptEncoder.ready;
  await MeshoptDecoder.ready;
  const io = new NodeIO()
    .registerExtensions(ALL_EXTENSIONS)
    .registerDependencies({ 'meshopt.encoder': MeshoptEncoder, 'meshopt.decoder': MeshoptDecoder });
  let raw = 0;
  let gzip = 0;
  const warn = console.warn;
  console.warn = () => {}; // glTF-Transform's notes on sparse accessors
  try {
    for (const f of files) {
      const doc = await io.read(f);
      doc
        .createExtension(EXTMeshoptCompression)
        .setRequired(true)
        .setEncoderOptions({ method: EXTMeshoptCompression.EncoderMethod.FILTER });
      const out = await io.writeBinary(doc);
      raw += out.length;
      gzip += gzipSync(out, { level: 9 }).length;
    }
  } finally {
    console.warn = warn;
  }
  return { raw, gzip };
}

/**
 * The worst case of the head set for one participant who sees two heads: the page's bytes without heads
 * (`pageBytes`, as served) plus the two largest heads of the catalogue in `dist`/heads, brotli at the
 * server's quality (src/server/static.ts: 9). Null without a catalogue.
 */
function setWorstCase(
  dist: string,
  pageBytes: number,
): { bytes: number; headsMB: number; largest: string; count: number } | null {
  let catalogue: { heads: { id: string; file: string }[] };
  try {
    catalogue = JSON.parse(readFileSync(join(dist, 'heads/heads.json'), 'utf8')) as typeof catalogue;
  } catch {
    return null;
  }
  const sizes = catalogue.heads
    .map((h) => {
      try {
        const raw = readFileSync(join(dist, 'heads', h.file));
        const br = brotliCompressSync(raw, { params: { [constants.BROTLI_PARAM_QUALITY]: 9 } }).length;
        return { id: h.id, br };
      } catch {
        return null; // not in this checkout (an optional download)
      }
    })
    .filter((x) => x !== null)
    .sort((a, b) => b.br - a.br);
  if (sizes.length < 2) return null;
  const two = sizes[0]!.br + sizes[1]!.br;
  return {
    bytes: pageBytes + two,
    headsMB: two / 1e6,
    largest: `${sizes[0]!.id} and ${sizes[1]!.id}`,
    count: sizes.length,
  };
}

interface Load {
  bytes: number;
  requests: { url: string; bytes: number; body: number; encoding: string }[];
  firstDraw: number;
  screens: number;
  headsLoaded: number;
  domContentLoaded: number;
}

/** One cold load: a fresh browser, the study page clicked through as fast as automation can. */
async function coldLoad(base: string, id: string): Promise<Load> {
  const browser = await launch();
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
    await page.addInitScript(INIT);
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    const requests: Load['requests'] = [];
    const pending: Promise<void>[] = [];
    // blob: and data: URLs (the glbs' embedded textures, decoded by the loader) are not transferred.
    page.on('requestfinished', (req) => {
      if (/^(blob|data):/.test(req.url())) return;
      pending.push(
        Promise.all([req.sizes(), req.response()]).then(([s, res]) => {
          requests.push({
            url: req.url(),
            bytes: s.responseBodySize + s.responseHeadersSize,
            body: s.responseBodySize,
            encoding: res?.headers()['content-encoding'] ?? 'identity',
          });
        }),
      );
    });
    await page.goto(`${base}/study.html?pilot=1&participant=${id}`);
    await page.check('input[name=consent]');
    await page.click('button:not([disabled])');
    await page.fill('input[name=age]', '30');
    await page.fill('input[name=gender]', 'x');
    await page.fill('input[name=culture]', 'x');
    await page.click('button[type=submit]');
    await page.click('section.screen:has(h1:text-is("Instructions")) button');
    try {
      await page.waitForFunction(
        () => (window as unknown as { __bench: { firstDraw: number | null } }).__bench.firstDraw !== null,
        null,
        {
          timeout: 60_000,
        },
      );
    } catch (err) {
      const screen = await page
        .locator('body')
        .innerText()
        .catch(() => '');
      throw new Error(
        `${(err as Error).message}; page errors: ${errors.join('; ') || 'none'}; the page shows: ${screen.slice(0, 300)}`,
      );
    }

    await page.waitForLoadState('networkidle');
    const r = await page.evaluate(() => {
      const b = (
        window as unknown as {
          __bench: { firstDraw: number; clicks: number[]; screens: { key: string; t: number }[] };
        }
      ).__bench;
      const heads = performance
        .getEntriesByType('resource')
        .filter((e) => e.name.endsWith('.glb'))
        .map((e) => (e as PerformanceResourceTiming).responseEnd);
      const nav = performance.getEntriesByType('navigation')[0] as PerformanceNavigationTiming;
      return {
        firstDraw: b.firstDraw,
        clicks: b.clicks,
        screens: b.screens,
        heads,
        dcl: nav.domContentLoadedEventEnd,
      };
    });
    await Promise.all(pending);
    if (r.heads.length < 2) throw new Error(`the study page loaded ${r.heads.length} heads, expected 2`);
    // Time automation spent on each screen: from its appearance to the last click before the next one.
    let screens = 0;
    r.screens.forEach((sc, i) => {
      const next = r.screens[i + 1]?.t ?? Infinity;
      const clicks = r.clicks.filter((c) => c >= sc.t && c < next);
      if (sc.key !== 'trial' && clicks.length) screens += Math.max(...clicks) - sc.t;
    });
    return {
      bytes: requests.reduce((s, x) => s + x.bytes, 0),
      requests,
      firstDraw: r.firstDraw,
      screens,
      headsLoaded: Math.max(...r.heads),
      domContentLoaded: r.dcl,
    };
  } finally {
    await browser.close();
  }
}

export async function benchLoading(o: BenchOptions): Promise<Figure[]> {
  const build = await buildPages(null);
  const root = join(build, '..', `${build.split('/').pop()}-root`);
  mkdirSync(root, { recursive: true });
  const { renameSync } = await import('node:fs');
  renameSync(build, join(root, 'dist'));
  const dist = join(root, 'dist');
  const server = await startServer(root);
  try {
    const loads: Load[] = [];
    const firstFace = await repeat(
      async (i) => {
        const l = await coldLoad(server.url, `bench-${i < 0 ? 'warm' : i}`);
        loads.push(l);
        return l.firstDraw;
      },
      { warmup: 1, reps: o.quick ? 2 : 5 },
    );
    const measured = loads.slice(1);
    const net = measured.map((l) => l.firstDraw - l.screens);
    const first = measured[0]!;
    // Compressed sizes of the same files (what a compressing server or CDN would send).
    let gzip = 0;
    let brotli = 0;
    let headBytes = 0;
    let headGzip = 0;
    let headServed = 0;
    let raw = 0;
    const headFiles: string[] = [];
    for (const req of first.requests) {
      const path = decodeURIComponent(new URL(req.url).pathname);
      let body: Buffer;
      try {
        body = readFileSync(join(dist, path === '/' ? 'index.html' : path));
      } catch {
        continue;
      }
      const headers = req.bytes - req.body;
      const gz = gzipSync(body, { level: 9 }).length;
      raw += body.length + headers;
      if (path.endsWith('.glb')) {
        headServed += req.bytes;
        headBytes += body.length;
        headGzip += gz;
        headFiles.push(join(dist, path));
      }
      gzip += gz + headers;
      brotli +=
        brotliCompressSync(body, { params: { [constants.BROTLI_PARAM_QUALITY]: 11 } }).length + headers;
    }
    const list = first.requests
      .map((r) => `${new URL(r.url).pathname} ${(r.bytes / 1e3).toFixed(1)} kB ${r.encoding}`)
      .join(', ');
    const encoded = first.requests.filter((r) => r.encoding !== 'identity').length;
    const MB = 1e6;
    const meshopt = await meshoptSizes(headFiles);
    const set = setWorstCase(dist, first.bytes - headServed);
    return [
      {
        id: 'loading.bytes',
        section: '2 loading',
        label: 'study page + both heads, as served',
        value: first.bytes / MB,
        unit: 'MB',
        goal: { op: '<=', value: 1.5 },
        detail: `${first.requests.length} requests, headers included, ${encoded} of them compressed by the server (Content-Encoding), bytes on the wire as Playwright counts them (encoded body + headers): ${list}. The two heads: ${(headServed / MB).toFixed(3)} MB as served, ${(headBytes / MB).toFixed(3)} MB raw; the whole page raw (the same files uncompressed + the same headers) ${(raw / MB).toFixed(3)} MB`,
        digits: 3,
      },
      {
        id: 'loading.bytesGzip',
        section: '2 loading',
        label: 'the same files, each gzip -9 (reference)',
        value: gzip / MB,
        unit: 'MB',
        better: 'lower',
        detail: 'zlib gzip level 9 of each file + the same headers, computed here',
        digits: 3,
      },
      {
        id: 'loading.bytesBrotli',
        section: '2 loading',
        label: 'the same files, each brotli 11 (reference)',
        value: brotli / MB,
        unit: 'MB',
        better: 'lower',
        detail: 'zlib brotli quality 11 of each file + the same headers, computed here',
        digits: 3,
      },
      ...(set
        ? [
            {
              id: 'loading.bytesSetWorst',
              section: '2 loading',
              label: 'study page + the two largest heads of the set, as served',
              value: set.bytes / MB,
              unit: 'MB',
              goal: { op: '<=', value: 1.5 },
              detail: `heads are fetched on demand (only those the protocol names), so a participant who sees two heads of the set (public/heads/heads.json, ${set.count} heads) gets the page without heads as measured above plus the heads' brotli at the server's quality 9: the two largest are ${set.largest} (${set.headsMB.toFixed(3)} MB)`,
              digits: 3,
            } satisfies Figure,
          ]
        : []),
      ...(meshopt
        ? [
            {
              id: 'loading.headsMeshoptGzip',
              section: '2 loading',
              label: 'the two heads with meshopt compression, gzip -9',
              value: meshopt.gzip / MB,
              unit: 'MB',
              better: 'lower',
              detail: `glTF-Transform EXT_meshopt_compression (FILTER) on the served glbs: ${(meshopt.raw / MB).toFixed(3)} MB raw, ${(meshopt.gzip / MB).toFixed(3)} MB gzipped, against ${(headBytes / MB).toFixed(3)} MB raw and ${(headGzip / MB).toFixed(3)} MB gzipped today; an estimate, not served`,
              digits: 3,
            } satisfies Figure,
          ]
        : []),
      {
        id: 'loading.firstFace',
        section: '2 loading',
        label: 'first rendered face, cold Chromium, less the participant screens',
        value: median(net),
        unit: 'ms',
        goal: { op: '<=', value: 1000 },
        detail: `navigation start → first WebGL draw of the face, minus the time automation spent on the consent, form and instruction screens (each from its appearance to its last click); ${spread(net, 0)}`,
        digits: 0,
      },
      {
        id: 'loading.firstFaceClicked',
        section: '2 loading',
        label: 'first rendered face, cold Chromium, screens clicked by automation',
        value: median(firstFace),
        unit: 'ms',
        better: 'lower',
        detail: `${spread(firstFace, 0)}; screens took ${spread(
          measured.map((l) => l.screens),
          0,
        )} ms; both heads loaded at ${spread(
          measured.map((l) => l.headsLoaded),
          0,
        )} ms; DOMContentLoaded ${spread(
          measured.map((l) => l.domContentLoaded),
          0,
        )} ms`,
        digits: 0,
      },
    ];
  } finally {
    await server.stop();
    rmSync(root, { recursive: true, force: true });
  }
}
