/**
 * The trial screen: the stimulus canvas (right-click replays), the rating panel, the "missing" message
 * and the progress bar. Mounted once for all trials of a session, so one player and one WebGL context
 * serve them all; {@link TrialScreen.run} runs one trial and resolves with what the participant did.
 */
import { DEFAULT_LIGHT, type HeadRig } from '../../render/index.js';
import type { StimulusPlayer, StimulusPlayerOptions } from '../player.js';
import type { Protocol } from '../protocol.js';
import { createRatingPanel } from '../ratings.js';
import {
  trialCondition,
  type ResultsDocument,
  type ShowRecord,
  type TrialOutcome,
  type TrialPlan,
} from '../session.js';
import { esc, fromHtml, show } from './html.js';

/** Options of {@link mountTrialScreen}. */
export interface TrialScreenOptions {
  readonly protocol: Protocol;
  /** Number of real (not practice) trials in the session: the progress bar's maximum. */
  readonly realTotal: number;
  /** Seed of the idle motion (the session's seed). */
  readonly seed: number;
  /** The protocol's heads by name, loaded. */
  readonly heads: ReadonlyMap<string, HeadRig>;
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
  const el = fromHtml(`<section class="trial-screen">
        <div class="stage"><canvas role="img" aria-label="Stimulus"></canvas><p class="practice-flag" hidden></p><p class="help">${esc(t.trialHelp)}</p></div>
        <div class="panel"><div class="ratings"></div><p class="missing-msg" role="alert" hidden>${esc(t.missing)}</p>
          <div class="progress"><progress max="${o.realTotal}" value="0" aria-label="Progress"></progress><span class="progress-text"></span></div></div>
      </section>`);
  show(root, el);
  const canvas = el.querySelector('canvas')!;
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
    const head = o.heads.get(condition.head)!;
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
    const missingMsg = el.querySelector<HTMLElement>('.missing-msg')!;
    missingMsg.hidden = true;
    el.dataset.trialIndex = String(plan.index);
    el.dataset.expression = plan.expression;
    el.dataset.conditionId = String(plan.conditionId);

    player.setTrial({
      head,
      distance: condition.distance,
      view: condition.view,
      expression: plan.expression,
      intensity: condition.intensity,
      timing: protocol.timing,
    });
    const shows: Promise<ShowRecord>[] = [];
    const firstShowAt = o.clock();
    shows.push(player.play('auto'));
    const onContext = (e: MouseEvent) => {
      e.preventDefault();
      shows.push(player.play('replay'));
    };
    canvas.addEventListener('contextmenu', onContext);
    panel.focusFirst();

    const keys = root.ownerDocument;
    return new Promise((resolve) => {
      const onKey = async (e: KeyboardEvent) => {
        if (e.key !== ' ' && e.code !== 'Space') return;
        e.preventDefault();
        const missing = panel.missing();
        if (missing.length) {
          panel.highlight(missing);
          missingMsg.hidden = false;
          return;
        }
        keys.removeEventListener('keydown', onKey, true);
        canvas.removeEventListener('contextmenu', onContext);
        const responseTimeMs = Math.round(o.clock() - firstShowAt);
        player.stop(); // a show still running is recorded as interrupted
        const records = await Promise.all(shows);
        resolve({ values: panel.values(), shows: records, responseTimeMs });
      };
      keys.addEventListener('keydown', onKey, true);
    });
  }

  return { webglRenderer, run, dispose: () => player.dispose() };
}
