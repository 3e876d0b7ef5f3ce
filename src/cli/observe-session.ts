/**
 * The Node half of the observer: one headless Chromium page (./page-session.ts, as the render
 * command's) that loads the face-api expression network from its npm package, observes images one by
 * one and draws the heat-map. Nothing is downloaded.
 */
import { readFileSync, readdirSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, extname, join } from 'node:path';
import type { HeatmapData } from './observe-heatmap.js';
import type { ObserverInfo, ObserverSetup, PageResult } from './observe-page.js';
import type { ObserverBackend } from './observe-args.js';
import { dataUrlBytes, openDistPage } from './page-session.js';

const require = createRequire(import.meta.url);

/** The package folders holding the model weights and the tfjs WASM binaries. */
function packageDir(name: string): string {
  return dirname(require.resolve(`${name}/package.json`));
}

/** The observer model, for observations.json. */
export interface ObserverModel {
  readonly name: string;
  /** The @vladmandic/face-api package version that ships the weights. */
  readonly version: string;
  readonly detector: string;
  readonly backend: string;
  readonly tfjs: string;
  readonly chromium: string;
}

/** An open observer page. */
export interface ObserverSession {
  readonly model: ObserverModel;
  /** Observes the image at index `k` of the files the session was opened with. */
  observe(k: number): Promise<PageResult>;
  /** Draws the confusion heat-map; PNG bytes. */
  heatmap(data: HeatmapData): Promise<Buffer>;
  close(): Promise<void>;
}

type PageApi = {
  emofaceObserve: {
    setup(s: ObserverSetup): Promise<ObserverInfo>;
    observe(url: string): Promise<PageResult>;
    heatmap(d: HeatmapData): string;
  };
};

/**
 * Starts Chromium on the built observer page and loads the model.
 * @param files absolute paths of the images to observe (served to the page under fixed URLs)
 */
export async function openObserverSession(
  files: readonly string[],
  opts: { backend: ObserverBackend; minConfidence: number },
): Promise<ObserverSession> {
  const faceApiDir = packageDir('@vladmandic/face-api');
  const wasmDir = join(packageDir('@tensorflow/tfjs-backend-wasm'), 'dist');
  const extra = new Map<string, string>();
  for (const f of readdirSync(join(faceApiDir, 'model')))
    extra.set(`/__observer/model/${f}`, join(faceApiDir, 'model', f));
  for (const f of readdirSync(wasmDir).filter((f) => f.endsWith('.wasm')))
    extra.set(`/__observer/wasm/${f}`, join(wasmDir, f));
  const imageUrl = (k: number) => `/__observer/images/${k}${extname(files[k]!).toLowerCase()}`;
  files.forEach((f, k) => extra.set(imageUrl(k), f));
  const session = await openDistPage('observe.html', { extra });
  const { page, url: base } = session;
  try {
    const setup: ObserverSetup = {
      backend: opts.backend,
      modelUrl: `${base}/__observer/model/`,
      wasmUrl: `${base}/__observer/wasm/`,
      minConfidence: opts.minConfidence,
    };
    const info = await page.evaluate((s) => (window as unknown as PageApi).emofaceObserve.setup(s), setup);
    const faceApi = JSON.parse(readFileSync(join(faceApiDir, 'package.json'), 'utf8')) as { version: string };
    const check = () => session.check('observer');
    return {
      model: {
        name: 'face-api FaceExpressionNet (@vladmandic/face-api)',
        version: faceApi.version,
        detector: `SSD MobileNet v1 (min confidence ${opts.minConfidence}) + 68-point landmarks`,
        backend: info.backend,
        tfjs: info.tfjs,
        chromium: session.browserVersion,
      },
      async observe(k) {
        const url = `${base}${imageUrl(k)}`;
        const r = await page.evaluate((u) => (window as unknown as PageApi).emofaceObserve.observe(u), url);
        check();
        return r;
      },
      async heatmap(data) {
        const url = await page.evaluate(
          (d) => (window as unknown as PageApi).emofaceObserve.heatmap(d),
          data,
        );
        check();
        return dataUrlBytes(url);
      },
      close: () => session.close(),
    };
  } catch (err) {
    await session.close();
    throw err;
  }
}
