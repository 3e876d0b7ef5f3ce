/**
 * Screenshots of the heads for looking at them: serves scripts/snap/snap.html with Vite, drives
 * Debian's Chromium (SwiftShader WebGL) with playwright-core, writes PNGs.
 *
 * Usage: tsx scripts/snap-head.ts [--out DIR] [--chromium PATH] [--size PX] [--zoom F] SHOT...
 *   SHOT = head[:expression[:intensity[:view[:distance[:blink[:eyeYaw°[:eyePitch°[:headYaw°]]]]]]]],
 *   e.g. male:joy:2.4:frontal:1 or male::1:frontal:1:0:20:0:15 (view may also be a camera yaw in degrees)
 *   --context-loss also loses and restores the WebGL context and snaps after-context-restore.png.
 *   --lift M shifts the camera down by M metres (close-ups: 0.045 frames the mouth).
 *   Defaults: neutral, intensity 1, frontal, 1 m, eyes open.
 */
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { chromium } from 'playwright-core';
import { createServer } from 'vite';
import { chromiumExecutable, chromiumLaunchOptions } from '../src/cli/chromium.js';

const USAGE =
  'usage: tsx scripts/snap-head.ts [--out DIR] [--chromium PATH] [--size PX] [--zoom F] [--lift M] [--context-loss] SHOT...';

async function main(): Promise<void> {
  const { values, positionals } = parseArgs({
    options: {
      out: { type: 'string', default: '.cache/snaps' },
      chromium: { type: 'string', default: chromiumExecutable() },
      size: { type: 'string', default: '640' },
      zoom: { type: 'string', default: '1' },
      lift: { type: 'string', default: '0' },
      'context-loss': { type: 'boolean', default: false },
    },
    allowPositionals: true,
  });
  const out = values.out;
  const size = Number(values.size);
  const zoom = Number(values.zoom);
  const lift = Number(values.lift);
  const contextLoss = values['context-loss'];
  const shots = [...positionals];
  if (shots.length === 0 && !contextLoss) shots.push('male', 'female');
  mkdirSync(out, { recursive: true });
  const server = await createServer({
    root: process.cwd(),
    logLevel: 'error',
    server: { port: 0, host: '127.0.0.1' },
  });
  await server.listen();
  const address = server.httpServer?.address();
  const port = typeof address === 'object' && address ? address.port : 5173;
  const browser = await chromium.launch(
    chromiumLaunchOptions({
      executablePath: values.chromium,
      args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    }),
  );
  try {
    const page = await browser.newPage({ viewport: { width: size, height: size } });
    page.on('console', (m) => {
      if (m.type() === 'error' || m.type() === 'warning') console.log(`[page] ${m.text()}`);
    });
    await page.goto(`http://127.0.0.1:${port}/scripts/snap/snap.html`);
    await page.waitForFunction(() => (window as unknown as { snapReady?: boolean }).snapReady === true);
    await page.evaluate((s) => (window as unknown as { snapSize: (s: number) => void }).snapSize(s), size);
    if (contextLoss) {
      // Draw once, lose and restore the context, and snap again: the face must come back.
      await page.evaluate(async () =>
        (window as unknown as { snap: (o: unknown) => Promise<void> }).snap({ head: 'male' }),
      );
      const result = await page.evaluate(async () =>
        (window as unknown as { snapContextLoss: () => Promise<unknown> }).snapContextLoss(),
      );
      console.log('context loss:', JSON.stringify(result));
      await page.locator('#c').screenshot({ path: join(out, 'after-context-restore.png') });
      console.log(join(out, 'after-context-restore.png'));
    }
    for (const shot of shots) {
      const fields = shot.split(':');
      const [head = 'male', expression = '', intensity = '1', view = 'frontal', distance = '1', blink = '0'] =
        fields;
      const deg = (k: number) => (Number(fields[k] ?? '0') * Math.PI) / 180;
      const yaw = view === 'frontal' || view === 'lateral' ? undefined : (Number(view) * Math.PI) / 180;
      await page.evaluate(
        async (o) => {
          const w = window as unknown as { snap: (o: unknown) => Promise<void> };
          await w.snap(o);
        },
        {
          head,
          expression: expression || undefined,
          intensity: Number(intensity),
          distance: Number(distance) / zoom,
          ...(yaw === undefined ? { view } : { yaw }),
          blink: Number(blink),
          eyeYaw: deg(6),
          eyePitch: deg(7),
          headYaw: deg(8),
          targetY: lift,
        },
      );
      const file = join(out, `${shot.replaceAll(':', '_')}.png`);
      await page.locator('#c').screenshot({ path: file });
      console.log(file);
    }
  } finally {
    await browser.close();
    await server.close();
  }
}

main().catch((e: unknown) => {
  const usage =
    e instanceof TypeError && String((e as NodeJS.ErrnoException).code).startsWith('ERR_PARSE_ARGS');
  console.error(usage ? `snap-head: ${(e as Error).message}\n${USAGE}` : e);
  process.exit(usage ? 2 : 1);
});
