/**
 * The stimulus player of a trial: a requestAnimationFrame loop that idles the face in neutral and plays
 * the expression from rAF timestamps (never frame counts), recording every frame of every show.
 */
import { createField, createIdle, type FeatureField, type Idle } from '../engine/index.js';
import {
  applyFeatureDisplacements,
  applyIdle,
  createFaceRenderer,
  resetHead,
  type FaceRenderer,
  type HeadRig,
  type LightPresetName,
} from '../render/index.js';
import { stimulusField, type StimulusSpec } from './stimulus.js';
import { measureShow, phaseAt, type FrameSample } from './timing.js';
import type { ShowRecord } from './session.js';

/** Options of {@link createStimulusPlayer}. */
export interface StimulusPlayerOptions {
  /** Idle blinks, gaze and head motion. Default true. */
  readonly idle?: boolean;
  /** Seed of the idle motion. */
  readonly seed?: number;
  /** Light preset (the protocol's `light`). Default 'studio'. */
  readonly light?: LightPresetName;
  /** Wall clock for `startedAt` (ms since the epoch). Default Date.now. */
  readonly wallClock?: () => number;
  /** requestAnimationFrame; default the window's. */
  readonly raf?: (cb: (ts: number) => void) => number;
  readonly cancelRaf?: (id: number) => void;
  /**
   * Called on every drawn frame of a trial, just before rendering, with the rAF timestamp (ms), the field
   * applied to the head (do not keep or modify it) and the show's phase (null when no show is running).
   * For instrumentation (the timing benchmark); it does not change what is shown.
   */
  readonly onFrame?: (ts: number, field: Readonly<FeatureField>, phase: FrameSample['phase'] | null) => void;
}

/** What to show: head, view and stimulus. */
export interface PlayerTrial extends StimulusSpec {
  readonly head: HeadRig;
  readonly distance: number;
  readonly view: 'frontal' | 'lateral';
}

/** A running stimulus player bound to a canvas. */
export interface StimulusPlayer {
  readonly renderer: FaceRenderer;
  /** Shows a trial's head and view in neutral. */
  setTrial(trial: PlayerTrial): void;
  /**
   * Plays the expression once, starting at the next frame. Resolves with the show's record when it ends.
   * A new `play()` during a show interrupts it (its record says `interrupted: true`).
   */
  play(trigger: 'auto' | 'replay'): Promise<ShowRecord>;
  /** Interrupts the running show, if any (its record says `interrupted: true`); the face returns to neutral. */
  stop(): void;
  /** True while a show is running. */
  readonly playing: boolean;
  /** Stops the loop and frees the renderer. */
  dispose(): void;
}

interface ActiveShow {
  start: number | null;
  startedAt: string;
  trigger: 'auto' | 'replay';
  frames: FrameSample[];
  resolve: (r: ShowRecord) => void;
}

/** Creates the player on a canvas and starts its rAF loop. */
export function createStimulusPlayer(
  canvas: HTMLCanvasElement,
  options: StimulusPlayerOptions = {},
): StimulusPlayer {
  const raf = options.raf ?? ((cb) => requestAnimationFrame(cb));
  const cancelRaf = options.cancelRaf ?? ((id) => cancelAnimationFrame(id));
  const wall = options.wallClock ?? (() => Date.now());
  const renderer = createFaceRenderer(canvas, {
    preserveDrawingBuffer: false,
    ...(options.light ? { light: options.light } : {}),
  });
  const field = createField();
  const idle: Idle | null = options.idle === false ? null : createIdle({ seed: options.seed ?? 1 });
  let trial: PlayerTrial | null = null;
  let show: ActiveShow | null = null;
  let loopStart: number | null = null;
  let handle = 0;
  let disposed = false;

  const finish = (s: ActiveShow, interrupted: boolean) => {
    const m = measureShow(s.frames, trial!.timing);
    s.resolve({
      startedAt: s.startedAt,
      ...(s.start !== null ? { startMs: s.start } : {}),
      trigger: s.trigger,
      ...m,
      ...(interrupted ? { interrupted: true, timingOk: false } : {}),
    });
  };

  const frame = (ts: number) => {
    if (disposed) return;
    handle = raf(frame);
    if (!trial) return;
    loopStart ??= ts;
    const head = trial.head;
    let phase: FrameSample['phase'] | null = null;
    if (show) {
      show.start ??= ts;
      const elapsed = (ts - show.start) / 1000;
      phase = phaseAt(elapsed, trial.timing);
      show.frames.push({ ts, phase });
      stimulusField(trial, elapsed, field);
      if (phase === 'done') {
        const s = show;
        show = null;
        finish(s, false);
      }
    } else field.fill(0);
    applyFeatureDisplacements(head, field);
    if (idle) applyIdle(head, idle.sample((ts - loopStart) / 1000));
    options.onFrame?.(ts, field, phase);
    if (canvas.isConnected) renderer.render(); // a canvas out of the page (between jsPsych trials) is not drawn
  };
  handle = raf(frame);

  const resize = () => {
    const r = canvas.getBoundingClientRect();
    renderer.setSize(Math.max(1, Math.round(r.width)), Math.max(1, Math.round(r.height)));
  };
  const observer = typeof ResizeObserver !== 'undefined' ? new ResizeObserver(resize) : null;
  observer?.observe(canvas);

  return {
    renderer,
    get playing() {
      return show !== null;
    },
    stop() {
      if (show) {
        const s = show;
        show = null;
        finish(s, true);
      }
    },
    setTrial(next) {
      this.stop();
      trial = next;
      resetHead(next.head);
      renderer.setHead(next.head);
      renderer.setView({ distance: next.distance, view: next.view });
      resize();
    },
    play(trigger) {
      if (!trial) return Promise.reject(new Error('play() before setTrial()'));
      this.stop();
      return new Promise<ShowRecord>((resolve) => {
        show = { start: null, startedAt: new Date(wall()).toISOString(), trigger, frames: [], resolve };
      });
    },
    dispose() {
      disposed = true;
      cancelRaf(handle);
      observer?.disconnect();
      renderer.dispose();
    },
  };
}
