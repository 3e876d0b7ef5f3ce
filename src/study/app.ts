/**
 * The study runner page (study.html): welcome and consent, participant form, screen check,
 * instructions and practice, the trials, thanks. Every rated trial is saved locally at once and,
 * when a results server is configured, queued for upload.
 */
import { loadHead, type HeadRig } from '../render/index.js';
import { createStimulusPlayer, type StimulusPlayer } from './player.js';
import {
  BUNDLED_PROTOCOLS,
  DEFAULT_PROTOCOL,
  ProtocolError,
  parseProtocol,
  type Protocol,
} from './protocol.js';
import { createRatingPanel } from './ratings.js';
import {
  createResults,
  nextTrial,
  planTrials,
  recordTrial,
  trialCondition,
  type ResultsDocument,
  type ShowRecord,
  type TrialRecord,
} from './session.js';
import { loadSession, saveSession } from './storage.js';

/** Where results go besides local storage (the results server's uploader implements it). */
export interface ResultsSink {
  startSession(doc: ResultsDocument): Promise<void> | void;
  enqueueTrial(doc: ResultsDocument, trial: TrialRecord): void;
  complete(doc: ResultsDocument): Promise<void> | void;
  /** Resolves once everything queued is acknowledged. */
  flush(): Promise<void>;
}

/** Settings read from the URL. */
export interface StudySettings {
  readonly participantId: string;
  readonly protocol: string | null;
  readonly seed: number | null;
  readonly pilot: boolean;
  readonly urlParams: Record<string, string>;
}

/** Reads `participant` (or PROLIFIC_PID), `protocol`, `seed` and `pilot` from a query string. */
export function readSettings(search: string, storedId: () => string): StudySettings {
  const params = new URLSearchParams(search);
  const urlParams: Record<string, string> = {};
  params.forEach((v, k) => (urlParams[k] = v));
  const seedText = params.get('seed');
  const seed = seedText !== null && /^\d+$/.test(seedText) ? Number(seedText) >>> 0 : null;
  return {
    participantId: params.get('participant') || params.get('PROLIFIC_PID') || storedId(),
    protocol: params.get('protocol'),
    seed,
    pilot: params.has('pilot') && params.get('pilot') !== '0',
    urlParams,
  };
}

const $ = <T extends HTMLElement = HTMLElement>(html: string): T => {
  const t = document.createElement('template');
  t.innerHTML = html.trim();
  return t.content.firstElementChild as T;
};
const esc = (s: string) => s.replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
const paragraphs = (s: string) =>
  s
    .split(/\n\n+/)
    .map((p) => `<p>${esc(p)}</p>`)
    .join('');

/** Resolves a protocol setting: a bundled name, a URL, or the default. */
export async function resolveProtocol(
  setting: string | null,
  fetchImpl: typeof fetch = fetch,
): Promise<Protocol> {
  if (!setting) return DEFAULT_PROTOCOL;
  const bundled = BUNDLED_PROTOCOLS[setting];
  if (bundled) return bundled;
  const res = await fetchImpl(setting);
  if (!res.ok) throw new ProtocolError([`could not load ${setting}: HTTP ${res.status}`], setting);
  let json: unknown;
  try {
    json = await res.json();
  } catch (err) {
    throw new ProtocolError([`${setting} is not JSON: ${(err as Error).message}`], setting);
  }
  return parseProtocol(json, { source: setting });
}

/** Runs the study in `root`. */
export async function runStudy(
  root: HTMLElement,
  options: { sink?: ResultsSink | null; storage?: Storage } = {},
): Promise<void> {
  const storage = options.storage ?? window.localStorage;
  const settings = readSettings(location.search, () => {
    let id = storage.getItem('emoface:participant');
    if (!id) {
      id = `anon-${crypto.randomUUID()}`;
      storage.setItem('emoface:participant', id);
    }
    return id;
  });
  const sink = settings.pilot ? null : (options.sink ?? null);
  let protocol: Protocol;
  try {
    protocol = await resolveProtocol(settings.protocol);
  } catch (err) {
    const problems = err instanceof ProtocolError ? err.problems : [String(err)];
    root.replaceChildren(
      $(
        `<section class="screen error" role="alert"><h1>This study cannot start</h1><p>The protocol is invalid:</p><ul>${problems.map((p) => `<li>${esc(p)}</li>`).join('')}</ul></section>`,
      ),
    );
    return;
  }
  document.title = protocol.title;
  const t = protocol.texts;
  const show = (el: HTMLElement) => {
    root.replaceChildren(el);
    el.querySelector<HTMLElement>('[autofocus], button, input')?.focus();
  };

  let doc = loadSession(storage, protocol.id, settings.participantId);
  const heads = loadHeads(protocol);

  if (!doc) {
    await consentScreen();
    const participant = await participantForm();
    doc = createResults({
      protocol,
      participant: { id: settings.participantId, ...participant, urlParams: settings.urlParams },
      sessionId: crypto.randomUUID(),
      startedAt: new Date().toISOString(),
      pilot: settings.pilot,
      ...(settings.seed !== null ? { seed: settings.seed } : {}),
      environment: {
        userAgent: navigator.userAgent,
        viewport: { width: window.innerWidth, height: window.innerHeight },
        devicePixelRatio: window.devicePixelRatio,
      },
    });
    saveSession(storage, doc);
    await sink?.startSession(doc);
  }

  if (!doc.session.completedAt) {
    await screenCheck();
    const loaded = await heads;
    if (doc.trials.length === 0) await instructions();
    doc = await trials(doc, loaded);
    doc = { ...doc, session: { ...doc.session, completedAt: new Date().toISOString() } };
    saveSession(storage, doc);
  }
  await thanks(doc);

  function consentScreen(): Promise<void> {
    const el = $(`<section class="screen" aria-labelledby="h-welcome">
      <h1 id="h-welcome">${esc(protocol.title)}</h1>${paragraphs(t.welcome!)}${paragraphs(t.consent!)}
      <label class="consent"><input type="checkbox" name="consent"> ${esc(t.consentCheckbox!)}</label>
      <button type="button" disabled>${esc(t.continue!)}</button></section>`);
    const box = el.querySelector<HTMLInputElement>('input')!;
    const button = el.querySelector('button')!;
    box.addEventListener('change', () => (button.disabled = !box.checked));
    show(el);
    box.focus();
    return new Promise((resolve) => button.addEventListener('click', () => resolve(), { once: true }));
  }

  function participantForm(): Promise<{ age: number | null; gender: string | null; culture: string | null }> {
    const el = $(`<section class="screen"><h1>${esc(t.participantForm!)}</h1>
      <form class="participant-form" novalidate>
        <label>Age <input name="age" type="number" min="0" max="130" inputmode="numeric" required></label>
        <label>Gender <input name="gender" type="text" autocomplete="off" required></label>
        <label>Cultural background <input name="culture" type="text" autocomplete="off" required></label>
        <p class="form-error" role="alert" hidden></p>
        <button type="submit">${esc(t.continue!)}</button>
      </form></section>`);
    const form = el.querySelector('form')!;
    show(el);
    return new Promise((resolve) =>
      form.addEventListener('submit', (e) => {
        e.preventDefault();
        const data = new FormData(form);
        const ageText = String(data.get('age') ?? '').trim();
        const age = ageText === '' ? NaN : Number(ageText);
        const gender = String(data.get('gender') ?? '').trim();
        const culture = String(data.get('culture') ?? '').trim();
        const err = el.querySelector<HTMLElement>('.form-error')!;
        const problems = [
          ...(!Number.isInteger(age) || age < 0 || age > 130 ? ['Age must be a whole number of years.'] : []),
          ...(gender ? [] : ['Please fill in Gender.']),
          ...(culture ? [] : ['Please fill in Cultural background.']),
        ];
        if (problems.length) {
          err.textContent = problems.join(' ');
          err.hidden = false;
          return;
        }
        resolve({ age, gender, culture });
      }),
    );
  }

  function screenCheck(): Promise<void> {
    const { minWidth, minHeight } = protocol.screen;
    const fits = () => window.innerWidth >= minWidth && window.innerHeight >= minHeight;
    if (fits()) return Promise.resolve();
    const el = $(
      `<section class="screen" role="alert"><h1>Window too small</h1><p class="msg"></p><button type="button">Check again</button></section>`,
    );
    const msg = el.querySelector('.msg')!;
    const update = () =>
      (msg.textContent = t
        .screenTooSmall!.replace('{minWidth}', String(minWidth))
        .replace('{minHeight}', String(minHeight))
        .replace('{width}', String(window.innerWidth))
        .replace('{height}', String(window.innerHeight)));
    update();
    show(el);
    return new Promise((resolve) => {
      const check = () => {
        update();
        if (fits()) {
          window.removeEventListener('resize', check);
          resolve();
        }
      };
      window.addEventListener('resize', check);
      el.querySelector('button')!.addEventListener('click', check);
    });
  }

  function instructions(): Promise<void> {
    const el = $(
      `<section class="screen"><h1>Instructions</h1>${paragraphs(t.instructions!)}<button type="button">${esc(t.continue!)}</button></section>`,
    );
    show(el);
    return new Promise((resolve) =>
      el.querySelector('button')!.addEventListener('click', () => resolve(), { once: true }),
    );
  }

  async function trials(start: ResultsDocument, loaded: Map<string, HeadRig>): Promise<ResultsDocument> {
    let current = start;
    const plans = planTrials(current);
    const realTotal = plans.filter((p) => !p.practice).length;
    const el = $(`<section class="trial-screen">
        <div class="stage"><canvas role="img" aria-label="Stimulus"></canvas><p class="practice-flag" hidden></p><p class="help">${esc(t.trialHelp!)}</p></div>
        <div class="panel"><div class="ratings"></div><p class="missing-msg" role="alert" hidden>${esc(t.missing!)}</p>
          <div class="progress"><progress max="${realTotal}" value="0" aria-label="Progress"></progress><span class="progress-text"></span></div></div>
      </section>`);
    show(el);
    const canvas = el.querySelector('canvas')!;
    const player: StimulusPlayer = createStimulusPlayer(canvas, {
      idle: protocol.idle,
      seed: current.session.seed,
    });
    const gl = player.renderer.renderer.getContext();
    const dbg = gl.getExtension('WEBGL_debug_renderer_info');
    const webglRenderer = String(
      dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER),
    );
    if (!current.session.webglRenderer)
      current = { ...current, session: { ...current.session, webglRenderer } };
    canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    try {
      for (let plan = nextTrial(current); plan; plan = nextTrial(current)) {
        const record = await runTrial(current, plan, player, el, loaded, realTotal);
        current = recordTrial(current, record);
        saveSession(storage, current);
        sink?.enqueueTrial(current, record);
      }
    } finally {
      player.dispose();
    }
    return current;
  }

  function runTrial(
    d: ResultsDocument,
    plan: ReturnType<typeof nextTrial> & object,
    player: StimulusPlayer,
    el: HTMLElement,
    loaded: Map<string, HeadRig>,
    realTotal: number,
  ): Promise<TrialRecord> {
    const condition = trialCondition(d, plan.conditionId);
    const head = loaded.get(condition.head)!;
    const labelTexts = new Map(protocol.labels.map((l) => [l.id, l.text]));
    const panel = createRatingPanel(
      d.session.labelOrder.map((id) => ({ id, text: labelTexts.get(id) ?? id })),
      protocol.scale,
      protocol.naturalness,
    );
    el.querySelector('.ratings')!.replaceChildren(panel.element);
    const done = d.trials.filter((x) => !x.practice).length;
    el.querySelector('progress')!.value = done;
    el.querySelector('.progress-text')!.textContent = plan.practice
      ? 'practice'
      : `${done + 1} / ${realTotal}`;
    const flag = el.querySelector<HTMLElement>('.practice-flag')!;
    flag.hidden = !plan.practice;
    flag.textContent = t.practice!;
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
    const firstShowAt = performance.now();
    shows.push(player.play('auto'));
    const canvas = el.querySelector('canvas')!;
    const onContext = (e: MouseEvent) => {
      e.preventDefault();
      shows.push(player.play('replay'));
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
          missingMsg.hidden = false;
          return;
        }
        document.removeEventListener('keydown', onKey, true);
        canvas.removeEventListener('contextmenu', onContext);
        const responseTimeMs = Math.round(performance.now() - firstShowAt);
        player.stop(); // a show still running is recorded as interrupted
        const records = await Promise.all(shows);
        const values = panel.values();
        const { naturalness, ...ratings } = values;
        resolve({
          index: plan.index,
          practice: plan.practice,
          conditionId: plan.conditionId,
          condition,
          expression: plan.expression,
          ratings: Object.fromEntries(d.session.labelOrder.map((id) => [id, ratings[id]!])),
          naturalness: naturalness!,
          nrShows: records.length,
          shows: records,
          responseTimeMs,
          labelOrder: [...d.session.labelOrder],
          savedAt: new Date().toISOString(),
        });
      };
      document.addEventListener('keydown', onKey, true);
    });
  }

  async function thanks(d: ResultsDocument): Promise<void> {
    const code = protocol.completion?.code;
    const el = $(`<section class="screen"><h1>Thank you</h1>${paragraphs(t.thanks!)}
      ${code ? `<p>Your completion code: <strong class="completion-code">${esc(code)}</strong></p>` : ''}
      <p class="save-status" role="status">${sink ? 'Saving your answers…' : 'Your answers are saved in this browser.'}</p>
      <p><button type="button" class="download">Download my data (JSON)</button></p></section>`);
    show(el);
    el.querySelector('.download')!.addEventListener('click', () => {
      const blob = new Blob([JSON.stringify(d, null, 2)], { type: 'application/json' });
      const a = document.createElement('a');
      a.href = URL.createObjectURL(blob);
      a.download = `emoface-${d.protocol.id}-${d.participant.id}.json`;
      a.click();
      setTimeout(() => URL.revokeObjectURL(a.href), 1000);
    });
    if (sink) {
      await sink.complete(d);
      await sink.flush();
      el.querySelector('.save-status')!.textContent = 'Your answers have been saved on the server.';
    }
    root.dataset.state = 'done';
    const redirect = protocol.completion?.redirectUrl;
    if (redirect && (sink || settings.pilot))
      location.assign(redirect.replace('{code}', encodeURIComponent(code ?? '')));
  }
}

/** Loads every head of a protocol, by name, resolving URLs against the page. */
async function loadHeads(protocol: Protocol): Promise<Map<string, HeadRig>> {
  const entries = await Promise.all(
    Object.entries(protocol.heads).map(
      async ([name, url]) => [name, await loadHead(new URL(url, document.baseURI).href)] as const,
    ),
  );
  return new Map(entries);
}
