/**
 * `<emoface-head>`: an expressive, emotionally dynamic face as a custom element. This file is the
 * element's public face: attributes reflected to properties, methods, and the custom-element callbacks.
 * The rest lives beside it, one concept each: attribute parsing (attributes.ts), the shadow DOM
 * (shadow.ts), what the face shows frame by frame (face.ts, the emotion model is {@link EmotionModel}
 * from the engine), connection and head loading (lifecycle.ts), events (events.ts), and the page's
 * shared stage that draws every head with one WebGL renderer (stage.ts).
 */
import type { EmotionModel, Intensities, PAD } from '../engine/index.js';
import { DEFAULT_LIGHT, type Deformation, type LightPresetName, type ViewSpec } from '../render/index.js';
import {
  OBSERVED_ATTRIBUTES,
  faceLabel,
  formatMood,
  headUrl,
  parseDistance,
  parseDeformation,
  parseLight,
  parseMood,
  parseNumber,
  parseTiming,
  parseView,
} from './attributes.js';
import { asError, expressionEvent, type EmofaceHeadEventMap } from './events.js';
import { FaceState } from './face.js';
import { Lifecycle, prefersReducedMotion } from './lifecycle.js';
import { createShadow } from './shadow.js';

export type { EmofaceHeadEventMap, ExpressionEventDetail } from './events.js';

// Outside browsers (server-side rendering, node) the module still imports; the class is inert there.
const Base = (typeof HTMLElement === 'undefined' ? class {} : HTMLElement) as typeof HTMLElement;

let nextSeed = 1;

const FRONTAL: ViewSpec = { distance: 1, view: 'frontal' };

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
 * | `light` | light preset, `studio` or `flat` (docs/rendering.md) | `studio` |
 * | `deformation` | `regions` (falloff regions) or `sculpted` (sculpted face units; fetches `<head>.sculpted.glb`; docs/avatars.md) | `regions` |
 * | `seed` | seed of the idle motion | 1, 2, 3… in creation order |
 */
export class EmofaceHeadElement extends Base {
  /**
   * Base URL of the built-in heads (`male.glb`, `female.glb`) for elements without `heads-base`,
   * resolved against the document. Host the files from `emoface/heads/` there. Default `"heads/"`.
   */
  static headsBase = 'heads/';

  static readonly observedAttributes: readonly string[] = OBSERVED_ATTRIBUTES;

  /** Registers the element as `name` (default `emoface-head`) unless that name is taken. */
  static define(name = 'emoface-head'): void {
    if (typeof customElements !== 'undefined' && !customElements.get(name)) customElements.define(name, this);
  }

  readonly #face = new FaceState((e) => this.dispatchEvent(expressionEvent(e)));
  readonly #life: Lifecycle;
  #applying = false;
  readonly #autoSeed = nextSeed++;

  constructor() {
    super();
    this.#life = new Lifecycle({
      element: this,
      shadow: createShadow(this),
      headUrl: () => headUrl(this.head, this.headsBase ?? EmofaceHeadElement.headsBase, document.baseURI),
      deformation: () => this.deformation,
      camera: () => this.#safe(() => ({ distance: this.distance, view: this.view }), FRONTAL),
      background: () => this.background,
      light: () => this.#safe(() => this.light, DEFAULT_LIGHT),
      step: (dt) => this.#face.step(dt),
      pose: (head) => this.#face.pose(head),
      onMotionPreference: () => this.#makeIdle(),
    });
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
    if (value) this.#face.model.expressions.normalise(value); // throws naming the known ids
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

  /** Light preset: `studio` (portrait light with soft shadows) or `flat` (the original look). Default `studio`. */
  get light(): LightPresetName {
    return parseLight(this.getAttribute('light'));
  }
  set light(value: LightPresetName) {
    this.setAttribute('light', parseLight(value));
  }

  /**
   * How the head realises the feature field: `regions` (its falloff regions, the default) or `sculpted`
   * (MakeHuman's sculpted ARKit face units, from the head's `.sculpted.glb` companion, fetched only
   * then). See docs/avatars.md.
   */
  get deformation(): Deformation {
    return parseDeformation(this.getAttribute('deformation'));
  }
  set deformation(value: Deformation) {
    this.setAttribute('deformation', parseDeformation(value));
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
    return this.#face.model;
  }

  /** Resolves when the current head is loaded and shown; rejects when it cannot be. */
  get ready(): Promise<void> {
    return this.#life.ready;
  }

  /** The URL of the head being shown or loaded. */
  get headUrl(): string {
    return this.#life.url;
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
    return this.#face.trigger(label, intensity);
  }

  /** Sets the persistent pleasure-arousal-dominance state (each nominally in [−1, 1]); see docs/engine.md. */
  setPAD(pleasure: number, arousal: number, dominance: number): void {
    this.#face.model.setPAD(pleasure, arousal, dominance);
  }

  /** Adds a PAD impulse that follows the event envelope, e.g. `triggerPAD([0.4, 0.2, 0])`. */
  triggerPAD(impulse: PAD): void {
    this.#face.triggerPAD(impulse);
  }

  /**
   * Sets the mood baseline: `setMood({ sad: 0.4 })` or `setMood('sad', 0.4)`; ids not named go to 0.
   * Reflected to the `mood` attribute.
   */
  setMood(mood: Intensities | string, intensity = 1): void {
    this.#face.model.setMood(mood, intensity); // validates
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
    if (!this.hasAttribute('role')) this.setAttribute('role', 'img');
    this.#updateLabel();
    if (!this.#face.hasIdle) this.#makeIdle();
    this.#life.connect();
  }

  disconnectedCallback(): void {
    this.#life.disconnect();
  }

  attributeChangedCallback(name: string, old: string | null, value: string | null): void {
    if (old === value) return;
    try {
      switch (name) {
        case 'head':
        case 'heads-base':
        case 'deformation':
          if (this.#life.connected || this.#life.url) this.#life.load();
          this.#updateLabel();
          break;
        case 'expression':
        case 'intensity':
          this.#face.setExpression(this.expression, this.intensity);
          this.#updateLabel();
          break;
        case 'mood':
          if (!this.#applying) this.#face.model.setMood(parseMood(value));
          break;
        case 'mood-gain':
          this.#face.resetModel(this.moodGain, parseMood(this.getAttribute('mood')));
          break;
        case 'timing':
          this.#face.timing = parseTiming(value);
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
      this.#life.fail(asError(e));
    }
  }

  // --- internals ------------------------------------------------------------------------------

  #makeIdle(): void {
    this.#face.setIdle(this.idle ? { seed: this.seed, reduceMotion: prefersReducedMotion() } : null);
  }

  #updateLabel(): void {
    if (this.hasAttribute('aria-label') && !this.dataset.emofaceLabel) return;
    this.setAttribute('aria-label', faceLabel(this.head, this.expression));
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
}

declare global {
  interface HTMLElementTagNameMap {
    'emoface-head': EmofaceHeadElement;
  }
}
