/**
 * The page half of `npm run render` (render.html): renders stimuli on request of the Node half, with a fixed
 * clock and seeded idle motion, and returns PNG data URLs. No requestAnimationFrame, no wall clock.
 */
import { IDLE_REST, PAPER_TIMING, addScaled, blend, createField, createIdle } from '../engine/index.js';
import {
  applyFeatureDisplacements,
  applyIdle,
  createFaceRenderer,
  loadHead,
  resetHead,
  type HeadRig,
} from '../render/index.js';
import { stimulusField } from '../study/stimulus.js';
import { ArrayBufferTarget, Muxer } from 'webm-muxer';
import type { StimulusJob } from './render-args.js';
import { wrapLabel } from './sheet-label.js';

/** A job as sent to the page: the head as a URL. */
export type PageJob = Omit<StimulusJob, 'head'> & { headUrl: string };

const canvas = document.createElement('canvas');
canvas.width = canvas.height = 512;
document.body.append(canvas);
const face = createFaceRenderer(canvas, { preserveDrawingBuffer: true, pixelRatio: 1 });
const heads = new Map<string, Promise<HeadRig>>();
const field = createField();
const mood = createField();
const DEG = Math.PI / 180;

async function render(job: PageJob): Promise<string> {
  const key = `${job.deformation} ${job.headUrl}`;
  let p = heads.get(key);
  if (!p) {
    p = loadHead(job.headUrl, { deformation: job.deformation });
    heads.set(key, p);
  }
  const head = await p;
  if (canvas.width !== job.size) {
    canvas.width = canvas.height = job.size;
  }
  face.setSize(job.size, job.size);
  face.setLight(job.light);
  face.setHead(head);
  face.setView({ distance: job.distance, yaw: job.yaw * DEG });
  (face.scene.background as { setHex(hex: number): void }).setHex(job.background);
  resetHead(head);
  if (job.expression)
    stimulusField(
      { expression: job.expression, intensity: job.intensity, timing: PAPER_TIMING },
      job.time,
      field,
    );
  else field.fill(0);
  if (job.mood) addScaled(field, blend({ [job.mood]: job.moodIntensity }, { mood: true, out: mood }), 1);
  applyFeatureDisplacements(head, field);
  applyIdle(head, job.idle ? createIdle({ seed: job.seed }).sample(job.time) : IDLE_REST);
  face.render();
  return canvas.toDataURL('image/png');
}

/**
 * Composes a labelled contact sheet from data URLs: `columns` cells of `cell` px, each label below
 * its image, wrapped to the cell's width (every label gets as many lines as the longest needs).
 */
async function sheet(
  items: { label: string; url: string }[],
  columns: number,
  cell: number,
): Promise<string> {
  const rows = Math.ceil(items.length / columns);
  const lineH = Math.max(14, Math.round(cell / 14));
  const font = `${Math.round(lineH * 0.75)}px sans-serif`;
  const measure = document.createElement('canvas').getContext('2d')!;
  measure.font = font;
  const lines = items.map((item) =>
    wrapLabel(item.label, Math.max(1, cell - 6), (t) => measure.measureText(t).width),
  );
  const labelH = lineH * Math.max(1, ...lines.map((l) => l.length));
  const c = document.createElement('canvas');
  c.width = columns * cell;
  c.height = rows * (cell + labelH);
  const ctx = c.getContext('2d')!;
  ctx.fillStyle = '#ffffff';
  ctx.fillRect(0, 0, c.width, c.height);
  ctx.font = font;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  for (const [i, item] of items.entries()) {
    const img = new Image();
    img.src = item.url;
    await img.decode();
    const x = (i % columns) * cell;
    const y = Math.floor(i / columns) * (cell + labelH);
    ctx.drawImage(img, x, y, cell, cell);
    ctx.fillStyle = '#1b1b1b';
    for (const [k, line] of lines[i]!.entries())
      ctx.fillText(line, x + cell / 2, y + cell + (k + 0.5) * lineH);
  }
  return c.toDataURL('image/png');
}

let video: {
  muxer: Muxer<ArrayBufferTarget>;
  encoder: VideoEncoder;
  fps: number;
  frames: number;
  error: Error | null;
} | null = null;

/** Starts a VP8 WebM of the following frames (WebCodecs, software encoder). */
async function webmStart(size: number, fps: number): Promise<void> {
  if (typeof VideoEncoder === 'undefined') throw new Error('this Chromium has no WebCodecs VideoEncoder');
  const config: VideoEncoderConfig = {
    codec: 'vp8',
    width: size,
    height: size,
    bitrate: 4_000_000,
    framerate: fps,
  };
  const support = await VideoEncoder.isConfigSupported(config);
  if (!support.supported) throw new Error('this Chromium cannot encode VP8');
  const muxer = new Muxer({
    target: new ArrayBufferTarget(),
    video: { codec: 'V_VP8', width: size, height: size, frameRate: fps },
  });
  const state = {
    muxer,
    fps,
    frames: 0,
    error: null as Error | null,
    encoder: null as unknown as VideoEncoder,
  };
  state.encoder = new VideoEncoder({
    output: (chunk, meta) => muxer.addVideoChunk(chunk, meta),
    error: (e) => (state.error = e),
  });
  state.encoder.configure(config);
  video = state;
}

/** Encodes the canvas as the next frame, at timestamp frame / fps. */
function webmFrame(): void {
  if (!video) throw new Error('webmFrame() before webmStart()');
  const frame = new VideoFrame(canvas, {
    timestamp: Math.round((video.frames * 1e6) / video.fps),
    duration: Math.round(1e6 / video.fps),
  });
  video.encoder.encode(frame, { keyFrame: video.frames % 30 === 0 });
  frame.close();
  video.frames++;
}

/** Finishes the WebM and returns it as a data URL. */
async function webmFinish(): Promise<string> {
  if (!video) throw new Error('webmFinish() before webmStart()');
  const v = video;
  video = null;
  await v.encoder.flush();
  if (v.error) throw v.error;
  v.muxer.finalize();
  const blob = new Blob([v.muxer.target.buffer], { type: 'video/webm' });
  return new Promise((ok, fail) => {
    const r = new FileReader();
    r.onload = () => ok(String(r.result));
    r.onerror = () => fail(r.error);
    r.readAsDataURL(blob);
  });
}

/** The GL renderer string, for the manifest. */
function gpu(): string {
  const gl = face.renderer.getContext();
  const ext = gl.getExtension('WEBGL_debug_renderer_info');
  return String(ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
}

Object.assign(window, { emofaceRender: { render, sheet, gpu, webmStart, webmFrame, webmFinish } });
document.body.dataset.ready = 'true';
