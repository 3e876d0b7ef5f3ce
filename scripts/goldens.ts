/**
 * Stimuli of the render tests and their golden images: written by scripts/refresh-goldens.ts
 * (`npm run render:goldens`), compared by tests/e2e/render.test.ts.
 */
import { EXPRESSION_IDS } from '../src/engine/index.js';
import { defaultJob, type StimulusJob } from '../src/cli/render-args.js';

/** Where the golden PNGs are, `<name>.png` each: tests/e2e/goldens/. */
export const GOLDEN_DIR = new URL('../tests/e2e/goldens/', import.meta.url).pathname;

/** Neutral and the ten expressions on the male head, 256 px, 1 m frontal, no idle motion. */
export const GOLDENS: { name: string; job: StimulusJob }[] = [null, ...EXPRESSION_IDS].map((expression) => ({
  name: `male-${expression ?? 'neutral'}`,
  job: { ...defaultJob(), size: 256, idle: false, expression },
}));
