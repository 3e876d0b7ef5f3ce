/**
 * `<emoface-head>`: an expressive, emotionally dynamic face as a custom element. Attributes reflect to
 * properties; the emotion model is {@link EmotionModel} from the engine; drawing goes through the page's
 * shared stage (one WebGL renderer for all heads, see stage.ts).
 */
import {
  EmotionModel,
  IDLE_REST,
  addScaled,
  createField,
  createIdle,
  type EmotionModelEvent,
  type FeatureField,
  type Idle,
  type IdleState,
  type Intensities,
  type PAD,
  type Timing,
} from '../engine/index.js';
import { applyFeatureDisplacements, applyIdle, type HeadRig, type ViewSpec } from '../render/index.js';
import {
  formatMood,
  headUrl,
  parseDistance,
  parseMood,
  parseNumber,
  parseTiming,
  parseView,
} from './attributes.js';
import { loadSharedHead, stage, type StageView } from './stage.js';

/** `detail` of the `expressionstart` and `expressionend` events. */
export interface ExpressionEventDetail {
  /** Canonical expression id, e.g. `joy`. */
  readonly id: string;
  /** Target intensity of the event (a gain ≥ 0). */
  readonly intensity: number;
  /** The element's model time, seconds since it was connected. */
  readonly time: number;
}

/** Events dispatched by `<emoface-head>` (all bubble and cross shadow roots). */
export interface EmofaceHeadEventMap {
  /** An emotion event started: `trigger()`, a PAD impulse does not count. */
  expressionstart: CustomEvent<ExpressionEventDetail>;
  /** An emotion event's decay reached 0. */
  expressionend: CustomEvent<ExpressionEventDetail>;
  /** The head is loaded and shown. */
  load: CustomEvent<{ readonly url: string }>;
  /** The head could not be loaded, WebGL is missing, or an attribute value is invalid. */
  error: CustomEvent<{ readonly error: Error }>;
}

const OBSERVED = [
  'head',
  'heads-base',
  'expression',
  'intensity',
  'mood',
  'mood-gain',
  'idle',
  'timing',
  'view',
  'distance',
  'background',
  'seed',
] as const;

// Outside browsers (server-side rendering, node) the module still imports; the class is inert there.
const Base = (typeof HTMLElement === 'undefined' ? class {} : HTMLElement) as typeof HTMLElement;

const STYLE = `
:host { display: inline-block; position: relative; width: 300px; height: 300px; contain: content; }
:host([hidden]) { display: none; }
canvas { display: block; width: 100%; height: 100%; }
p { position: absolute; inset: auto 0 0 0; margin: 0; padding: 0.25em 0.5em; font: 12px system-ui, sans-serif;
    color: #fff; background: rgb(0 0 0 / 0.55); }
p:empty { display: none; }
`;

let sheet: CSSStyleSheet | null = null;

/**
 * Styles the shadow root with one constructed stylesheet shared by every element: unlike a `<style>`
 * element it is allowed under a strict Content-Security-Policy (`style-src 'self'`, as the app's server
 * sends). Falls back to `<style>` where constructed stylesheets are missing.
 */
function adoptStyle(root: ShadowRoot): void {
  if (
    'adoptedStyleSheets' in root &&
    typeof CSSStyleSheet === 'function' &&
    'replaceSync' in CSSStyleSheet.prototype
  ) {
    if (!sheet) {
      sheet = new CSSStyleSheet();
      sheet.replaceSync(STYLE);
    }
    root.adoptedStyleSheets = [sheet];
    return;
  }
  const style = document.createElement('style');
  style.textContent = STYLE;
  root.append(style);
}

let nextSeed = 1;
let reducedMotion: MediaQueryList | null = null;

/**
 * An expressive face. `<emoface-head head="male" expression="joy" intensity="1.2" mood="sad 0.2" idle>`.
 *
 * | attribute (property) | meaning | default |
 * |---|---|---|
 * | `head` | `male`, `female`, or the URL of a rigged .glb | `male` |
 * | `heads-base` (`headsBase`) | where `male.glb`/`female.glb` are hosted | {@link EmofaceHeadElement.headsBase} |
 * | `expression` | a sustained expression id (`joy`, `evil`…) | none |
 * | `intensity` | its gain | 1 |
 * | `mood` | mood baseline, `"sad 0.4, joy 0.1"` | none |
 * | `mood-gain` (`moodGain`) | gain of the running-average mood; setting it resets the model | 1 |
 * | `idle` | blinks, gaze shifts, head motion (boolean) | off |
 * | `timing` | event durations `"onset hold decay"`, seconds | `"0.4 0.3 0.3"` |
 * | `view` | `frontal` or `lateral` | frontal |
 * | `distance` | camera distance, metres | 1 |
 * | `background` | CSS colour | `#808080` |
 * | `seed` | seed of the idle motion | 1, 2, 3… in creation order |
 */
export class EmofaceHeadElement extends Base {
  /**
   * Base URL of the built-in heads (`male.glb`, `female.glb`) for elements without `heads-base`,
   * resolved against the document. Host the files from `emoface/heads/` there. Default `"heads/"`.
   */
  static headsBase = 'heads/';

  static readonly observedAttributes: readonly string[] = OBSERVED;

  /** Registers the element as `name` (default `emoface-head`) unless that name is taken. */
  static define(name = 'emoface-head'): void {
    if (typeof customElements !== 'undefined' && !customElements.get(name)) customElements.define(name, this);
  }

  #model: EmotionModel;
  #unsubscribe: () => void;
  #idle: Idle | null = null;
  #idleState: IdleState = IDLE_REST;
  #clock = 0;
  readonly #field: FeatureField = createField();
  #expression: { field: FeatureField; gain: number } | null = null;
  #timing: Timing | undefined;
  #head: HeadRig | null = null;
  #url = '';
  #ready!: Promise<void>;
  #settle: { resolve: () => void; reject: (e: Error) => void } | null = null;
  #visible = true;
  #connected = false;
  #canvas: HTMLCanvasElement;
  #status: HTMLParagraphElement;
  #resize: ResizeObserver | null = null;
  #intersect: IntersectionObserver | null = null;
  #view: StageView;
  #applying = false;
  readonly #autoSeed = nextSeed++;

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    this.#canvas = document.createElement('canvas');
    this.#canvas.setAttribute('part', 'canvas');
    this.#status = document.createElement('p');
    this.#status.setAttribute('role', 'status');
    this.#status.setAttribute('part', 'status');
    adoptStyle(root);
    root.append(this.#canvas, this.#status);
    this.#model = new EmotionModel();
    this.#unsubscribe = this.#model.subscribe(this.#onModelEvent);
    this.#newReady();
    // eslint-disable-next-line @typescript-eslint/no-this-alias
    const self = this;
    this.#view = {
      canvas: this.#canvas,
      get visible() {
        return self.#visible;
      },
      get head() {
        return self.#head;
      },
      get view(): ViewSpec {
        return self.#safe(() => ({ distance: self.distance, view: self.view }), {
          distance: 1,
          view: 'frontal',
        });
      },
      get background() {
        return self.background;
      },
      step: (dt) => this.#step(dt),
      pose: (head) => {
        applyFeatureDisplacements(head, this.#field);
        applyIdle(head, this.#idleState);
      },
      fail: (error) => this.#fail(error),
    };
  }

  // --- properties reflecting attributes -------------------------------------------------------

  /** `male`, `female` or the URL of a rigged .glb (section "Bring your own head" of docs/embedding.md). */
  get head(): string {
    return this.getAttribute('head') ?? 'male';
  }
  set head(value: string) {
    this.setAttribute('head', value);
  }

  /** Base URL of the built-in heads; null falls back to {@link EmofaceHeadElement.headsBase}. */
  get headsBase(): string | null {
    return this.getAttribute('heads-base');
  }
  set headsBase(value: string | null) {
    this.#reflect('heads-base', value);
  }

  /** The sustained expression (an expression id or alias), or null for none. */
  get expression(): string | null {
    return this.getAttribute('expression') || null;
  }
  set expression(value: string | null) {
    if (value) this.#model.expressions.normalise(value); // throws naming the known ids
    this.#reflect('expression', value);
  }

  /** Gain of {@link expression}, ≥ 0. Default 1. */
  get intensity(): number {
    return parseNumber('intensity', this.getAttribute('intensity'), 1, 0);
  }
  set intensity(value: number) {
    this.setAttribute('intensity', String(parseNumber('intensity', String(value), 1, 0)));
  }

  /** The mood baseline as written in the attribute, e.g. `"sad 0.4, joy 0.1"`. See {@link setMood}. */
  get mood(): string {
    return this.getAttribute('mood') ?? '';
  }
  set mood(value: string) {
    this.setMood(parseMood(value));
  }

  /** Gain of the running-average mood (web agents may raise it, e.g. 5). Changing it resets the model. */
  get moodGain(): number {
    return parseNumber('mood-gain', this.getAttribute('mood-gain'), 1, 0);
  }
  set moodGain(value: number) {
    this.setAttribute('mood-gain', String(parseNumber('mood-gain', String(value), 1, 0)));
  }

  /** Idle motion: blinks, gaze shifts and head motion (gaze and head stay still under prefers-reduced-motion). */
  get idle(): boolean {
    return this.hasAttribute('idle');
  }
  set idle(value: boolean) {
    this.toggleAttribute('idle', Boolean(value));
  }

  /** Event durations `"onset hold decay"` in seconds; empty for the paper's 0.4 / 0.3 / 0.3. */
  get timing(): string {
    return this.getAttribute('timing') ?? '';
  }
  set timing(value: string) {
    parseTiming(value);
    this.#reflect('timing', value || null);
  }

  /** Camera preset: `frontal` or `lateral` (camera on the character's left). */
  get view(): 'frontal' | 'lateral' {
    return parseView(this.getAttribute('view'));
  }
  set view(value: 'frontal' | 'lateral') {
    this.setAttribute('view', parseView(value));
  }

  /** Camera distance in metres (> 0). Default 1. */
  get distance(): number {
    return parseDistance(this.getAttribute('distance'));
  }
  set distance(value: number) {
    this.setAttribute('distance', String(parseDistance(String(value))));
  }

  /** Background CSS colour. Default `#808080`. */
  get background(): string {
    return this.getAttribute('background') || '#808080';
  }
  set background(value: string) {
    this.#reflect('background', value || null);
  }

  /** Seed of the idle motion (same seed, same blinks and glances). */
  get seed(): number {
    return parseNumber('seed', this.getAttribute('seed'), this.#autoSeed);
  }
  set seed(value: number) {
    this.setAttribute('seed', String(parseNumber('seed', String(value), 0)));
  }

  // --- methods --------------------------------------------------------------------------------

  /** The element's emotion model (read `emotions()`, `mood()`, `subscribe()`…). Replaced when `mood-gain` changes. */
  get model(): EmotionModel {
    return this.#model;
  }

  /** Resolves when the current head is loaded and shown; rejects when it cannot be. */
  get ready(): Promise<void> {
    return this.#ready;
  }

  /** The URL of the head being shown or loaded. */
  get headUrl(): string {
    return this.#url;
  }

  /**
   * Triggers an emotion event, e.g. `trigger('joy', 0.3)`: onset, hold, decay (the `timing` attribute),
   * then it lives on in the mood. Fires `expressionstart` now and `expressionend` when it has decayed.
   * @param label expression id or alias
   * @param intensity a gain ≥ 0, default 1
   * @returns the canonical id
   * @throws EmofaceError for an unknown label or a bad intensity
   */
  trigger(label: string, intensity = 1): string {
    return this.#model.trigger(label, intensity, this.#timing ? { timing: this.#timing } : {});
  }

  /** Sets the persistent pleasure-arousal-dominance state (each nominally in [−1, 1]); see docs/engine.md. */
  setPAD(pleasure: number, arousal: number, dominance: number): void {
    this.#model.setPAD(pleasure, arousal, dominance);
  }

  /** Adds a PAD impulse that follows the event envelope, e.g. `triggerPAD([0.4, 0.2, 0])`. */
  triggerPAD(impulse: PAD): void {
    this.#model.triggerPAD(impulse, this.#timing ? { timing: this.#timing } : {});
  }

  /**
   * Sets the mood baseline: `setMood({ sad: 0.4 })` or `setMood('sad', 0.4)`; ids not named go to 0.
   * Reflected to the `mood` attribute.
   */
  setMood(mood: Intensities | string, intensity = 1): void {
    this.#model.setMood(mood, intensity); // validates
    const record = typeof mood === 'string' ? { [mood]: intensity } : mood;
    this.#applying = true;
    try {
      this.#reflect('mood', formatMood(record) || null);
    } finally {
      this.#applying = false;
    }
  }

  /** Typed listeners for the element's own events (`e.detail` is typed); others as on any element. */
  override addEventListener<K extends keyof EmofaceHeadEventMap>(
    type: K,
    listener: (this: EmofaceHeadElement, event: EmofaceHeadEventMap[K]) => unknown,
    options?: boolean | AddEventListenerOptions,
  ): void;
  override addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void;
  override addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void {
    super.addEventListener(type, listener, options);
  }

  override removeEventListener<K extends keyof EmofaceHeadEventMap>(
    type: K,
    listener: (this: EmofaceHeadElement, event: EmofaceHeadEventMap[K]) => unknown,
    options?: boolean | EventListenerOptions,
  ): void;
  override removeEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | EventListenerOptions,
  ): void;
  override removeEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | EventListenerOptions,
  ): void {
    super.removeEventListener(type, listener, options);
  }

  // --- lifecycle ------------------------------------------------------------------------------

  connectedCallback(): void {
    this.#connected = true;
    if (!this.hasAttribute('role')) this.setAttribute('role', 'img');
    this.#updateLabel();
    if (!this.#idle) this.#makeIdle();
    reducedMotion ??=
      typeof matchMedia === 'function' ? matchMedia('(prefers-reduced-motion: reduce)') : null;
    reducedMotion?.addEventListener('change', this.#onMotionPreference);
    this.#resize = new ResizeObserver(() => this.#fit());
    this.#resize.observe(this);
    this.#intersect = new IntersectionObserver((entries) => {
      for (const e of entries) this.#visible = e.isIntersecting;
    });
    this.#intersect.observe(this);
    this.#fit();
    if (!this.#url) this.#loadHead();
    stage().add(this.#view);
  }

  disconnectedCallback(): void {
    this.#connected = false;
    stage().remove(this.#view);
    this.#resize?.disconnect();
    this.#intersect?.disconnect();
    this.#resize = this.#intersect = null;
    reducedMotion?.removeEventListener('change', this.#onMotionPreference);
  }

  attributeChangedCallback(name: string, old: string | null, value: string | null): void {
    if (old === value) return;
    try {
      switch (name) {
        case 'head':
        case 'heads-base':
          if (this.#connected || this.#url) this.#loadHead();
          this.#updateLabel();
          break;
        case 'expression':
        case 'intensity':
          this.#updateExpression();
          this.#updateLabel();
          break;
        case 'mood':
          if (!this.#applying) this.#model.setMood(parseMood(value));
          break;
        case 'mood-gain':
          this.#resetModel();
          break;
        case 'timing':
          this.#timing = parseTiming(value);
          break;
        case 'idle':
        case 'seed':
          this.#makeIdle();
          break;
        case 'view':
        case 'distance':
          void this.view;
          void this.distance; // validate now, not at draw time
          break;
      }
    } catch (e) {
      this.#fail(e instanceof Error ? e : new Error(String(e)));
    }
  }

  // --- internals ------------------------------------------------------------------------------

  #step(dt: number): void {
    this.#model.update(dt);
    this.#clock += dt;
    this.#model.field(this.#field);
    if (this.#expression) addScaled(this.#field, this.#expression.field, this.#expression.gain);
    this.#idleState = this.#idle ? this.#idle.sample(this.#clock) : IDLE_REST;
  }

  #fit(): void {
    const r = this.getBoundingClientRect();
    const dpr = typeof devicePixelRatio === 'number' ? devicePixelRatio : 1;
    const w = Math.max(1, Math.round(r.width * dpr));
    const h = Math.max(1, Math.round(r.height * dpr));
    if (this.#canvas.width !== w || this.#canvas.height !== h) {
      this.#canvas.width = w;
      this.#canvas.height = h;
      if (this.#head) stage().draw();
    }
  }

  #loadHead(): void {
    let url: string;
    try {
      url = headUrl(this.head, this.headsBase ?? EmofaceHeadElement.headsBase, document.baseURI);
    } catch (e) {
      this.#fail(e instanceof Error ? e : new Error(String(e)));
      return;
    }
    if (url === this.#url) return;
    this.#url = url;
    if (this.#head || !this.#settle) this.#newReady();
    this.#status.textContent = 'Loading head…';
    loadSharedHead(url).then(
      (head) => {
        if (url !== this.#url) return;
        this.#head = head;
        this.#status.textContent = '';
        if (this.#connected) stage().draw();
        this.#settle?.resolve();
        this.#settle = null;
        this.dispatchEvent(new CustomEvent('load', { detail: { url } }));
      },
      (e: unknown) => {
        if (url !== this.#url) return;
        this.#fail(e instanceof Error ? e : new Error(String(e)));
      },
    );
  }

  #newReady(): void {
    this.#ready = new Promise<void>((resolve, reject) => (this.#settle = { resolve, reject }));
    this.#ready.catch(() => {}); // reported through the error event; awaiting callers still see it
  }

  #fail(error: Error): void {
    this.#status.textContent = error.message;
    this.#settle?.reject(error);
    this.#settle = null;
    console.error(error);
    this.dispatchEvent(new CustomEvent('error', { detail: { error } }));
  }

  #updateExpression(): void {
    const id = this.expression;
    this.#expression = id ? { field: this.#model.expressions.field(id), gain: this.intensity } : null;
  }

  #resetModel(): void {
    this.#unsubscribe();
    this.#model = new EmotionModel({ mood: { gain: this.moodGain } });
    this.#unsubscribe = this.#model.subscribe(this.#onModelEvent);
    this.#model.setMood(parseMood(this.getAttribute('mood')));
  }

  #makeIdle(): void {
    if (!this.idle) {
      this.#idle = null;
      return;
    }
    const reduce = reducedMotion?.matches ?? false;
    // Under prefers-reduced-motion only blinks remain: no gaze shifts, no head motion.
    this.#idle = createIdle({ seed: this.seed, blink: true, gaze: !reduce, head: !reduce });
  }

  #updateLabel(): void {
    if (this.hasAttribute('aria-label') && !this.dataset.emofaceLabel) return;
    const expr = this.expression ? `, ${this.expression}` : '';
    const head = this.head === 'male' || this.head === 'female' ? `${this.head} ` : '';
    this.setAttribute('aria-label', `${head}face${expr}`);
    this.dataset.emofaceLabel = 'auto';
  }

  /** A value read every frame: an invalid attribute was reported when it was set, so fall back quietly here. */
  #safe<T>(read: () => T, fallback: T): T {
    try {
      return read();
    } catch {
      return fallback;
    }
  }

  #reflect(name: string, value: string | null): void {
    if (value === null) this.removeAttribute(name);
    else this.setAttribute(name, value);
  }

  readonly #onMotionPreference = (): void => this.#makeIdle();

  readonly #onModelEvent = (e: EmotionModelEvent): void => {
    const type = e.type === 'start' ? 'expressionstart' : 'expressionend';
    const detail: ExpressionEventDetail = { id: e.id, intensity: e.intensity, time: e.time };
    this.dispatchEvent(new CustomEvent(type, { detail, bubbles: true, composed: true }));
  };
}

declare global {
  interface HTMLElementTagNameMap {
    'emoface-head': EmofaceHeadElement;
  }
}
