/**
 * The page of the stimulus-timing benchmark (bench/timing.html): plays expressions in the study's own
 * trial component (createStimulusPlayer) and records, for every drawn frame of every show, the rAF
 * timestamp and the intensity actually applied to the head (the field handed to the head, projected on
 * the expression's intensity-1 field). Driven from Node through `window.emofaceBench`.
 */
import { blend, createField, type FeatureField } from '../src/engine/index.js';
import { loadHead } from '../src/render/index.js';
import { createStimulusPlayer } from '../src/study/player.js';
import { headUrl } from '../src/study/head-sample.js';
import { DEFAULT_PROTOCOL } from '../src/study/protocol.js';
import type { ShowRecord } from '../src/study/session.js';

/** One drawn frame of a show. */
export interface BenchFrame {
  readonly ts: number;
  readonly phase: string;
  /** Applied intensity (gain × envelope), from the field. */
  readonly k: number;
}

/** One show: its frames and the record the player returned. */
export interface BenchShow {
  readonly expression: string;
  readonly frames: BenchFrame[];
  readonly record: ShowRecord;
}

const protocol = DEFAULT_PROTOCOL;
const condition = protocol.conditions[0]!;
const canvas = document.querySelector('canvas')!;
let frames: BenchFrame[] = [];
let unit: FeatureField = createField();
let unitNorm = 1;
let framesToWait = 0;
let wake: (() => void) | null = null;

const player = createStimulusPlayer(canvas, {
  idle: protocol.idle,
  seed: 1,
  onFrame(ts, field, phase) {
    if (phase !== null) {
      let dot = 0;
      for (let i = 0; i < field.length; i++) dot += field[i]! * unit[i]!;
      frames.push({ ts, phase, k: dot / unitNorm });
    }
    if (framesToWait > 0 && --framesToWait === 0) wake?.();
  },
});

/** Resolves after `n` drawn frames of the player's loop. */
const waitFrames = (n: number) =>
  new Promise<void>((resolve) => {
    framesToWait = n;
    wake = resolve;
  });

async function run(expressions: readonly string[], reps: number): Promise<BenchShow[]> {
  const head = await loadHead(new URL(headUrl(protocol, condition.head), location.origin + '/').href);
  const shows: BenchShow[] = [];
  for (let r = 0; r < reps; r++) {
    for (const expression of expressions) {
      // As the study does per trial: a new trial on the player, then the automatic show.
      player.setTrial({
        head,
        distance: condition.distance,
        view: condition.view,
        expression,
        intensity: protocol.gains[condition.gain]!,
        timing: protocol.timing,
      });
      unit = blend({ [expression]: 1 });
      unitNorm = unit.reduce((s, x) => s + x * x, 0);
      await waitFrames(3);
      frames = [];
      const record = await player.play('auto');
      shows.push({ expression, frames, record });
    }
  }
  return shows;
}

function gpu(): string {
  const gl = player.renderer.renderer.getContext();
  const dbg = gl.getExtension('WEBGL_debug_renderer_info');
  return String(dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
}

Object.assign(window, {
  emofaceBench: {
    run,
    gpu,
    protocol: {
      expressions: protocol.expressions,
      timing: protocol.timing,
      gain: protocol.gains[condition.gain],
    },
  },
});
document.body.dataset.ready = 'true';
