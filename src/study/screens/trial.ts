/**
 * The trial screen: the stimulus canvas (right-click replays), the rating panel, the "missing" message
 * and the progress bar. Mounted once for all trials of a session, so one player and one WebGL context
 * serve them all; {@link TrialScreen.run} runs one trial and resolves with what the participant did.
 */
import { DEFAULT_LIGHT, type HeadRig } from '../../render/index.js';
import type { StimulusPlayer, StimulusPlayerOptions } from '../player.js';
import type { Protocol, ProtocolTexts } from '../protocol.js';
import { createRatingPanel } from '../ratings.js';
import { respond } from '../respond.js';
import { trialCondition, type ResultsDocument, type TrialOutcome, type TrialPlan } from '../session.js';
import { esc, fromHtml, show } from './html.js';

/** Options of {@link mountTrialScreen}. */
export interface TrialScreenOptions {
  readonly protocol: Protocol;
  /** Number of real (not practice) trials in the session: the progress bar's maximum. */
  readonly realTotal: number;
  /** Seed of the idle motion (the session's seed). */
  readonly seed: number;
  /** The head each condition shows, loaded, by condition id (conditionHeadUrls). */
  readonly heads: ReadonlyMap<number, HeadRig>;
  /** Creates the stimulus player on the screen's canvas (createStimulusPlayer in the page). */
  readonly createPlayer: (canvas: HTMLCanvasElement, options: StimulusPlayerOptions) => StimulusPlayer;
  /** Monotonic clock in ms for the response time (performance.now in the page). */
  readonly clock: () => number;
}

/** A mounted trial screen. */
export interface TrialScreen {
  /** The GPU as WebGL names it (unmasked where the browser tells), for `session.webglRenderer`. */
  readonly webglRenderer: string;
  /**
   * Runs trial `plan` of `doc`: shows the stimulus once, replays it on right-click, and resolves when
   * Space is pressed with every item rated (until then Space marks the missing items). A show still
   * running then is stopped and recorded as interrupted.
   */
  run(doc: ResultsDocument, plan: TrialPlan): Promise<TrialOutcome>;
  /** Stops the player and frees its renderer. */
  dispose(): void;
}

/** Shows the trial screen in `root` and creates its player. */
export function mountTrialScreen(root: HTMLElement, o: TrialScreenOptions): TrialScreen {
  const { protocol } = o;
  const t = protocol.texts;
  const view = trialView(t, o.realTotal);
  const el = view.element;
  show(root, el);
  const canvas = view.canvas;
  const player = o.createPlayer(canvas, {
    idle: protocol.idle,
    seed: o.seed,
    light: protocol.light ?? DEFAULT_LIGHT,
  });
  const gl = player.renderer.renderer.getContext();
  const dbg = gl.getExtension('WEBGL_debug_renderer_info');
  const webglRenderer = String(
    dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER),
  );
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  const labelTexts = new Map(protocol.labels.map((l) => [l.id, l.text]));

  function run(doc: ResultsDocument, plan: TrialPlan): Promise<TrialOutcome> {
    const condition = trialCondition(doc, plan.conditionId);
    const head = o.heads.get(plan.conditionId)!;
    const panel = createRatingPanel(
      doc.session.labelOrder.map((id) => ({ id, text: labelTexts.get(id) ?? id })),
      protocol.scale,
      protocol.naturalness,
    );
    el.querySelector('.ratings')!.replaceChildren(panel.element);
    const done = doc.trials.filter((x) => !x.practice).length;
    el.querySelector('progress')!.value = done;
    el.querySelector('.progress-text')!.textContent = plan.practice
      ? 'practice'
      : `${done + 1} / ${o.realTotal}`;
    const flag = el.querySelector<HTMLElement>('.practice-flag')!;
    flag.hidden = !plan.practice;
    flag.textContent = t.practice;
    const missingMsg = view.missingMsg;
    el.dataset.trialIndex = String(plan.index);
    el.dataset.expression = plan.expression;
    el.dataset.conditionId = String(plan.conditionId);

    return respond({
      canvas,
      panel,
      missingMsg,
      player,
      trial: {
        head,
        distance: condition.distance,
        view: condition.view,
        expression: plan.expression,
        intensity: condition.intensity,
        timing: protocol.timing,
      },
      clock: o.clock,
      keys: root.ownerDocument,
    });
  }

  return { webglRenderer, run, dispose: () => player.dispose() };
}

/** The elements of a trial view. */
export interface TrialView {
  readonly element: HTMLElement;
  /** The stimulus: an image named "Stimulus". */
  readonly canvas: HTMLCanvasElement;
  /** Where the rating panel goes. */
  readonly ratings: HTMLElement;
  readonly missingMsg: HTMLElement;
}

/**
 * The markup of a trial: the stage (canvas named "Stimulus", practice flag, help line) and the panel
 * (ratings, the missing message and, when `progressMax` is given, the progress bar). The study's trial
 * screen and the jsPsych plugin both use it.
 */
export function trialView(
  texts: Pick<ProtocolTexts, 'trialHelp' | 'missing'>,
  progressMax: number | null,
): TrialView {
  const progress =
    progressMax === null
      ? ''
      : `<div class="progress"><progress max="${progressMax}" value="0" aria-label="Progress"></progress><span class="progress-text"></span></div>`;
  const element = fromHtml(`<section class="trial-screen">
        <div class="stage"><canvas role="img" aria-label="Stimulus"></canvas><p class="practice-flag" hidden></p><p class="help">${esc(texts.trialHelp)}</p></div>
        <div class="panel"><div class="ratings"></div><p class="missing-msg" role="alert" hidden>${esc(texts.missing)}</p>
          ${progress}</div>
      </section>`);
  return {
    element,
    canvas: element.querySelector('canvas')!,
    ratings: element.querySelector<HTMLElement>('.ratings')!,
    missingMsg: element.querySelector<HTMLElement>('.missing-msg')!,
  };
}
