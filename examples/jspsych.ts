/**
 * A jsPsych 8 experiment with emoface's trial: jsPsych's own consent (survey-multi-select) and
 * instructions plugins, the paper's practice trial and the first six trials of the protocol in the
 * participant's seeded order, then the data as JSON in `<pre id="jspsych-data">`.
 *
 * URL: `?participant=ID` (or PROLIFIC_PID; default a random id), `?seed=N`, `?trials=N` (default 6),
 * `?simulate=1` (jsPsych runs it by itself, visually) or `?simulate=data-only`, `?server=URL` (upload
 * every trial to the emoface results server at URL, `1` for this page's origin; the data are shown once
 * the server has them all).
 */
import { initJsPsych } from 'jspsych';
import SurveyMultiSelectPlugin from '@jspsych/plugin-survey-multi-select';
import InstructionsPlugin from '@jspsych/plugin-instructions';
import 'jspsych/css/jspsych.css';
import { protocolTimeline } from '../src/jspsych/index.js'; // in your project: from 'emoface/jspsych'
import '../src/jspsych/styles.css'; // in your project: import 'emoface/jspsych.css'
import { esc } from '../src/study/screens/html.js';

const params = new URLSearchParams(location.search);
const simulate = params.get('simulate');
const seedText = params.get('seed');

const serverParam = params.get('server');
const serverUrl = serverParam === null || serverParam === '0' ? null : serverParam === '1' ? '' : serverParam;

const jsPsych = initJsPsych({
  display_element: 'jspsych-target',
  on_finish: async () => {
    if (emoface.server) {
      // The end screen waits until the results server has acknowledged every trial.
      const status = document.querySelector<HTMLElement>('#server-status')!;
      const target = document.querySelector('#jspsych-target')!;
      target.replaceChildren(status);
      status.hidden = false;
      emoface.server.watch((pending, error) => {
        status.textContent = `Saving on the server… ${pending} left${error ? ` (${error}; retrying)` : ''}`;
      });
      try {
        await emoface.server.complete();
        status.textContent = 'Your answers have been saved on the server.';
        status.dataset.saved = 'true';
      } catch (e) {
        status.textContent = `The server refused the data: ${(e as Error).message}`;
      }
    }
    const data = jsPsych.data.get();
    document.querySelector('#jspsych-data')!.textContent = data.json();
    const link = (id: string, text: string, type: string) =>
      (document.querySelector<HTMLAnchorElement>(id)!.href = URL.createObjectURL(new Blob([text], { type })));
    link('#download-json', data.json(), 'application/json');
    link('#download-csv', data.csv(), 'text/csv');
    document.querySelector<HTMLElement>('#jspsych-result')!.hidden = false;
    document.body.dataset.state = 'done';
  },
});

const participantId =
  params.get('participant') || params.get('PROLIFIC_PID') || `anon-${jsPsych.randomization.randomID(10)}`;
jsPsych.data.addProperties({ participant: participantId });

const emoface = protocolTimeline({
  protocol: 'broekens2010',
  participantId,
  ...(seedText !== null && /^\d+$/.test(seedText) ? { seed: Number(seedText) } : {}),
  trials: Number(params.get('trials') ?? 6),
  headsBase: new URL('../', location.href).href, // the heads are served at /heads/
  ...(serverUrl !== null ? { server: { url: serverUrl } } : {}), // '' = this page's origin
});
const texts = emoface.protocol.texts;

const consent = {
  type: SurveyMultiSelectPlugin,
  preamble: `<h1>${esc(emoface.protocol.title)}</h1><p>${esc(texts.welcome)}</p><p>${esc(texts.consent)}</p>`,
  questions: [{ prompt: 'Consent', name: 'consent', options: [texts.consentCheckbox], required: true }],
  button_label: texts.continue,
  on_finish: () => emoface.server?.start(), // the session starts at consent, as in study.html
};

const instructions = {
  type: InstructionsPlugin,
  pages: [`<h1>Instructions</h1><p>${esc(texts.instructions)}</p>`],
  show_clickable_nav: true,
  button_label_next: texts.continue,
};

const timeline = [consent, instructions, ...emoface.trials];
document.body.dataset.ready = 'true';
if (simulate === 'data-only') void jsPsych.simulate(timeline, 'data-only');
else if (simulate !== null && simulate !== '0') void jsPsych.simulate(timeline, 'visual');
else void jsPsych.run(timeline);
