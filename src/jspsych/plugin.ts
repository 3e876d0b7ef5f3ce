/**
 * `emoface-trial`: the study runner's trial as a jsPsych 8 plugin. The same view (`trialView`), rating
 * panel (`createRatingPanel`), stimulus player (`createStimulusPlayer`) and interaction (`respond`) as
 * study.html, so the canvas is an image named "Stimulus", there is one radiogroup per label id plus
 * `naturalness` with radios `1`…`N`, number keys rate and move on, right-click replays and Space
 * finishes once every item is rated. The data fields are the study's trial record in jsPsych's
 * snake_case (`outcomeFields`).
 */
import { ParameterType, type JsPsych, type JsPsychPlugin, type TrialType } from 'jspsych';
import { defaultExpressions } from '../engine/index.js';
import {
  isDeformation,
  loadHead,
  type Deformation,
  type HeadRig,
  type LightPresetName,
} from '../render/index.js';
import { createStimulusPlayer, type StimulusPlayer } from '../study/player.js';
import { headUrl as protocolHeadUrl, type HeadIdentity } from '../study/head-sample.js';
import { DEFAULT_PROTOCOL } from '../study/protocol.js';
import { createRatingPanel } from '../study/ratings.js';
import { respond } from '../study/respond.js';
import { trialView, type TrialView } from '../study/screens/trial.js';
import { outcomeFields, type ShowRecord, type TrialOutcome } from '../study/session.js';
import { nominalShow } from '../study/simulate.js';
import { EMOFACE_VERSION } from '../study/session.js';

const P = DEFAULT_PROTOCOL;

const info = {
  name: 'emoface-trial',
  version: EMOFACE_VERSION,
  parameters: {
    /** URL of a rigged .glb head, resolved against the page. */
    head: { type: ParameterType.STRING, default: protocolHeadUrl(P, 'male') },
    /** The head's name in the data (`head`, `condition.head`). Default: the file name without `.glb`. */
    head_name: { type: ParameterType.STRING, default: null },
    /** The catalogue head shown, `{ id, sex, age, ancestry }`, recorded as `identity` (the timeline helper sets it for sampled heads). Default null. */
    identity: { type: ParameterType.OBJECT, default: null },
    /** Expression id (`joy`, …, `evil`). With `blend`, only its name in the data (default: the blend). */
    expression: { type: ParameterType.STRING, default: null },
    /** Blend weights by expression id, e.g. `{ joy: 0.5, angry: 0.5 }`; overrides `expression`'s field. */
    blend: { type: ParameterType.OBJECT, default: null },
    /** Intensity gain (the paper: 2.4 high, 1.2 low). */
    intensity: { type: ParameterType.FLOAT, default: P.gains.high },
    /** Camera distance in metres (the paper: 1 or 3). */
    distance: { type: ParameterType.FLOAT, default: 1 },
    /** `frontal` or `lateral`. */
    view: { type: ParameterType.SELECT, options: ['frontal', 'lateral'], default: 'frontal' },
    /** Light preset: `studio` or `flat`. */
    light: { type: ParameterType.SELECT, options: ['studio', 'flat'], default: P.light ?? 'studio' },
    /** `regions` (the head's falloff regions) or `sculpted` (its sculpted face units; docs/avatars.md). */
    deformation: {
      type: ParameterType.SELECT,
      options: ['regions', 'sculpted'],
      default: P.deformation ?? 'regions',
    },
    /** Idle blinks, gaze and head motion. */
    idle: { type: ParameterType.BOOL, default: P.idle },
    /** Seed of the idle motion. */
    seed: { type: ParameterType.INT, default: 1 },
    /** The rating labels `{ id, text }`; `naturalness` is reserved. Default: the paper's ten. */
    labels: { type: ParameterType.COMPLEX, array: true, default: P.labels },
    /** Label ids in display order (e.g. a participant's seeded order). Default: the order of `labels`. */
    label_order: { type: ParameterType.STRING, array: true, default: null },
    /** The label scale `{ points, anchors }` (anchors by point, e.g. `{ "1": "not at all" }`). */
    scale: { type: ParameterType.OBJECT, default: P.scale },
    /** The naturalness item `{ points, anchors, question }`. */
    naturalness: { type: ParameterType.OBJECT, default: P.naturalness },
    /** Whether right-click replays the stimulus. */
    allow_replay: { type: ParameterType.BOOL, default: true },
    /** Onset, hold and decay in seconds (the paper: 0.4, 0.3, 0.3). */
    timing: { type: ParameterType.OBJECT, default: P.timing },
    /** Shows the practice flag and records `practice: true`. */
    practice: { type: ParameterType.BOOL, default: false },
    /** The protocol condition id, recorded in the data (the timeline helper sets it). */
    condition_id: { type: ParameterType.INT, default: null },
    /** The help line under the stimulus, the missing-items message and the practice flag. */
    help_text: { type: ParameterType.STRING, default: P.texts.trialHelp },
    missing_text: { type: ParameterType.STRING, default: P.texts.missing },
    practice_text: { type: ParameterType.STRING, default: P.texts.practice },
  },
  data: {
    /** Ratings by label id (scale points), in `label_order`. */
    ratings: { type: ParameterType.OBJECT },
    /** Naturalness (scale point). */
    naturalness: { type: ParameterType.INT },
    /** Number of shows: the first plus replays. */
    nr_shows: { type: ParameterType.INT },
    /** Every show with its measured phase timing (ms), frames and `timingOk`, as in the results schema. */
    shows: { type: ParameterType.COMPLEX, array: true },
    /** From the first show's start to the accepted Space (ms). */
    response_time_ms: { type: ParameterType.INT },
    /** `{ head, distance, view, intensity }`: what was shown. */
    condition: { type: ParameterType.OBJECT },
    expression: { type: ParameterType.STRING },
    /** The blend weights, when the stimulus was a blend (else null). */
    blend: { type: ParameterType.OBJECT },
    head: { type: ParameterType.STRING },
    /** The catalogue head shown (`{ id, sex, age, ancestry }`); only when the head samples the catalogue. */
    identity: { type: ParameterType.OBJECT },
    label_order: { type: ParameterType.STRING, array: true },
    practice: { type: ParameterType.BOOL },
    condition_id: { type: ParameterType.INT },
  },
} as const;

type Info = typeof info;

/** The parameters of an `emoface-trial`, as jsPsych passes them. */
export type EmofaceTrialParameters = TrialType<Info>;

/** The data an `emoface-trial` writes. */
export interface EmofaceTrialData {
  readonly ratings: Record<string, number>;
  readonly naturalness: number;
  readonly nr_shows: number;
  readonly shows: ShowRecord[];
  readonly response_time_ms: number;
  readonly condition: {
    readonly head: string;
    readonly distance: number;
    readonly view: 'frontal' | 'lateral';
    readonly intensity: number;
  };
  readonly expression: string;
  readonly blend: Record<string, number> | null;
  readonly head: string;
  /** Only when the head samples the catalogue. */
  readonly identity?: HeadIdentity;
  readonly label_order: string[];
  readonly practice: boolean;
  readonly condition_id: number | null;
}

/** A trial's parameters, checked. */
interface Spec {
  readonly headUrl: string;
  readonly headName: string;
  readonly identity: HeadIdentity | null;
  readonly expression: string;
  readonly blend: Record<string, number> | null;
  readonly intensity: number;
  readonly distance: number;
  readonly view: 'frontal' | 'lateral';
  readonly light: LightPresetName;
  readonly deformation: Deformation;
  readonly labels: { id: string; text: string }[];
  readonly scale: { points: number; anchors: Record<string, string> };
  readonly naturalness: { points: number; anchors: Record<string, string>; question: string };
  readonly timing: { onset: number; hold: number; decay: number };
  readonly idle: boolean;
  readonly seed: number;
  readonly allowReplay: boolean;
  readonly practice: boolean;
  readonly conditionId: number | null;
  readonly texts: { readonly trialHelp: string; readonly missing: string; readonly practice: string };
}

/** Thrown for bad `emoface-trial` parameters: names the parameter, the value and what is allowed. */
export class EmofaceTrialError extends Error {
  constructor(parameter: string, value: unknown, allowed: string) {
    super(`emoface-trial: ${parameter} is ${JSON.stringify(value)}; ${allowed}`);
    this.name = 'EmofaceTrialError';
  }
}

const isNum = (x: unknown): x is number => typeof x === 'number' && Number.isFinite(x);

/** Checks a trial's parameters; throws {@link EmofaceTrialError} naming the first bad one. */
export function checkParameters(t: EmofaceTrialParameters): Spec {
  const known = defaultExpressions.ids.join(', ');
  let blend: Record<string, number> | null = null;
  if (t.blend !== null && t.blend !== undefined) {
    const b = t.blend as Record<string, unknown>;
    if (typeof b !== 'object' || Array.isArray(b) || Object.keys(b).length === 0)
      throw new EmofaceTrialError('blend', b, 'allowed: an object of weights by expression id');
    blend = {};
    for (const [id, w] of Object.entries(b)) {
      if (!defaultExpressions.has(id))
        throw new EmofaceTrialError(`blend.${id}`, w, `unknown expression; known: ${known}`);
      if (!isNum(w) || w < 0) throw new EmofaceTrialError(`blend.${id}`, w, 'allowed: a number ≥ 0');
      blend[defaultExpressions.normalise(id)] = w;
    }
  } else if (typeof t.expression !== 'string' || !defaultExpressions.has(t.expression))
    throw new EmofaceTrialError('expression', t.expression, `allowed: ${known} (or give blend)`);
  const expression =
    typeof t.expression === 'string'
      ? blend
        ? t.expression
        : defaultExpressions.normalise(t.expression)
      : Object.entries(blend!)
          .map(([id, w]) => `${id} ${w}`)
          .join(', ');
  if (!isNum(t.intensity) || t.intensity < 0)
    throw new EmofaceTrialError('intensity', t.intensity, 'allowed: a number ≥ 0 (the paper: 1.2, 2.4)');
  if (!isNum(t.distance) || t.distance <= 0)
    throw new EmofaceTrialError('distance', t.distance, 'allowed: metres > 0');
  if (t.view !== 'frontal' && t.view !== 'lateral')
    throw new EmofaceTrialError('view', t.view, 'allowed: frontal, lateral');
  if (t.light !== 'studio' && t.light !== 'flat')
    throw new EmofaceTrialError('light', t.light, 'allowed: studio, flat');
  const deformation = t.deformation ?? 'regions';
  if (!isDeformation(deformation))
    throw new EmofaceTrialError('deformation', deformation, 'allowed: regions, sculpted');
  const labels = t.labels as { id: string; text: string }[];
  if (!Array.isArray(labels) || labels.some((l) => typeof l?.id !== 'string' || l.id === 'naturalness'))
    throw new EmofaceTrialError(
      'labels',
      labels,
      'allowed: [{ id, text }] with ids other than "naturalness"',
    );
  const byId = new Map(labels.map((l) => [l.id, l.text ?? l.id]));
  const order = (t.label_order as string[] | null) ?? labels.map((l) => l.id);
  for (const id of order)
    if (!byId.has(id))
      throw new EmofaceTrialError(
        'label_order',
        order,
        `"${id}" is not a label id; ids: ${[...byId.keys()].join(', ')}`,
      );
  const timing = t.timing as Spec['timing'];
  if (!timing || ![timing.onset, timing.hold, timing.decay].every((x) => isNum(x) && x >= 0))
    throw new EmofaceTrialError('timing', timing, 'allowed: { onset, hold, decay } in seconds ≥ 0');
  const scale = t.scale as Spec['scale'];
  const nat = t.naturalness as Spec['naturalness'];
  for (const [name, s] of [
    ['scale', scale],
    ['naturalness', nat],
  ] as const)
    if (!s || !Number.isInteger(s.points) || s.points < 2 || s.points > 9)
      throw new EmofaceTrialError(name, s, 'allowed: { points: 2…9, anchors }');
  const headUrl = String(t.head);
  const headName =
    (t.head_name as string | null) ??
    decodeURIComponent(
      headUrl
        .split(/[?#]/)[0]!
        .split('/')
        .pop()!
        .replace(/\.glb$/i, ''),
    );
  return {
    headUrl,
    headName,
    identity: (t.identity as HeadIdentity | null | undefined) ?? null,
    expression,
    blend,
    intensity: t.intensity,
    distance: t.distance,
    view: t.view,
    light: t.light,
    deformation,
    labels: order.map((id) => ({ id, text: byId.get(id)! })),
    scale: { points: scale.points, anchors: scale.anchors ?? {} },
    naturalness: { points: nat.points, anchors: nat.anchors ?? {}, question: nat.question ?? '' },
    timing,
    idle: t.idle ?? P.idle,
    seed: t.seed ?? 1,
    allowReplay: t.allow_replay ?? true,
    practice: t.practice ?? false,
    conditionId: t.condition_id ?? null,
    texts: {
      trialHelp: t.help_text ?? P.texts.trialHelp,
      missing: t.missing_text ?? P.texts.missing,
      practice: t.practice_text ?? P.texts.practice,
    },
  };
}

/** One player (one WebGL context) per jsPsych instance, its canvas moved into each trial. */
interface Stage {
  readonly canvas: HTMLCanvasElement;
  readonly player: StimulusPlayer;
  readonly key: string;
}
const stages = new WeakMap<JsPsych, Stage>();
const heads = new Map<string, Promise<HeadRig>>();

/** Loads a head once per page (by absolute URL and deformation). */
function headOnce(url: string, deformation: Deformation): Promise<HeadRig> {
  const abs = new URL(url, document.baseURI).href;
  const key = `${deformation} ${abs}`;
  let p = heads.get(key);
  if (!p) {
    p = loadHead(abs, { deformation });
    p.catch(() => heads.delete(key));
    heads.set(key, p);
  }
  return p;
}

function stageFor(
  jsPsych: JsPsych,
  view: TrialView,
  o: { idle: boolean; seed: number; light: LightPresetName },
) {
  const key = `${o.idle}|${o.seed}|${o.light}`;
  let stage = stages.get(jsPsych);
  if (stage && stage.key !== key) {
    stage.player.dispose();
    stage = undefined;
  }
  if (!stage) {
    const canvas = view.canvas;
    canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    stage = { canvas, key, player: createStimulusPlayer(canvas, o) };
    stages.set(jsPsych, stage);
  } else view.canvas.replaceWith(stage.canvas);
  return stage;
}

/** The jsPsych plugin class (`type: EmofaceTrialPlugin`). */
export class EmofaceTrialPlugin implements JsPsychPlugin<Info> {
  static info = info;
  constructor(private readonly jsPsych: JsPsych) {}

  trial(
    display: HTMLElement,
    trial: EmofaceTrialParameters,
    on_load?: () => void,
  ): Promise<EmofaceTrialData> {
    return this.run(display, trial, on_load);
  }

  simulate(
    trial: EmofaceTrialParameters,
    mode: 'data-only' | 'visual',
    options: { data?: Partial<EmofaceTrialData> },
    on_load?: () => void,
  ): Promise<EmofaceTrialData> | void {
    const spec = checkParameters(trial);
    const data = this.jsPsych.pluginAPI.mergeSimulationData(
      this.simulatedData(spec),
      options,
    ) as EmofaceTrialData;
    if (mode === 'data-only') {
      on_load?.();
      this.jsPsych.finishTrial(data);
      return;
    }
    const display = this.jsPsych.getDisplayElement();
    return this.run(display, trial, on_load, (root) => {
      // Rate each item by clicking its radio, then press Space: what a participant does.
      const api = this.jsPsych.pluginAPI;
      const values: Record<string, number> = { ...data.ratings, naturalness: data.naturalness };
      const ids = Object.keys(values);
      const step = Math.max(1, Math.floor(data.response_time_ms / (ids.length + 1)));
      ids.forEach((id, k) => {
        const input = root.querySelector(
          `[role=radiogroup][aria-label="${id}"] input[value="${values[id]}"]`,
        );
        if (input) api.clickTarget(input, step * (k + 1));
      });
      api.pressKey(' ', data.response_time_ms);
    });
  }

  /** Plausible data for `simulate()`: uniform ratings, one nominal show, an ex-Gaussian response time. */
  private simulatedData(spec: Spec): EmofaceTrialData {
    const r = this.jsPsych.randomization;
    const ratings = Object.fromEntries(spec.labels.map((l) => [l.id, r.randomInt(1, spec.scale.points)]));
    const values = { ...ratings, naturalness: r.randomInt(1, spec.naturalness.points) };
    const outcome: TrialOutcome = {
      values,
      shows: [nominalShow(spec.timing, new Date().toISOString(), 'auto')],
      responseTimeMs: Math.round(r.sampleExGaussian(2500, 300, 1 / 1000, true)),
    };
    return dataOf(spec, outcome);
  }

  private async run(
    display: HTMLElement,
    trial: EmofaceTrialParameters,
    on_load?: () => void,
    afterLoad?: (root: HTMLElement) => void,
  ): Promise<EmofaceTrialData> {
    const spec = checkParameters(trial);
    display.innerHTML = '<p class="emoface-loading">Loading…</p>';
    const head = await headOnce(spec.headUrl, spec.deformation);
    const view = trialView(spec.texts, null);
    view.element.classList.add('emoface-jspsych');
    const stage = stageFor(this.jsPsych, view, { idle: spec.idle, seed: spec.seed, light: spec.light });
    const flag = view.element.querySelector<HTMLElement>('.practice-flag')!;
    flag.hidden = !spec.practice;
    flag.textContent = spec.texts.practice;
    const panel = createRatingPanel(spec.labels, spec.scale, spec.naturalness);
    view.ratings.replaceChildren(panel.element);
    display.replaceChildren(view.element);
    const outcome = respond({
      canvas: stage.canvas,
      panel,
      missingMsg: view.missingMsg,
      player: stage.player,
      trial: {
        head,
        distance: spec.distance,
        view: spec.view,
        expression: spec.expression,
        ...(spec.blend ? { blend: spec.blend } : {}),
        intensity: spec.intensity,
        timing: spec.timing,
      },
      clock: () => performance.now(),
      keys: display.ownerDocument,
      allowReplay: spec.allowReplay,
    });
    on_load?.();
    afterLoad?.(view.element);
    return dataOf(spec, await outcome);
  }
}

/** The trial's data from what the participant did. */
function dataOf(spec: Spec, outcome: TrialOutcome): EmofaceTrialData {
  const f = outcomeFields(
    spec.labels.map((l) => l.id),
    outcome,
  );
  return {
    ratings: f.ratings,
    naturalness: f.naturalness,
    nr_shows: f.nrShows,
    shows: f.shows,
    response_time_ms: f.responseTimeMs,
    condition: { head: spec.headName, distance: spec.distance, view: spec.view, intensity: spec.intensity },
    expression: spec.expression,
    blend: spec.blend,
    head: spec.headName,
    ...(spec.identity ? { identity: spec.identity } : {}),
    label_order: f.labelOrder,
    practice: spec.practice,
    condition_id: spec.conditionId,
  };
}
