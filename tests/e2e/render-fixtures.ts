/** Stimuli of the render tests and their golden images (tests/e2e/goldens/). */
import { EXPRESSION_IDS } from '../../src/engine/index.js';
import { defaultJob, type StimulusJob } from '../../src/cli/render-args.js';

export const GOLDEN_DIR = new URL('./goldens/', import.meta.url).pathname;

/** Neutral and the ten expressions on the male head, 256 px, 1 m frontal, no idle motion. */
export const GOLDENS: { name: string; job: StimulusJob }[] = [null, ...EXPRESSION_IDS].map((expression) => ({
  name: `male-${expression ?? 'neutral'}`,
  job: { ...defaultJob(), size: 256, idle: false, expression },
}));
