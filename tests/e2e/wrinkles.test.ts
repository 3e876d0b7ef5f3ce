/**
 * Expression wrinkles in real Chromium through the render command, on both bundled heads: each wrinkle
 * region's crop of a frontal 1 m render differs from the same head with flat wrinkle maps when, and only
 * when, the features that drive that region move.
 */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { defaultJob, type StimulusJob } from '../../src/cli/render-args.js';
import { resolveHeadFile } from '../../src/cli/render-batch.js';
import { openRenderSession, type RenderSession } from '../../src/cli/render.js';
import { writeFlatWrinkleHead } from './flat-wrinkles.js';
import { meanDiff, type Box } from './pixels.js';

const mirror = (b: Box): Box => ({ x0: 1 - b.x1, y0: b.y0, x1: 1 - b.x0, y1: b.y1 });

/**
 * Crops (fractions of a 512 px frontal 1 m render) of each region on the male head; "L" is the
 * character's left (image right).
 */
const LEFT = {
  eyeCreases: { x0: 0.6, y0: 0.39, x1: 0.65, y1: 0.45 },
  nasolabial: { x0: 0.54, y0: 0.52, x1: 0.6, y1: 0.62 },
};
const CROPS: Record<string, Box> = {
  forehead: { x0: 0.4, y0: 0.27, x1: 0.6, y1: 0.335 },
  glabella: { x0: 0.47, y0: 0.36, x1: 0.53, y1: 0.4 },
  noseRoot: { x0: 0.47, y0: 0.42, x1: 0.53, y1: 0.47 },
  eyeCreasesL: LEFT.eyeCreases,
  eyeCreasesR: mirror(LEFT.eyeCreases),
  nasolabialL: LEFT.nasolabial,
  nasolabialR: mirror(LEFT.nasolabial),
  chin: { x0: 0.47, y0: 0.61, x1: 0.53, y1: 0.67 },
};

/**
 * The crops per head. The female face is shorter: her forehead lines reach further down (to 0.36 of the
 * frame), so her glabella and nose-root crops sit a little lower and narrower, her nasolabial folds
 * curve further out around the mouth, and her chin is lower.
 */
const FEMALE_NASOLABIAL_L: Box = { x0: 0.57, y0: 0.5, x1: 0.61, y1: 0.58 };
const HEAD_CROPS: Record<'male' | 'female', Record<string, Box>> = {
  male: CROPS,
  female: {
    ...CROPS,
    glabella: { x0: 0.47, y0: 0.375, x1: 0.53, y1: 0.41 },
    noseRoot: { x0: 0.48, y0: 0.435, x1: 0.52, y1: 0.47 },
    nasolabialL: FEMALE_NASOLABIAL_L,
    nasolabialR: mirror(FEMALE_NASOLABIAL_L),
    chin: { x0: 0.47, y0: 0.625, x1: 0.53, y1: 0.675 },
  },
};

/**
 * Stimuli and the crops their features should crease (Table 1 at 2.4): surprise raises the brows;
 * anger lowers and draws them together; disgust raises the nostrils, draws the brows together and
 * raises the cheeks; joy raises cheeks and lip corners; the surprised MOOD raises the lower lip with
 * the jaw closed (chin) besides the brows. Anger and disgust at 1.2: above a gain of ≈ 1.23 Table 1
 * carries the exact inner-brow anchors past each other and the glabella's skin turns into the forced
 * fold between the brows (docs/heads.md), out of the glabella crop (its change falls to ≈ 0.13 at 2.4). Disgust's other creases are checked at
 * 2.4 (at 1.2 the female's crow's feet and nasolabial folds change by ≈ 0.13, under the threshold).
 */
const CASES: {
  name: string;
  job: Partial<StimulusJob>;
  active: readonly string[];
  /** Crops this case neither requires to change nor to stay (checked by another case). */
  skip?: readonly string[];
}[] = [
  { name: 'neutral', job: {}, active: [] },
  { name: 'surprised', job: { expression: 'surprised' }, active: ['forehead'] },
  { name: 'angry 1.2', job: { expression: 'angry', intensity: 1.2 }, active: ['glabella'] },
  {
    name: 'disgusted 1.2',
    job: { expression: 'disgusted', intensity: 1.2 },
    active: ['glabella'],
    skip: ['noseRoot', 'eyeCreasesL', 'eyeCreasesR', 'nasolabialL', 'nasolabialR'],
  },
  {
    name: 'disgusted 2.4',
    job: { expression: 'disgusted', intensity: 2.4 },
    active: ['noseRoot', 'eyeCreasesL', 'eyeCreasesR', 'nasolabialL', 'nasolabialR'],
    skip: ['glabella'],
  },
  {
    name: 'joy',
    job: { expression: 'joy' },
    active: ['eyeCreasesL', 'eyeCreasesR', 'nasolabialL', 'nasolabialR'],
  },
  { name: 'surprised mood', job: { mood: 'surprised', moodIntensity: 2.4 }, active: ['forehead', 'chin'] },
];

let session: RenderSession;
let dir: string;
const heads = { male: resolveHeadFile('male'), female: resolveHeadFile('female') };
const flat = { male: '', female: '' };
beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'emoface-wrinkles-'));
  for (const h of ['male', 'female'] as const) {
    flat[h] = join(dir, `${h}-flat-wrinkles.glb`);
    writeFlatWrinkleHead(heads[h], flat[h]);
  }
  session = await openRenderSession([heads.male, flat.male, heads.female, flat.female]);
}, 180_000);
afterAll(async () => {
  await session?.close();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

describe.each(['male', 'female'] as const)('expression wrinkles in the render command (%s)', (head) => {
  for (const c of CASES) {
    it(`${c.name}: creases ${c.active.join(', ') || 'nothing'}, and only there`, async () => {
      const job = { ...defaultJob(), size: 512, idle: false, ...c.job };
      const a = PNG.sync.read(await session.render(job, heads[head]));
      const b = PNG.sync.read(await session.render(job, flat[head]));
      for (const [region, box] of Object.entries(HEAD_CROPS[head])) {
        const d = meanDiff(a, b, box);
        if (c.skip?.includes(region)) continue;
        if (c.active.includes(region)) expect(d, `${region} should change`).toBeGreaterThan(0.15);
        else expect(d, `${region} should not change`).toBe(0);
      }
    }, 60_000);
  }
});
