/**
 * §10 Avatars: the ARKit retargeting's cost. The solve (locate the 18 anchors, bounded least squares,
 * the map) of the CC0 fixture (public/avatars/mh-arkit.glb: 4,399 face vertices, 52 ARKit shapes) in
 * Node, the one implementation the browser runs at load (src/engine/arkit-fit.ts); and the viewer's
 * first face in headless Chromium (production build, 1280 × 800, a fresh browser context per load)
 * for the file with its map embedded, without it (solved at load), and without it on a reload (the map
 * from the browser's Cache Storage). First face = `performance.now()` (ms since navigation) when the
 * viewer has shown the avatar (`body[data-head]`).
 */
import { readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { Logger, NodeIO } from '@gltf-transform/core';
import type { Browser } from 'playwright-core';
import { fitArkitFace } from '../src/engine/index.js';
import { readArkitFace } from '../src/rig/arkit-gltf.js';
import { startStaticServer } from '../src/server/static.js';
import { buildPages, launch } from './lib/browser.js';
import { ROOT, type BenchOptions } from './lib/context.js';
import type { Figure } from './lib/figures.js';
import { median, spread } from './lib/stats.js';

const FIXTURE = join(ROOT, 'public/avatars/mh-arkit.glb');
const io = new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR));

/** The fixture with every node's extras (its embedded map) removed. */
export async function strippedFixture(): Promise<Uint8Array> {
  const doc = await io.readBinary(new Uint8Array(readFileSync(FIXTURE)));
  for (const n of doc.getRoot().listNodes()) n.setExtras({});
  return io.writeBinary(doc);
}

async function firstFace(
  browser: Browser,
  url: string,
  reloads: number,
): Promise<{ ms: number[]; from: string[]; mapMs: number[] }> {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  const ms: number[] = [];
  const from: string[] = [];
  const mapMs: number[] = [];
  try {
    const page = await context.newPage();
    for (let i = 0; i <= reloads; i++) {
      await page.goto(url);
      await page.waitForFunction(() => document.body.dataset.head !== undefined, undefined, {
        timeout: 120_000,
      });
      ms.push(await page.evaluate(() => performance.now()));
      from.push(await page.evaluate(() => document.body.dataset.arkitMap ?? 'file'));
      // The viewer's status line: "ARKit map solved at load (41 ms)" (or from a cache).
      const status = (await page.textContent('#status')) ?? '';
      mapMs.push(Number(/\((\d+) ms\)/.exec(status)?.[1] ?? NaN));
    }
  } finally {
    await context.close();
  }
  return { ms, from, mapMs };
}

export async function benchAvatar(o: BenchOptions): Promise<Figure[]> {
  const n = o.quick ? 5 : 20;
  // The solve in Node (same code as in the browser).
  const doc = await io.readBinary(new Uint8Array(readFileSync(FIXTURE)));
  const face = readArkitFace(doc);
  fitArkitFace(face); // warm the JIT
  const solve: number[] = [];
  const cpu: number[] = [];
  for (let i = 0; i < n; i++) {
    const t = performance.now();
    const c = process.cpuUsage();
    fitArkitFace(face);
    const d = process.cpuUsage(c);
    solve.push(performance.now() - t);
    cpu.push((d.user + d.system) / 1000);
  }

  const reps = o.quick ? 2 : 5;
  const dist = await buildPages(null);
  writeFileSync(join(dist, 'avatars/mh-arkit.nomap.glb'), await strippedFixture());
  const server = await startStaticServer(dist);
  const browser = await launch();
  const embedded: number[] = [],
    cold: number[] = [],
    warm: number[] = [];
  const origins = new Set<string>();
  const inPageSolve: number[] = [],
    inPageCache: number[] = [];
  try {
    await firstFace(browser, `${server.url}/?head=avatars/mh-arkit.glb`, 0); // warm-up, not counted
    for (let r = 0; r < reps; r++) {
      embedded.push(...(await firstFace(browser, `${server.url}/?head=avatars/mh-arkit.glb`, 0)).ms);
      const nomap = await firstFace(browser, `${server.url}/?head=avatars/mh-arkit.nomap.glb`, 1);
      cold.push(nomap.ms[0]!);
      warm.push(nomap.ms[1]!);
      inPageSolve.push(nomap.mapMs[0]!);
      inPageCache.push(nomap.mapMs[1]!);
      origins.add(nomap.from.join(' → '));
    }
  } finally {
    await browser.close();
    await server.close();
    rmSync(dist, { recursive: true, force: true });
  }
  const section = '10 avatars';
  return [
    {
      id: 'avatar.solve',
      section,
      label: 'ARKit map solve of the CC0 fixture (anchors + bounded least squares), Node',
      value: median(solve),
      unit: 'ms',
      better: 'lower',
      detail: `${spread(solve, 1)} over ${n}; the browser runs the same code at load`,
      digits: 1,
    },
    {
      id: 'avatar.solveCpu',
      section,
      label: 'ARKit map solve of the CC0 fixture, CPU time, Node',
      value: median(cpu),
      unit: 'ms',
      better: 'lower',
      detail: spread(cpu, 1),
      digits: 1,
    },
    {
      id: 'avatar.solveInPage',
      section,
      label: 'ARKit map solve at load in the viewer (Chromium): hash, read the face, solve, store',
      value: median(inPageSolve),
      unit: 'ms',
      better: 'lower',
      detail: spread(inPageSolve, 0),
      digits: 0,
    },
    {
      id: 'avatar.cacheInPage',
      section,
      label: 'the same on a reload: hash and Cache Storage look-up',
      value: median(inPageCache),
      unit: 'ms',
      better: 'lower',
      detail: spread(inPageCache, 0),
      digits: 0,
    },
    {
      id: 'avatar.firstFace.embedded',
      section,
      label: 'viewer first face, fixture with its map embedded',
      value: median(embedded),
      unit: 'ms',
      better: 'lower',
      detail: spread(embedded, 0),
      digits: 0,
    },
    {
      id: 'avatar.firstFace.solved',
      section,
      label: 'viewer first face, fixture without a map (solved at load)',
      value: median(cold),
      unit: 'ms',
      better: 'lower',
      detail: spread(cold, 0),
      digits: 0,
    },
    {
      id: 'avatar.firstFace.cached',
      section,
      label: 'viewer first face, fixture without a map, reloaded (map from Cache Storage)',
      value: median(warm),
      unit: 'ms',
      better: 'lower',
      detail: `${spread(warm, 0)}; map origin per load: ${[...origins].join('; ')}`,
      digits: 0,
    },
  ];
}
