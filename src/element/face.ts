/**
 * What one `<emoface-head>` shows, frame by frame: its {@link EmotionModel}, an optional sustained
 * expression, and idle motion, advanced by the stage's clock and written into a (shared) head rig.
 * Holds no DOM; the element owns the attributes and feeds their parsed values in.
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
import { applyFeatureDisplacements, applyIdle, type HeadRig } from '../render/index.js';

/** Idle motion settings: see {@link FaceState.setIdle}. */
export interface IdleSettings {
  /** Seed of the blinks, glances and head motion. */
  readonly seed: number;
  /** Under prefers-reduced-motion only blinks remain: no gaze shifts, no head motion. */
  readonly reduceMotion: boolean;
}

/** The face's state: model, sustained expression, idle motion and its own clock (seconds). */
export class FaceState {
  #model: EmotionModel;
  #unsubscribe: () => void;
  readonly #onEvent: (e: EmotionModelEvent) => void;
  #idle: Idle | null = null;
  #idleState: IdleState = IDLE_REST;
  #clock = 0;
  readonly #field: FeatureField = createField();
  #expression: { field: FeatureField; gain: number } | null = null;

  /** Event durations for {@link trigger} and {@link triggerPAD}; undefined for the model's default. */
  timing: Timing | undefined;

  /** @param onEvent called with each start and end of an emotion event, whichever model is current */
  constructor(onEvent: (e: EmotionModelEvent) => void) {
    this.#onEvent = onEvent;
    this.#model = new EmotionModel();
    this.#unsubscribe = this.#model.subscribe(onEvent);
  }

  /** The current model (replaced by {@link resetModel}). */
  get model(): EmotionModel {
    return this.#model;
  }

  /** True while idle motion is on. */
  get hasIdle(): boolean {
    return this.#idle !== null;
  }

  /** Replaces the model by a fresh one with running-average mood gain `moodGain` and baseline `mood`. */
  resetModel(moodGain: number, mood: Intensities): void {
    this.#unsubscribe();
    this.#model = new EmotionModel({ mood: { gain: moodGain } });
    this.#unsubscribe = this.#model.subscribe(this.#onEvent);
    this.#model.setMood(mood);
  }

  /**
   * Sets the sustained expression, added on top of the model's field with gain `gain`; null for none.
   * @throws EmofaceError for an unknown id
   */
  setExpression(id: string | null, gain: number): void {
    this.#expression = id ? { field: this.#model.expressions.field(id), gain } : null;
  }

  /** Turns idle motion on with `settings`, or off with null. */
  setIdle(settings: IdleSettings | null): void {
    if (!settings) {
      this.#idle = null;
      return;
    }
    const still = settings.reduceMotion;
    this.#idle = createIdle({ seed: settings.seed, blink: true, gaze: !still, head: !still });
  }

  /** Triggers an emotion event with {@link timing}; returns the canonical id. */
  trigger(label: string, intensity: number): string {
    return this.#model.trigger(label, intensity, this.timing ? { timing: this.timing } : {});
  }

  /** Adds a PAD impulse that follows the event envelope ({@link timing}). */
  triggerPAD(impulse: PAD): void {
    this.#model.triggerPAD(impulse, this.timing ? { timing: this.timing } : {});
  }

  /** Advances the model, the clock and the idle motion by `dt` seconds. */
  step(dt: number): void {
    this.#model.update(dt);
    this.#clock += dt;
    this.#model.field(this.#field);
    if (this.#expression) addScaled(this.#field, this.#expression.field, this.#expression.gain);
    this.#idleState = this.#idle ? this.#idle.sample(this.#clock) : IDLE_REST;
  }

  /** Writes the current state into `head` (the rig may be shared with other elements). */
  pose(head: HeadRig): void {
    applyFeatureDisplacements(head, this.#field);
    applyIdle(head, this.#idleState);
  }
}
