/**
 * The packed library, as a user gets it: `npm pack` (prepack builds dist-lib/), a fresh project in a temp
 * dir installs the tarball and three (offline-friendly: --prefer-offline), then
 *  - node imports `emoface` without three on disk, and `emoface/three` / `emoface/element` with it;
 *  - TypeScript resolves the three entry points' declarations;
 *  - a page written as in docs/embedding.md's quick start, bundled by Vite, shows a face in chromium.
 * About a minute on a 2-core machine.
 */
import { execFileSync } from 'node:child_process';
import {
  copyFileSync,
  existsSync,
  mkdirSync,
  mkdtempSync,
  readFileSync,
  renameSync,
  rmSync,
  writeFileSync,
} from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Browser } from 'playwright-core';
import { build, preview } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { collectErrors, launch } from '../e2e/browser.js';

const root = new URL('../..', import.meta.url).pathname;
const threeVersion = (
  JSON.parse(readFileSync(join(root, 'node_modules/three/package.json'), 'utf8')) as { version: string }
).version;
const jspsychVersion = (
  JSON.parse(readFileSync(join(root, 'node_modules/jspsych/package.json'), 'utf8')) as { version: string }
).version;
let dir = '';
let tarball = { filename: '', size: 0 };

const run = (cmd: string, args: string[], cwd: string) =>
  execFileSync(cmd, args, {
    cwd,
    encoding: 'utf8',
    stdio: ['ignore', 'pipe', 'pipe'],
    env: { ...process.env, npm_config_loglevel: 'error' },
  });
const node = (code: string) => run(process.execPath, ['--input-type=module', '-e', code], dir);

beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'emoface-pack-'));
  const out = run('npm', ['pack', '--json', '--pack-destination', dir], root);
  const [info] = JSON.parse(out.slice(out.search(/^\[/m))) as { filename: string; size: number }[];
  tarball = info!;
  writeFileSync(
    join(dir, 'package.json'),
    JSON.stringify({ name: 'emoface-example', private: true, type: 'module' }),
  );
  run(
    'npm',
    [
      'install',
      join(dir, tarball.filename),
      `three@${threeVersion}`,
      `jspsych@${jspsychVersion}`,
      '--prefer-offline',
      '--no-audit',
      '--no-fund',
    ],
    dir,
  );
}, 240_000);
afterAll(() => {
  if (dir) rmSync(dir, { recursive: true, force: true });
});

describe('npm pack → npm install → use', () => {
  it('is a small tarball with the library, its types and the heads', () => {
    expect(tarball.size).toBeLessThan(2_000_000);
    const pkg = join(dir, 'node_modules/emoface');
    for (const f of [
      'dist-lib/index.js',
      'dist-lib/three.js',
      'dist-lib/element.js',
      'dist-lib/jspsych.js',
      'dist-lib/jspsych.css',
      'dist-lib/types/engine/index.d.ts',
      'dist-lib/types/jspsych/index.d.ts',
    ])
      expect(() => readFileSync(join(pkg, f)), f).not.toThrow();
    expect(readFileSync(join(pkg, 'public/heads/male.glb')).subarray(0, 4).toString()).toBe('glTF');
    // The catalogue and the default two ship; the rest of the set is a build step (docs/heads.md).
    const heads = JSON.parse(readFileSync(join(pkg, 'public/heads/heads.json'), 'utf8')) as {
      heads: { file: string; bundled: boolean }[];
    };
    for (const h of heads.heads)
      expect(existsSync(join(pkg, 'public/heads', h.file)), h.file).toBe(h.bundled);
    // The sculpted companions (deformation: sculpted) stay out of the package: host them yourself.
    expect(existsSync(join(pkg, 'public/heads/male.sculpted.glb'))).toBe(false);
    const manifest = JSON.parse(readFileSync(join(pkg, 'package.json'), 'utf8')) as Record<string, unknown>;
    expect(manifest.dependencies).toBeUndefined(); // nothing but the peer three
    // The results server's run-time dependencies (better-sqlite3, pg) are deploy/'s, a workspace of the
    // repository: a library user installs none of them (docs/server.md, "Production install").
    expect(manifest.optionalDependencies).toBeUndefined();
    expect(existsSync(join(pkg, 'deploy'))).toBe(false);
    expect(existsSync(join(dir, 'node_modules/better-sqlite3'))).toBe(false);
    expect(existsSync(join(dir, 'node_modules/pg'))).toBe(false);
  });

  it('imports in node: the engine without three, the renderer and the element with it', () => {
    const out = node(`
      import { EmotionModel, expressionVectors } from 'emoface';
      import { loadHead, createFaceRenderer } from 'emoface/three';
      import { EmofaceHeadElement } from 'emoface/element';
      const m = new EmotionModel();
      m.trigger('joy', 0.3);
      m.update(0.4);
      console.log(JSON.stringify({ joy: m.emotion('joy'), jaw: expressionVectors('joy', 1).Jaw.length,
        three: typeof loadHead + typeof createFaceRenderer, element: typeof EmofaceHeadElement }));`);
    expect(JSON.parse(out)).toEqual({ joy: 0.3, jaw: 3, three: 'functionfunction', element: 'function' });

    const three = join(dir, 'node_modules/three');
    renameSync(three, `${three}-away`);
    try {
      expect(node(`import { blend } from 'emoface'; console.log(blend({ evil: 1 }).length);`).trim()).toBe(
        '54',
      );
      expect(() => node(`import 'emoface/three';`)).toThrow(/three/); // proves three really is gone
    } finally {
      renameSync(`${three}-away`, three);
    }
  }, 60_000);

  it('has declarations for every entry point', () => {
    writeFileSync(
      join(dir, 'check.ts'),
      `import { EmotionModel, type PAD } from 'emoface';
import { loadHead } from 'emoface/three';
import { EmofaceHeadElement, type ExpressionEventDetail } from 'emoface/element';
import { EmofaceTrialPlugin, protocolTimeline, type EmofaceTrialData } from 'emoface/jspsych';
const name: 'emoface-trial' = EmofaceTrialPlugin.info.name;
const first: EmofaceTrialData | null = null;
const trials: number = protocolTimeline({ participantId: 'p1', trials: 6 }).trials.length;
export { name, first, trials };
const pad: PAD = [0.4, 0.2, 0.1];
const face: EmofaceHeadElement = document.createElement('emoface-head');
face.setPAD(...pad);
face.addEventListener('expressionstart', (e) => console.log(e.detail.id satisfies string));\nconst detail: ExpressionEventDetail | null = null;
const id: string = face.trigger('joy', 0.3);
export { id, detail, loadHead, EmotionModel };
`,
    );
    writeFileSync(
      join(dir, 'tsconfig.json'),
      JSON.stringify({
        compilerOptions: {
          target: 'ES2022',
          module: 'ESNext',
          moduleResolution: 'Bundler',
          lib: ['ES2022', 'DOM'],
          strict: true,
          noEmit: true,
          skipLibCheck: true,
          types: [],
        },
        files: ['check.ts'],
      }),
    );
    expect(() =>
      run(process.execPath, [join(root, 'node_modules/typescript/bin/tsc'), '-p', dir], dir),
    ).not.toThrow();
  }, 60_000);

  describe('a bundled page with <emoface-head>', () => {
    let browser: Browser;
    beforeAll(async () => {
      // `npm test` (scripts/test-all.sh) makes sure Chromium is there before any suite starts.
      browser = await launch();
    }, 120_000);
    afterAll(async () => {
      await browser?.close();
    });

    it('shows a face', async () => {
      // docs/embedding.md, quick start: copy the heads, import the element, write the tag.
      const site = join(dir, 'site');
      mkdirSync(join(site, 'public/heads'), { recursive: true });
      for (const f of ['male.glb', 'female.glb'])
        copyFileSync(join(dir, 'node_modules/emoface/public/heads', f), join(site, 'public/heads', f));
      // The bundler can host a head too (exports "./heads/*").
      writeFileSync(
        join(site, 'url.js'),
        `import female from 'emoface/heads/female.glb?url';\nexport { female };\n`,
      );
      writeFileSync(
        join(site, 'index.html'),
        `<!doctype html><html><head><meta charset="utf-8"><title>t</title><link rel="icon" href="data:,"></head><body>
<emoface-head head="male" expression="joy" intensity="2.4" idle></emoface-head>
<script type="module">
  import 'emoface/element';
  document.querySelector('emoface-head').trigger('joy', 1.2);
</script>
<script type="module">
  import { female } from './url.js';
  document.body.dataset.female = female;
</script></body></html>`,
      );
      await build({ root: site, configFile: false, logLevel: 'warn', build: { outDir: 'dist' } });
      const server = await preview({
        root: site,
        configFile: false,
        logLevel: 'warn',
        build: { outDir: 'dist' },
        preview: { port: 0, host: '127.0.0.1' },
      });
      try {
        const page = await browser.newPage({ viewport: { width: 400, height: 400 } });
        const errors = collectErrors(page);
        await page.goto(server.resolvedUrls!.local[0]!);
        await page.waitForFunction(() => customElements.get('emoface-head') !== undefined);
        await page.evaluate(() => document.querySelector('emoface-head')!.ready);
        await page.waitForTimeout(200);
        const spread = await page.evaluate(() => {
          const c = document.querySelector('emoface-head')!.shadowRoot!.querySelector('canvas')!;
          const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
          let lo = 255;
          let hi = 0;
          for (let i = 0; i < d.length; i += 4) {
            lo = Math.min(lo, d[i]!);
            hi = Math.max(hi, d[i]!);
          }
          return hi - lo;
        });
        expect(spread).toBeGreaterThan(40);
        const female = await page.evaluate(async () => {
          const r = await fetch(document.body.dataset.female!);
          return new TextDecoder().decode((await r.arrayBuffer()).slice(0, 4));
        });
        expect(female).toBe('glTF');
        expect(errors, errors.join('\n')).toEqual([]);
        await page.close();
      } finally {
        await server.close();
      }
    }, 120_000);
  });
});
