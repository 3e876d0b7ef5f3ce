/**
 * The CC0 ARKit avatar (public/avatars/mh-arkit.glb) through the render command in real Chromium: the
 * fitted map moves its face, the meshopt twin renders identically, the same file with no map in it
 * (solved at load) renders as with its embedded map, the camera presets frame its face as they frame
 * the bundled heads, and bad files get one line naming what is missing.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { defaultJob, type StimulusJob } from '../../src/cli/render-args.js';
import { resolveHeadFile } from '../../src/cli/render-batch.js';
import { openRenderSession, type RenderSession } from '../../src/cli/render.js';
import { strippedFixture } from '../../bench/avatar.js';
import { noFaceGlb } from './no-face-glb.js';
import { meanDiff } from './pixels.js';

const avatar = 'public/avatars/mh-arkit.glb';
const meshopt = 'public/avatars/mh-arkit.meshopt.glb';
const draco = 'public/avatars/mh-arkit.draco.glb';
const ktx2 = 'public/avatars/mh-arkit.ktx2.glb';
const vrm1 = 'public/avatars/mh-arkit.vrm';
const vrm0 = 'public/avatars/mh-arkit-vrm0.vrm';
const male = resolveHeadFile('male');
const dir = mkdtempSync(join(tmpdir(), 'emoface-avatar-'));
/** The fixture with its embedded map stripped: the map is solved at load. */
const nomap = join(dir, 'mh-arkit.nomap.glb');

let session: RenderSession;
beforeAll(async () => {
  writeFileSync(nomap, await strippedFixture());
  session = await openRenderSession([avatar, meshopt, ktx2, draco, vrm1, vrm0, male, nomap]);
}, 180_000);
afterAll(async () => session?.close());

const decode = (b: Buffer) => PNG.sync.read(b);
const shot = async (file: string, over: Partial<StimulusJob> = {}) =>
  decode(await session.render({ ...defaultJob(), size: 256, idle: false, ...over }, file));

/** First row (from the top) that is not background: the top of the head. */
function topRow(img: PNG): number {
  for (let y = 0; y < img.height; y++)
    for (let x = 0; x < img.width; x++) {
      const i = 4 * (y * img.width + x);
      if (
        Math.abs(img.data[i]! - 0x80) +
          Math.abs(img.data[i + 1]! - 0x80) +
          Math.abs(img.data[i + 2]! - 0x80) >
        12
      )
        return y;
    }
  return img.height;
}

const MOUTH = { x0: 0.3, y0: 0.5, x1: 0.7, y1: 0.75 };
const BROWS = { x0: 0.25, y0: 0.25, x1: 0.75, y1: 0.42 };

describe('an ARKit avatar in the render command', () => {
  it(
    'moves its face by the fitted map: joy changes the mouth, angry the brows',
    { timeout: 120_000 },
    async () => {
      const neutral = await shot(avatar, { expression: null });
      const joy = await shot(avatar, { expression: 'joy', intensity: 2.4 });
      const angry = await shot(avatar, { expression: 'angry', intensity: 2.4 });
      expect(meanDiff(neutral, joy, MOUTH)).toBeGreaterThan(3);
      expect(meanDiff(neutral, angry, BROWS)).toBeGreaterThan(1);
      // Outside the face (the shoulders at the bottom corners) nothing moves.
      expect(meanDiff(neutral, joy, { x0: 0, y0: 0.9, x1: 0.15, y1: 1 })).toBeLessThan(0.5);
    },
  );

  it('renders the meshopt, Draco, VRM 1.0 and VRM 0.x twins identically', { timeout: 120_000 }, async () => {
    const job = { expression: 'surprised', intensity: 1.2, seed: 3 };
    const a = await shot(avatar, job);
    // Draco and VRM carry the same JPEG skin map (measured 0.01); the meshopt twin's is WebP (0.25).
    for (const f of [meshopt, draco, vrm1, vrm0])
      expect(meanDiff(a, await shot(f, job)), f).toBeLessThan(0.5);
    // The KTX2 twin's skin map is Basis Universal ETC1S, transcoded in the page (measured 0.42); a
    // missing map would render the skin white (the material's factor).
    expect(meanDiff(a, await shot(ktx2, job)), ktx2).toBeLessThan(0.8);
    // With idle on (blink, gaze, head motion through the Neck/Head bones) VRM 0.x turned to face +z
    // moves as the glb does.
    const idle = { ...job, idle: true, time: 2.3 };
    expect(meanDiff(await shot(avatar, idle), await shot(vrm0, idle))).toBeLessThan(0.5);
    expect(meanDiff(await shot(avatar, idle), a)).toBeGreaterThan(0.5);
  });

  it(
    'without a map in the file, solves it at load and renders as with the embedded map',
    { timeout: 120_000 },
    async () => {
      for (const job of [
        { expression: 'joy', intensity: 2.4 },
        { expression: 'angry', intensity: 1.2 },
        { expression: 'evil', intensity: 2.4 },
      ]) {
        const embedded = await shot(avatar, job);
        const solved = await shot(nomap, job);
        expect(meanDiff(embedded, solved), job.expression).toBeLessThan(0.05);
        expect(meanDiff(embedded, solved, MOUTH), job.expression).toBeLessThan(0.2);
      }
      // And it is the expression, not the neutral face: joy moves the mouth of the solved file too.
      expect(
        meanDiff(
          await shot(nomap, { expression: null }),
          await shot(nomap, { expression: 'joy', intensity: 2.4 }),
          MOUTH,
        ),
      ).toBeGreaterThan(3);
    },
  );

  it(
    'frames the face as for the bundled heads: eyes at the same height, 3 m smaller than 1 m',
    { timeout: 120_000 },
    async () => {
      const a1 = await shot(avatar, { expression: null });
      const m1 = await shot(male, { expression: null });
      // Same camera target relative to the eyes, similar-sized heads: the tops of the heads within 4 % of the image.
      expect(Math.abs(topRow(a1) - topRow(m1)) / 256).toBeLessThan(0.04);
      const a3 = await shot(avatar, { expression: null, distance: 3 });
      expect(topRow(a3)).toBeGreaterThan(topRow(a1) + 40);
      const lateral = await shot(avatar, { expression: null, yaw: 90, view: 'lateral' });
      expect(meanDiff(a1, lateral)).toBeGreaterThan(5);
    },
  );
});

describe('bad avatar files', () => {
  const run = (head: string) =>
    spawnSync('npx', ['tsx', 'src/cli/render.ts', '--head', head, '--out', join(dir, 'x.png')], {
      encoding: 'utf8',
      timeout: 120_000,
    });

  it(
    'a file with no face: one line that says what is missing and names the rig editor',
    { timeout: 150_000 },
    async () => {
      const file = join(dir, 'box.glb');
      writeFileSync(file, await noFaceGlb());
      const r = run(file);
      expect(r.status).not.toBe(0);
      const lines = r.stderr
        .trim()
        .split('\n')
        .filter((l) => /neither/.test(l));
      expect(lines.length).toBe(1);
      expect(lines[0]).toMatch(/neither an emoface rig .* nor ARKit blendshapes .* rig editor/);
    },
  );
});
