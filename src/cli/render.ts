/**
 * `npm run -s render -- [options]`: stimulus images, sequences and whole stimulus sets, made by the real
 * renderer in headless Chromium (playwright-core + the system Chromium; nothing is downloaded).
 * See docs/rendering.md. Bad input: a one-line message on stderr, exit 2, nothing written.
 */
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { sculptedUrl } from '../render/sculpted-format.js';
import { basename, dirname, join, resolve } from 'node:path';
import { EMOFACE_VERSION } from '../study/session.js';
import { dataUrlBytes, openDistPage } from './page-session.js';
import { UsageError, parseRenderArgs, type RenderArgs, type StimulusJob } from './render-args.js';
import {
  checkDeformation,
  expandBatch,
  resolveHeadFile,
  sculptedFile,
  type NamedJob,
} from './render-batch.js';
import {
  batchManifestText,
  fileSha256 as sha256,
  manifestEntry,
  rendererBuild,
  setSha256,
  specSha256,
} from './render-manifest.js';
import { mergeShards, parseMergeArgs } from './render-merge.js';
import type { PageJob } from './render-page.js';
import { assignShards, shardLoads } from './render-shard.js';

const log = (msg: string) => process.stderr.write(`${msg}\n`);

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
  const urls = new Map<string, string>();
  const extra = new Map<string, string>();
  for (const f of new Set(headFiles)) {
    const path = `/__heads/${sha256(f).slice(0, 16)}.glb`;
    urls.set(f, path);
    extra.set(path, f);
    // The sculpted companion beside it, where the page's loadHead looks for it (deformation: sculpted).
    const companion = sculptedFile(f);
    if (existsSync(companion)) extra.set(sculptedUrl(path), companion);
  }
  const session = await openDistPage('render.html', {
    extra,
    viewport: { width: 600, height: 600 },
    consoleErrors: true,
  });
  const { page } = session;
  try {
    const gpu = await page.evaluate(() =>
      (window as unknown as { emofaceRender: { gpu(): string } }).emofaceRender.gpu(),
    );
    const toBuffer = dataUrlBytes;
    return {
      gpu,
      browserVersion: session.browserVersion,
      async render(job, headFile) {
        const pageJob: PageJob = { ...job, headUrl: `${session.url}${urls.get(headFile)}` };
        delete (pageJob as Partial<StimulusJob>).head;
        const url = await page.evaluate(
          (j) =>
            (
              window as unknown as { emofaceRender: { render(j: PageJob): Promise<string> } }
            ).emofaceRender.render(j),
          pageJob,
        );
        session.check('render');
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
      close: () => session.close(),
    };
  } catch (err) {
    await session.close();
    throw err;
  }
}

/** Runs the command. Returns the exit code. */
export async function main(argv: readonly string[]): Promise<number> {
  let args: RenderArgs;
  let jobs: NamedJob[];
  let hashes: Map<string, string>;
  let shard: ReturnType<typeof shardOf> | null = null;
  try {
    if (argv.includes('--merge')) {
      const merge = parseMergeArgs(argv);
      const n = mergeShards(merge);
      log(`merged ${n} stimuli from ${merge.dirs.length} shards → ${resolve(merge.out)}`);
      return 0;
    }
    args = parseRenderArgs(argv);
    jobs = args.batch
      ? expandBatch(args.batch, args.job, args.given)
      : [{ name: basename(args.out!, '.png'), job: args.job, headFile: resolveHeadFile(args.job.head) }];
    jobs.forEach(checkDeformation);
    hashes = new Map(jobs.map((j) => [j.headFile, sha256(j.headFile)] as const));
    if (args.batch && args.shard) {
      shard = shardOf(args, jobs, hashes);
      jobs = shard.jobs;
    }
  } catch (err) {
    if (err instanceof UsageError) {
      log(`emoface render: ${err.message}`);
      return 2;
    }
    throw err;
  }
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
    rendererBuild: rendererBuild(),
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
        batchManifestText({
          ...common,
          spec: basename(args.batch),
          specSha256: specSha256(readFileSync(args.batch, 'utf8')),
          ...(shard ? { shard: shard.info } : {}),
          stimuli: entries,
        }),
      );
      const which = shard
        ? ` (shard ${shard.info.index}/${shard.info.count} of ${shard.info.set.length})`
        : '';
      log(`rendered ${jobs.length} stimuli${which} in ${seconds.toFixed(1)} s → ${outDir}`);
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

/** The jobs of `--shard i/n` and the manifest's `shard`: the whole set's digest and names. */
function shardOf(args: RenderArgs, jobs: readonly NamedJob[], hashes: ReadonlyMap<string, string>) {
  const { index, count } = args.shard!;
  const all = jobs.map((j) => manifestEntry(`${j.name}.png`, j.job, j.headFile, hashes));
  const shards = assignShards(jobs, count);
  const loads = shardLoads(jobs, shards, count);
  const mine = loads[index - 1]!;
  const total = loads.reduce((a, l) => a + l.cost, 0);
  log(
    `shard ${index}/${count}: ${mine.stimuli} of ${jobs.length} stimuli, ` +
      `${((100 * mine.cost) / Math.max(1, total)).toFixed(1)} % of the estimated cost`,
  );
  return {
    jobs: jobs.filter((_, i) => shards[i] === index),
    info: { index, count, setSha256: setSha256(all), set: jobs.map((j) => j.name) },
  };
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
