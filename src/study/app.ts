/**
 * The study runner page (study.html): welcome and consent, participant form, screen check,
 * instructions and practice, the trials, thanks. Every rated trial is saved locally at once and,
 * when a results server is configured, queued for upload. Each screen is a module of screens/;
 * {@link runStudy} puts them in order and keeps the results document.
 */
import { loadHead, type HeadRig } from '../render/index.js';
import {
  HEAD_CATALOGUE_URL,
  conditionHeadUrls,
  parseHeadCatalogue,
  resolveHeadSamples,
  sampledHeadNames,
  type Heads,
} from './head-sample.js';
import { createStimulusPlayer } from './player.js';
import {
  BUNDLED_PROTOCOLS,
  DEFAULT_PROTOCOL,
  ProtocolError,
  parseProtocol,
  type Protocol,
} from './protocol.js';
import { consentScreen } from './screens/consent.js';
import { instructionsScreen } from './screens/instructions.js';
import { participantScreen } from './screens/participant.js';
import { protocolErrorScreen } from './screens/protocol-error.js';
import { screenCheck, type Viewport } from './screens/screen-check.js';
import { thanksScreen } from './screens/thanks.js';
import { mountTrialScreen, type TrialScreenOptions } from './screens/trial.js';
import {
  createResults,
  nextTrial,
  planTrials,
  recordTrial,
  trialRecord,
  type ResultsDocument,
  type TrialRecord,
} from './session.js';
import { loadSession, saveSession, type KeyValueStorage } from './storage.js';

/** Where results go besides local storage (the results server's uploader implements it). */
export interface ResultsSink {
  /** Called at consent: the session starts on the server then, so quitting early is visible. */
  startSession(doc: ResultsDocument): Promise<void> | void;
  /** The document filled in since (participant answers, environment); sent before the trials. */
  updateSession(doc: ResultsDocument): void;
  enqueueTrial(doc: ResultsDocument, trial: TrialRecord): void;
  complete(doc: ResultsDocument): Promise<void> | void;
  /** Resolves once everything queued is acknowledged. */
  flush(): Promise<void>;
  /** Reports the upload's progress (pending requests, last transient error) until unsubscribed. */
  watch?(doc: ResultsDocument, cb: (pending: number, lastError: string | null) => void): () => void;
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

/** Options of {@link runStudy}: where results go, and the page's clocks, randomness and player (for tests). */
export interface RunStudyOptions {
  /** Where results go besides local storage; default none. Dropped in pilot mode. */
  readonly sink?: ResultsSink | null;
  /** Where the session is saved; default window.localStorage. */
  readonly storage?: KeyValueStorage;
  /** Wall clock in ms since the epoch (startedAt, savedAt, completedAt); default Date.now. */
  readonly now?: () => number;
  /** Monotonic clock in ms (response times); default performance.now. */
  readonly clock?: () => number;
  /** A new random UUID (session id, anonymous participant id); default crypto.randomUUID. */
  readonly randomUUID?: () => string;
  /** Creates the stimulus player on the trial screen's canvas; default createStimulusPlayer. */
  readonly createPlayer?: TrialScreenOptions['createPlayer'];
  /** The window whose size the screen check measures; default window. */
  readonly viewport?: Viewport;
}

/** Runs the study in `root`, resuming a saved session of the same participant and protocol. */
export async function runStudy(root: HTMLElement, options: RunStudyOptions = {}): Promise<void> {
  const storage = options.storage ?? window.localStorage;
  const now = options.now ?? (() => Date.now());
  const clock = options.clock ?? (() => performance.now());
  const randomUUID = options.randomUUID ?? (() => crypto.randomUUID());
  const createPlayer = options.createPlayer ?? createStimulusPlayer;
  const viewport = options.viewport ?? window;
  const isoNow = () => new Date(now()).toISOString();
  const settings = readSettings(location.search, () => {
    let id = storage.getItem('emoface:participant');
    if (!id) {
      id = `anon-${randomUUID()}`;
      storage.setItem('emoface:participant', id);
    }
    return id;
  });
  const sink = settings.pilot ? null : (options.sink ?? null);
  let protocol: Protocol;
  let catalogue: Heads | undefined;
  try {
    protocol = await resolveProtocol(settings.protocol);
    catalogue = await loadCatalogue(protocol);
  } catch (err) {
    protocolErrorScreen(root, err instanceof ProtocolError ? err.problems : [String(err)]);
    return;
  }
  document.title = protocol.title;

  const saved = loadSession(storage, protocol.id, settings.participantId);
  // Heads load while the participant reads: at once when no head samples the catalogue (or the
  // session is resumed), else from consent on, when the session's samples are known. A head that
  // cannot be shown stops the study at once, in one line naming the head and what is missing (nothing
  // half-renders); the flow waiting on the heads then never resumes.
  const headFailed = (err: unknown): Promise<never> => {
    protocolErrorScreen(root, err instanceof AggregateError ? err.errors.map(errorText) : [errorText(err)]);
    return new Promise<never>(() => undefined);
  };
  let heads =
    saved || !catalogue
      ? loadHeads(protocol, conditionHeadUrls(protocol, saved?.session.headSamples)).catch(headFailed)
      : null;
  let doc = saved ?? (await consent());
  heads ??= loadHeads(protocol, conditionHeadUrls(protocol, doc.session.headSamples)).catch(headFailed);
  if (!('age' in doc.participant)) doc = await participantForm(doc);
  if (!doc.session.completedAt) {
    await screenCheck(root, protocol, viewport);
    const loaded = await heads;
    if (doc.trials.length === 0) await instructionsScreen(root, protocol.texts);
    doc = await trials(doc, loaded);
    doc = { ...doc, session: { ...doc.session, completedAt: isoNow() } };
    saveSession(storage, doc);
  }
  await finish(doc);

  /**
   * Consent; then the new session is saved and started on the server, so a participant who quits
   * before the first trial still counts (dropout).
   */
  async function consent(): Promise<ResultsDocument> {
    await consentScreen(root, protocol);
    const fresh = createResults({
      protocol,
      participant: { id: settings.participantId, urlParams: settings.urlParams },
      sessionId: randomUUID(),
      startedAt: isoNow(),
      pilot: settings.pilot,
      ...(settings.seed !== null ? { seed: settings.seed } : {}),
      ...(catalogue ? { catalogue } : {}),
      environment: {
        userAgent: navigator.userAgent,
        viewport: { width: window.innerWidth, height: window.innerHeight },
        devicePixelRatio: window.devicePixelRatio,
      },
    });
    saveSession(storage, fresh);
    await sink?.startSession(fresh);
    return fresh;
  }

  /** The participant form (also after a reload that interrupted it); its answers go to the server as an update. */
  async function participantForm(start: ResultsDocument): Promise<ResultsDocument> {
    const answers = await participantScreen(root, protocol.texts);
    const { urlParams, ...rest } = start.participant;
    const next = { ...start, participant: { ...rest, ...answers, ...(urlParams ? { urlParams } : {}) } };
    saveSession(storage, next);
    sink?.updateSession(next);
    return next;
  }

  /** Runs every trial not yet recorded; each is saved and queued for upload the moment it is rated. */
  async function trials(start: ResultsDocument, loaded: Map<number, HeadRig>): Promise<ResultsDocument> {
    let current = start;
    const screen = mountTrialScreen(root, {
      protocol,
      realTotal: planTrials(current).filter((p) => !p.practice).length,
      seed: current.session.seed,
      heads: loaded,
      createPlayer,
      clock,
    });
    if (!current.session.webglRenderer) {
      current = { ...current, session: { ...current.session, webglRenderer: screen.webglRenderer } };
      saveSession(storage, current);
      sink?.updateSession(current);
    }
    try {
      for (let plan = nextTrial(current); plan; plan = nextTrial(current)) {
        const outcome = await screen.run(current, plan);
        const record = trialRecord(current, plan, outcome, isoNow());
        current = recordTrial(current, record);
        saveSession(storage, current);
        sink?.enqueueTrial(current, record);
      }
    } finally {
      screen.dispose();
    }
    return current;
  }

  /**
   * Thanks (saving to the server first, if any), then `data-state="done"` and the redirect, if any;
   * `data-state="unsaved"` and no redirect when the server refused the answers.
   */
  async function finish(done: ResultsDocument): Promise<void> {
    const save = sink
      ? async (progress: (pending: number, lastError: string | null) => void) => {
          const stop = sink.watch?.(done, progress);
          try {
            await sink.complete(done);
            await sink.flush();
          } finally {
            stop?.();
          }
        }
      : null;
    const saved = await thanksScreen(root, protocol, done, save);
    root.dataset.state = saved ? 'done' : 'unsaved';
    const code = protocol.completion?.code;
    const redirect = protocol.completion?.redirectUrl;
    if (redirect && saved && (sink || settings.pilot))
      location.assign(redirect.replace('{code}', encodeURIComponent(code ?? '')));
  }
}

/**
 * The head catalogue (heads/heads.json next to the page), validated, when a protocol head samples it;
 * the protocol's samples are resolved at once so that a bad list or query is reported before consent.
 * @throws ProtocolError naming the catalogue or the head.
 */
export async function loadCatalogue(
  protocol: Protocol,
  fetchImpl: typeof fetch = fetch,
): Promise<Heads | undefined> {
  if (!sampledHeadNames(protocol).length) return undefined;
  const url = new URL(HEAD_CATALOGUE_URL, document.baseURI).href;
  const res = await fetchImpl(url);
  if (!res.ok)
    throw new ProtocolError(
      [
        `could not load the head catalogue ${HEAD_CATALOGUE_URL}: HTTP ${res.status} (heads ${sampledHeadNames(protocol).join(', ')} sample it)`,
      ],
      protocol.id,
    );
  let json: unknown;
  try {
    json = await res.json();
  } catch (err) {
    throw new ProtocolError([`${HEAD_CATALOGUE_URL} is not JSON: ${(err as Error).message}`], protocol.id);
  }
  const catalogue = parseHeadCatalogue(json, HEAD_CATALOGUE_URL);
  resolveHeadSamples(protocol, catalogue);
  return catalogue;
}

/**
 * Loads the head of every condition (each file once), by condition id, resolving URLs against the page,
 * with the protocol's `deformation` (sculpted: each head's companion file too).
 * @throws Error `head "<protocol head>" (<url>): <what is missing>`.
 */
async function loadHeads(
  protocol: Protocol,
  urls: ReadonlyMap<number, string>,
): Promise<Map<number, HeadRig>> {
  const deformation = protocol.deformation ?? 'regions';
  const names = new Map(protocol.conditions.map((c) => [c.id, c.head] as const));
  const files = new Map<string, Promise<HeadRig>>();
  for (const [id, url] of urls)
    if (!files.has(url))
      files.set(
        url,
        loadHead(new URL(url, document.baseURI).href, { deformation }).catch((err: unknown) => {
          throw new Error(`head "${names.get(id)}" (${url}): ${errorText(err)}`);
        }),
      );
  // Every file settles before anything is reported, so a second failing head is named too (and no
  // rejection is left unobserved).
  const settled = await Promise.allSettled([...files.values()]);
  const failures = settled.flatMap((s) => (s.status === 'rejected' ? [s.reason as unknown] : []));
  if (failures.length === 1) throw failures[0];
  if (failures.length) throw new AggregateError(failures, `${failures.length} heads could not be loaded`);
  const entries = await Promise.all([...urls].map(async ([id, url]) => [id, await files.get(url)!] as const));
  return new Map(entries);
}

function errorText(err: unknown): string {
  return err instanceof Error ? err.message : String(err);
}
