import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { defaultJob, type StimulusJob } from '../../src/cli/render-args.js';
import { resolveHeadFile } from '../../src/cli/render-batch.js';
import { openRenderSession, type RenderSession } from '../../src/cli/render.js';
import { GOLDENS, GOLDEN_DIR } from '../../scripts/goldens.js';
import { meanDiff } from './pixels.js';

let session: RenderSession;
const male = resolveHeadFile('male');
const female = resolveHeadFile('female');
beforeAll(async () => {
  session = await openRenderSession([male, female]);
}, 180_000);
afterAll(async () => session?.close());

const decode = (b: Buffer) => PNG.sync.read(b);
const still = (over: Partial<StimulusJob>) =>
  session.render({ ...defaultJob(), size: 256, idle: false, ...over }, male);

/** Rows and columns that differ from the background colour. */
function bbox(img: PNG, bg = [0x80, 0x80, 0x80]) {
  let x0 = img.width,
    x1 = -1,
    y0 = img.height,
    y1 = -1;
  for (let y = 0; y < img.height; y++)
    for (let x = 0; x < img.width; x++) {
      const i = 4 * (y * img.width + x);
      if (
        Math.abs(img.data[i]! - bg[0]!) +
          Math.abs(img.data[i + 1]! - bg[1]!) +
          Math.abs(img.data[i + 2]! - bg[2]!) >
        12
      ) {
        x0 = Math.min(x0, x);
        x1 = Math.max(x1, x);
        y0 = Math.min(y0, y);
        y1 = Math.max(y1, y);
      }
    }
  return { x0, x1, y0, y1, height: y1 - y0 + 1, width: x1 - x0 + 1 };
}

/**
 * Silhouette asymmetry: the fraction of face pixels whose mirror image about the silhouette's vertical
 * centre line is background (≈ 0 for a frontal face; large for a profile, where nose, lips and chin stick
 * out on one side only).
 */
function asymmetry(img: PNG): number {
  const fg = (x: number, y: number) => {
    const i = 4 * (y * img.width + x);
    return (
      Math.abs(img.data[i]! - 0x80) + Math.abs(img.data[i + 1]! - 0x80) + Math.abs(img.data[i + 2]! - 0x80) >
      12
    );
  };
  const b = bbox(img);
  const c = (b.x0 + b.x1) / 2;
  let n = 0;
  let off = 0;
  for (let y = 0; y < img.height; y++)
    for (let x = 0; x < img.width; x++) {
      if (!fg(x, y)) continue;
      n++;
      const m = Math.round(2 * c - x);
      if (m < 0 || m >= img.width || !fg(m, y)) off++;
    }
  return off / n;
}

// Face regions in the 256 px frontal image of the male head at 1 m (fractions of the image).
const BROWS = { x0: 0.36, y0: 0.33, x1: 0.64, y1: 0.4 };
const MOUTH = { x0: 0.4, y0: 0.53, x1: 0.6, y1: 0.66 };

describe('render: golden images (regenerate with npm run render:goldens)', () => {
  for (const g of GOLDENS) {
    it(`${g.name} matches its golden within tolerance`, async () => {
      const got = decode(await session.render(g.job, male));
      const want = decode(readFileSync(join(GOLDEN_DIR, `${g.name}.png`)));
      expect([got.width, got.height]).toEqual([want.width, want.height]);
      let off = 0;
      for (let i = 0; i < got.data.length; i += 4) {
        const d = Math.max(
          Math.abs(got.data[i]! - want.data[i]!),
          Math.abs(got.data[i + 1]! - want.data[i + 1]!),
          Math.abs(got.data[i + 2]! - want.data[i + 2]!),
        );
        if (d > 8) off++;
      }
      expect(off / (got.width * got.height)).toBeLessThan(0.005);
    });
  }
});

describe('render: semantics', () => {
  it('is deterministic: the same arguments give pixel-identical images (idle on, seeded)', async () => {
    const job = { expression: 'evil', idle: true, seed: 3, time: 0.5 } as const;
    const a = await still(job);
    const b = await still(job);
    expect(Buffer.compare(decode(a).data, decode(b).data)).toBe(0);
    const c = await still({ ...job, seed: 4, time: 2.7 });
    expect(meanDiff(decode(a), decode(c))).toBeGreaterThan(0);
  });

  it('each expression moves its own regions: joy the mouth, surprise brows and jaw, angry the brows', async () => {
    const neutral = decode(await still({ expression: null }));
    const m = async (expression: string) => {
      const img = decode(await still({ expression }));
      return { brows: meanDiff(neutral, img, BROWS), mouth: meanDiff(neutral, img, MOUTH) };
    };
    const joy = await m('joy');
    const surprised = await m('surprised');
    const angry = await m('angry');
    const sad = await m('sad');
    expect(joy.mouth).toBeGreaterThan(5);
    expect(joy.mouth).toBeGreaterThan(10 * joy.brows);
    expect(surprised.brows).toBeGreaterThan(3);
    expect(surprised.mouth).toBeGreaterThan(5);
    expect(angry.brows).toBeGreaterThan(3);
    expect(angry.brows).toBeGreaterThan(joy.brows * 10);
    expect(sad.brows).toBeGreaterThan(1);
    expect(sad.mouth).toBeGreaterThan(1);
  });

  it('at 3 m the face spans about a third of the pixel height it spans at 1 m', async () => {
    const near = bbox(decode(await still({ size: 384 })));
    const far = bbox(decode(await still({ size: 384, distance: 3 })));
    const ratio = far.height / near.height;
    expect(ratio).toBeGreaterThan(0.28);
    expect(ratio).toBeLessThan(0.39);
  });

  it('the lateral view shows a profile: strongly asymmetric, where the frontal view is nearly symmetric', async () => {
    const frontal = decode(await still({}));
    const lateral = decode(await still({ view: 'lateral', yaw: 90 }));
    expect(asymmetry(frontal)).toBeLessThan(0.02);
    expect(asymmetry(lateral)).toBeGreaterThan(0.08);
  });

  it('encodes a sequence as a VP8 WebM (WebCodecs)', async () => {
    await session.webmStart(128, 30);
    for (let k = 0; k < 12; k++) {
      await session.render({ ...defaultJob(), size: 128, expression: 'joy', time: k / 30 }, male);
      await session.webmFrame();
    }
    const webm = await session.webmFinish();
    expect(webm.subarray(0, 4).toString('hex')).toBe('1a45dfa3'); // EBML
    expect(webm.subarray(0, 64).includes(Buffer.from('webm'))).toBe(true);
    expect(webm.subarray(0, 400).includes(Buffer.from('V_VP8'))).toBe(true);
    expect(webm.length).toBeGreaterThan(2000);
  });

  it('the female head renders and differs from the male head', async () => {
    const m = decode(await still({}));
    const f = decode(await session.render({ ...defaultJob(), size: 256, idle: false }, female));
    expect(meanDiff(m, f)).toBeGreaterThan(2);
  });
});

/** Luminance (Rec. 709, 0–255) of the face pixels (those that differ from the grey background). */
function faceLuminance(img: PNG): { mean: number; p99: number } {
  const l: number[] = [];
  for (let i = 0; i < img.data.length; i += 4) {
    const [r, g, b] = [img.data[i]!, img.data[i + 1]!, img.data[i + 2]!];
    if (Math.abs(r - 0x80) + Math.abs(g - 0x80) + Math.abs(b - 0x80) <= 12) continue;
    l.push(0.2126 * r + 0.7152 * g + 0.0722 * b);
  }
  l.sort((a, b) => a - b);
  return { mean: l.reduce((a, b) => a + b, 0) / l.length, p99: l[Math.floor(0.99 * (l.length - 1))]! };
}

describe('render: light presets', () => {
  it('--light flat reproduces the look from before the presets (its golden, pixel for pixel)', () => {
    const out = join(mkdtempSync(join(tmpdir(), 'emoface-light-')), 'flat.png');
    const root = new URL('../..', import.meta.url).pathname;
    const r = spawnSync(
      process.execPath,
      ['--import', 'tsx', 'src/cli/render.ts', '--light', 'flat', '--no-idle', '--size', '256', '--out', out],
      { cwd: root, encoding: 'utf8' },
    );
    expect(r.status, r.stderr).toBe(0);
    const got = decode(readFileSync(out));
    const want = decode(readFileSync(join(GOLDEN_DIR, 'male-neutral-flat.png')));
    expect(Buffer.compare(got.data, want.data)).toBe(0);
  });

  it('studio (the default) differs from flat, with natural skin: nothing blown out, mean luminance in a portrait band', async () => {
    for (const head of [male, female]) {
      for (const expression of [null, 'joy']) {
        const job = { ...defaultJob(), size: 256, idle: false, expression };
        const studio = decode(await session.render(job, head));
        const flat = decode(await session.render({ ...job, light: 'flat' }, head));
        expect(meanDiff(studio, flat)).toBeGreaterThan(2);
        const l = faceLuminance(studio);
        expect(l.p99).toBeLessThan(250);
        expect(l.mean).toBeGreaterThan(90);
        expect(l.mean).toBeLessThan(175);
      }
    }
  });
});
