/**
 * One trial's interaction, shared by the study's trial screen and the jsPsych plugin: show the stimulus
 * once, replay it on right-click, rate with the panel (number keys rate and move on), and finish with
 * Space once every item is rated (until then Space marks the missing items).
 */
import type { PlayerTrial, StimulusPlayer } from './player.js';
import type { RatingPanel } from './ratings.js';
import type { ShowRecord, TrialOutcome } from './session.js';

/** Options of {@link respond}. */
export interface RespondOptions {
  /** The stimulus canvas: right-click on it replays. */
  readonly canvas: HTMLCanvasElement;
  /** The trial's rating panel, already in the page. */
  readonly panel: RatingPanel;
  /** The "please rate every item" message, shown when Space is pressed too early. */
  readonly missingMsg: HTMLElement;
  /** The player bound to `canvas`. */
  readonly player: StimulusPlayer;
  /** What to show. */
  readonly trial: PlayerTrial;
  /** Monotonic clock in ms for the response time (performance.now in a page). */
  readonly clock: () => number;
  /** Where keys are listened to (capture phase): the page's document. */
  readonly keys: Document;
  /** Whether right-click replays the stimulus. Default true (the paper). */
  readonly allowReplay?: boolean;
}

/**
 * Runs one trial and resolves with what the participant did. The response time runs from the first
 * show's start to the accepted Space. A show still running then is stopped and recorded as interrupted.
 */
export function respond(o: RespondOptions): Promise<TrialOutcome> {
  const { canvas, panel, player } = o;
  o.missingMsg.hidden = true;
  player.setTrial(o.trial);
  const shows: Promise<ShowRecord>[] = [];
  const firstShowAt = o.clock();
  shows.push(player.play('auto'));
  const onContext = (e: MouseEvent) => {
    e.preventDefault();
    if (o.allowReplay !== false) shows.push(player.play('replay'));
  };
  canvas.addEventListener('contextmenu', onContext);
  panel.focusFirst();

  return new Promise((resolve) => {
    const onKey = async (e: KeyboardEvent) => {
      if (e.key !== ' ' && e.code !== 'Space') return;
      e.preventDefault();
      const missing = panel.missing();
      if (missing.length) {
        panel.highlight(missing);
        o.missingMsg.hidden = false;
        return;
      }
      o.keys.removeEventListener('keydown', onKey, true);
      canvas.removeEventListener('contextmenu', onContext);
      const responseTimeMs = Math.round(o.clock() - firstShowAt);
      player.stop(); // a show still running is recorded as interrupted
      const records = await Promise.all(shows);
      resolve({ values: panel.values(), shows: records, responseTimeMs });
    };
    o.keys.addEventListener('keydown', onKey, true);
  });
}
