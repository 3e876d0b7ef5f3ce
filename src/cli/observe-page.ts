/**
 * The page half of `npm run observe` (observe.html): runs the face-api expression network (SSD MobileNet v1
 * face detector, 68-point landmarks, expression net; weights served from the @vladmandic/face-api package)
 * on images the Node half serves, on a chosen tfjs backend, and draws the confusion heat-map.
 */
import * as faceapi from '@vladmandic/face-api';
import { drawHeatmap } from './observe-heatmap.js';
import type { ObserverLabel } from './observe-labels.js';

/** How the Node half sets the observer up. */
export interface ObserverSetup {
  readonly backend: 'wasm' | 'cpu' | 'webgl';
  /** URL of the face-api model folder (ending in /). */
  readonly modelUrl: string;
  /** URL of the folder holding tfjs-backend-wasm's .wasm files (ending in /). */
  readonly wasmUrl: string;
  /** Minimum face detection score, 0–1. */
  readonly minConfidence: number;
}

/** What the page reports once set up. */
export interface ObserverInfo {
  readonly backend: string;
  readonly faceApi: string;
  readonly tfjs: string;
}

/** The result for one image. */
export type PageResult =
  | {
      readonly kind: 'face';
      readonly probabilities: Record<ObserverLabel, number>;
      /** Detection score, 0–1. */
      readonly score: number;
      /** Face box in pixels of the image. */
      readonly box: { x: number; y: number; width: number; height: number };
    }
  | { readonly kind: 'no-face'; readonly width: number; readonly height: number }
  | { readonly kind: 'not-image' };

/** The parts of the tfjs that face-api bundles (and exports as `tf`) that its type declarations leave out. */
interface BundledTf {
  setWasmPaths(prefix: string): void;
  setBackend(name: string): Promise<boolean>;
  ready(): Promise<void>;
  getBackend(): string;
  version: { tfjs: string };
}
const tf = faceapi.tf as unknown as BundledTf;

let options: faceapi.SsdMobilenetv1Options | null = null;

async function setup(s: ObserverSetup): Promise<ObserverInfo> {
  tf.setWasmPaths(s.wasmUrl);
  if (!(await tf.setBackend(s.backend))) throw new Error(`tfjs backend ${s.backend} failed to start`);
  await tf.ready();
  await Promise.all([
    faceapi.nets.ssdMobilenetv1.loadFromUri(s.modelUrl),
    faceapi.nets.faceLandmark68Net.loadFromUri(s.modelUrl),
    faceapi.nets.faceExpressionNet.loadFromUri(s.modelUrl),
  ]);
  options = new faceapi.SsdMobilenetv1Options({ minConfidence: s.minConfidence, maxResults: 1 });
  return { backend: tf.getBackend(), faceApi: faceapi.version, tfjs: tf.version.tfjs };
}

async function observe(url: string): Promise<PageResult> {
  if (!options) throw new Error('observe() before setup()');
  const img = new Image();
  img.src = url;
  try {
    await img.decode();
  } catch {
    return { kind: 'not-image' };
  }
  const r = await faceapi.detectSingleFace(img, options).withFaceLandmarks().withFaceExpressions();
  if (!r) return { kind: 'no-face', width: img.naturalWidth, height: img.naturalHeight };
  const e = r.expressions;
  const { x, y, width, height } = r.detection.box;
  return {
    kind: 'face',
    probabilities: {
      neutral: e.neutral,
      happy: e.happy,
      sad: e.sad,
      angry: e.angry,
      fearful: e.fearful,
      disgusted: e.disgusted,
      surprised: e.surprised,
    },
    score: r.detection.score,
    box: { x, y, width, height },
  };
}

Object.assign(window, { emofaceObserve: { setup, observe, heatmap: drawHeatmap } });
document.body.dataset.ready = 'true';
