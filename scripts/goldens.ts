/**
 * Stimuli of the render tests and their golden images: written by scripts/refresh-goldens.ts
 * (`npm run render:goldens`), compared by tests/e2e/render.test.ts.
 */
import { EXPRESSION_IDS } from '../src/engine/index.js';
import { defaultJob, type StimulusJob } from '../src/cli/render-args.js';

/** Where the golden PNGs are, `<name>.png` each: tests/e2e/goldens/. */
export const GOLDEN_DIR = new URL('../tests/e2e/goldens/', import.meta.url).pathname;

/**
 * Neutral and the ten expressions on the male head, 256 px, 1 m frontal, no idle motion, in the default
 * (studio) light; and neutral and joy in the flat light (`male-<id>-flat`, the look before the light
 * presets, kept so that flat stays comparable with earlier stimuli).
 */
export const GOLDENS: { name: string; job: StimulusJob }[] = [
  ...[null, ...EXPRESSION_IDS].map((expression) => ({
    name: `male-${expression ?? 'neutral'}`,
    job: { ...defaultJob(), size: 256, idle: false, expression },
  })),
  ...[null, 'joy'].map((expression) => ({
    name: `male-${expression ?? 'neutral'}-flat`,
    job: { ...defaultJob(), size: 256, idle: false, expression, light: 'flat' as const },
  })),
];
