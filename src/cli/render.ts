/**
 * `npm run -s render -- [options]`: stimulus images, sequences and whole stimulus sets, made by the real
 * renderer in headless Chromium (playwright-core + the system Chromium; nothing is downloaded).
 * See docs/rendering.md. Bad input: a one-line message on stderr, exit 2, nothing written.
 */
import { createHash } from 'node:crypto';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, readdirSync, statSync, writeFileSync } from 'node:fs';
import { basename, dirname, join, resolve } from 'node:path';
import { chromium, type Browser, type Page } from 'playwright-core';
import { EMOFACE_VERSION } from '../study/session.js';
import { chromiumLaunchOptions } from './chromium.js';
import { UsageError, parseRenderArgs, type RenderArgs, type StimulusJob } from './render-args.js';
import { expandBatch, resolveHeadFile, type NamedJob } from './render-batch.js';
import type { PageJob } from './render-page.js';

const ROOT = resolve(import.meta.dirname, '../..');

const log = (msg: string) => process.stderr.write(`${msg}\n`);

/** Newest modification time (ms) of the files under the given paths. */
function newest(paths: string[]): number {
  let t = 0;
  const walk = (p: string) => {
    if (!existsSync(p)) return;
    const s = statSync(p);
    if (s.isDirectory()) for (const f of readdirSync(p)) walk(join(p, f));
    else t = Math.max(t, s.mtimeMs);
  };
  paths.forEach(walk);
  return t;
}

/**
 * Builds the app (vite build) when the built page is missing or older than the sources.
 * @param name the page, relative to dist/ (default `render.html`; the observer uses `observe.html`)
 */
export function ensureBuild(name = 'render.html'): void {
  const page = join(ROOT, 'dist', name);
  const sources = newest(
    ['src', 'public', 'render.html', 'observe.html', 'index.html', 'study.html', 'vite.config.ts'].map((p) =>
      join(ROOT, p),
    ),
  );
  if (existsSync(page) && statSync(page).mtimeMs >= sources) return;
  log('emoface render: building the app (vite build)…');
  execFileSync(
    process.execPath,
    [join(ROOT, 'node_modules/vite/bin/vite.js'), 'build', '--logLevel', 'error'],
    { cwd: ROOT, stdio: ['ignore', 'ignore', 'inherit'] },
  );
}

const sha256 = (file: string) => createHash('sha256').update(readFileSync(file)).digest('hex');

/** A rendering session: one browser, one page. */
export interface RenderSession {
  render(job: StimulusJob, headFile: string): Promise<Buffer>;
  sheet(items: { label: string; png: Buffer }[], columns: number, cell: number): Promise<Buffer>;
  /** Records the following renders into a VP8 WebM (WebCodecs in the page). */
  webmStart(size: number, fps: number): Promise<void>;
  /** Adds the last rendered image as the next video frame. */
  webmFrame(): Promise<void>;
  /** Finishes the video and returns the .webm bytes. */
  webmFinish(): Promise<Buffer>;
  readonly gpu: string;
  readonly browserVersion: string;
  close(): Promise<void>;
}

/** Starts Chromium on the built render page. */
export async function openRenderSession(headFiles: readonly string[]): Promise<RenderSession> {
  const launchOptions = chromiumLaunchOptions();
  ensureBuild();
  const { startStaticServer } = await import('../server/static.js');
  const urls = new Map<string, string>();
  const extra = new Map<string, string>();
  for (const f of new Set(headFiles)) {
    const path = `/__heads/${sha256(f).slice(0, 16)}.glb`;
    urls.set(f, path);
    extra.set(path, f);
  }
  const server = await startStaticServer(join(ROOT, 'dist'), { extra });
  let browser: Browser | null = null;
  try {
    browser = await chromium.launch(launchOptions);
    const page: Page = await browser.newPage({ viewport: { width: 600, height: 600 }, deviceScaleFactor: 1 });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    await page.goto(`${server.url}/render.html`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    const gpu = await page.evaluate(() =>
      (window as unknown as { emofaceRender: { gpu(): string } }).emofaceRender.gpu(),
    );
    const toBuffer = (url: string) => Buffer.from(url.slice(url.indexOf(',') + 1), 'base64');
    const b = browser;
    return {
      gpu,
      browserVersion: b.version(),
      async render(job, headFile) {
        const pageJob: PageJob = { ...job, headUrl: `${server.url}${urls.get(headFile)}` };
        delete (pageJob as Partial<StimulusJob>).head;
        const url = await page.evaluate(
          (j) =>
            (
              window as unknown as { emofaceRender: { render(j: PageJob): Promise<string> } }
            ).emofaceRender.render(j),
          pageJob,
        );
        if (errors.length) throw new Error(`the render page reported: ${errors.join('; ')}`);
        return toBuffer(url);
      },
      async sheet(items, columns, cell) {
        const list = items.map((i) => ({
          label: i.label,
          url: `data:image/png;base64,${i.png.toString('base64')}`,
        }));
        const url = await page.evaluate(
          ({ list, columns, cell }) =>
            (
              window as unknown as {
                emofaceRender: { sheet(l: unknown, c: number, s: number): Promise<string> };
              }
            ).emofaceRender.sheet(list, columns, cell),
          { list, columns, cell },
        );
        return toBuffer(url);
      },
      async webmStart(size, fps) {
        await page.evaluate(
          ({ size, fps }) =>
            (
              window as unknown as { emofaceRender: { webmStart(s: number, f: number): Promise<void> } }
            ).emofaceRender.webmStart(size, fps),
          { size, fps },
        );
      },
      async webmFrame() {
        await page.evaluate(() =>
          (window as unknown as { emofaceRender: { webmFrame(): void } }).emofaceRender.webmFrame(),
        );
      },
      async webmFinish() {
        return toBuffer(
          await page.evaluate(() =>
            (
              window as unknown as { emofaceRender: { webmFinish(): Promise<string> } }
            ).emofaceRender.webmFinish(),
          ),
        );
      },
      async close() {
        await b.close();
        await server.close();
      },
    };
  } catch (err) {
    await browser?.close();
    await server.close();
    throw err;
  }
}

/** Manifest entry of one image: its file and every parameter. */
function manifestEntry(file: string, job: StimulusJob, headFile: string, hashes: Map<string, string>) {
  return {
    file,
    ...job,
    background: `#${job.background.toString(16).padStart(6, '0')}`,
    headFile: basename(headFile),
    headSha256: hashes.get(headFile)!,
  };
}

/** Runs the command. Returns the exit code. */
export async function main(argv: readonly string[]): Promise<number> {
  let args: RenderArgs;
  let jobs: NamedJob[];
  try {
    args = parseRenderArgs(argv);
    jobs = args.batch
      ? expandBatch(args.batch, args.job, args.given)
      : [{ name: basename(args.out!, '.png'), job: args.job, headFile: resolveHeadFile(args.job.head) }];
  } catch (err) {
    if (err instanceof UsageError) {
      log(`emoface render: ${err.message}`);
      return 2;
    }
    throw err;
  }
  const hashes = new Map(jobs.map((j) => [j.headFile, sha256(j.headFile)] as const));
  let session: RenderSession;
  try {
    session = await openRenderSession(jobs.map((j) => j.headFile));
  } catch (err) {
    log(`emoface render: ${(err as Error).message.split('\n')[0]}`);
    return 1;
  }
  const common = {
    emofaceVersion: EMOFACE_VERSION,
    chromium: session.browserVersion,
    webglRenderer: session.gpu,
    command: ['npm', 'run', '-s', 'render', '--', ...argv],
  };
  try {
    if (args.batch) {
      const outDir = resolve(args.out!);
      mkdirSync(outDir, { recursive: true });
      const started = process.hrtime.bigint();
      const done: { label: string; png: Buffer }[] = [];
      const entries = [];
      for (const [k, j] of jobs.entries()) {
        const png = await session.render(j.job, j.headFile);
        writeFileSync(join(outDir, `${j.name}.png`), png);
        done.push({ label: j.name, png });
        entries.push(manifestEntry(`${j.name}.png`, j.job, j.headFile, hashes));
        log(`[${k + 1}/${jobs.length}] ${j.name}.png`);
      }
      const seconds = Number(process.hrtime.bigint() - started) / 1e9;
      if (args.sheet) {
        const expressions = new Set(jobs.map((j) => j.job.expression));
        const columns =
          expressions.size > 1 && expressions.size <= 12 && jobs.length % expressions.size === 0
            ? expressions.size
            : Math.ceil(Math.sqrt(jobs.length));
        const cell = Math.min(256, ...jobs.map((j) => j.job.size));
        writeFileSync(join(outDir, 'sheet.png'), await session.sheet(done, columns, cell));
        log('sheet.png');
      }
      writeFileSync(
        join(outDir, 'manifest.json'),
        JSON.stringify({ ...common, spec: basename(args.batch), stimuli: entries }, null, 2) + '\n',
      );
      log(`rendered ${jobs.length} stimuli in ${seconds.toFixed(1)} s → ${outDir}`);
    } else if (args.fps !== null) {
      const n = args.frames ?? Math.max(1, Math.round(args.duration! * args.fps));
      const out = resolve(args.out!);
      const stem = out.replace(/\.png$/i, '');
      mkdirSync(dirname(out), { recursive: true });
      const entries = [];
      if (args.webm) await session.webmStart(args.job.size, args.fps);
      for (let k = 0; k < n; k++) {
        const job = { ...args.job, time: k / args.fps };
        const png = await session.render(job, jobs[0]!.headFile);
        const file = `${stem}-${String(k).padStart(4, '0')}.png`;
        writeFileSync(file, png);
        if (args.webm) await session.webmFrame();
        entries.push(manifestEntry(basename(file), job, jobs[0]!.headFile, hashes));
        if (k % 10 === 0 || k === n - 1) log(`[${k + 1}/${n}] ${basename(file)}`);
      }
      writeFileSync(
        `${stem}.manifest.json`,
        JSON.stringify({ ...common, fps: args.fps, frames: n, stimuli: entries }, null, 2) + '\n',
      );
      if (args.webm) {
        writeFileSync(`${stem}.webm`, await session.webmFinish());
        log(`${stem}.webm`);
      }
    } else {
      const out = resolve(args.out!);
      mkdirSync(dirname(out), { recursive: true });
      writeFileSync(out, await session.render(args.job, jobs[0]!.headFile));
      log(out);
    }
    return 0;
  } finally {
    await session.close();
  }
}

const isMain = process.argv[1] && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (isMain) {
  main(process.argv.slice(2)).then(
    (code) => process.exit(code),
    (err: unknown) => {
      log(`emoface render: ${err instanceof Error ? err.message : String(err)}`);
      process.exit(1);
    },
  );
}
