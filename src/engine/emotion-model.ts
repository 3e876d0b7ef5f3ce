import { addScaled, zeroJaw, type Intensities } from './blend.js';
import { EmofaceError } from './errors.js';
import { envelope, resolveTiming, totalDuration, type Timing } from './envelope.js';
import { defaultExpressions, type ExpressionSet } from './expressions.js';
import { createField, type FeatureField } from './features.js';
import { createPadMapping, requirePAD, type PAD, type PadMappingOptions } from './pad.js';
import { describeValue, requireFinite, requireNonNegative, requirePositive } from './validate.js';

/** Options of {@link EmotionModel}. */
export interface EmotionModelOptions {
  /** Expressions the labels refer to. Default {@link defaultExpressions}. */
  readonly expressions?: ExpressionSet;
  /** Default event timing in seconds. Default 0.4 / 0.3 / 0.3 (the paper). */
  readonly timing?: Partial<Timing>;
  /** Mood: time constant of the running average, seconds (default 10), and the gain it is shown with (default 1). */
  readonly mood?: { readonly timeConstant?: number; readonly gain?: number };
  /** Factor mode: PAD prototypes and activation radius. */
  readonly pad?: PadMappingOptions;
  /**
   * Longest sub-step (s) used to integrate the mood while a PAD impulse is active (the PAD → intensity
   * mapping is non-linear there). Default 1/240 s. Elsewhere the integration is exact for any step size.
   */
  readonly maxSubstep?: number;
}

/** Something that happened in the model, reported to {@link EmotionModel.subscribe} listeners. */
export interface EmotionModelEvent {
  /** `start` when an emotion is triggered; `end` when its decay reaches 0. */
  readonly type: 'start' | 'end';
  /** Canonical expression id. */
  readonly id: string;
  /** Model time of the event, seconds. */
  readonly time: number;
  /** Target intensity of the event that starts (`start`) or has just decayed to 0 (`end`), in [0, 1]. */
  readonly intensity: number;
}

interface Event {
  t0: number;
  target: number;
  start: number;
  timing: Timing;
  end: number;
}

interface Slot {
  readonly id: string;
  readonly field: FeatureField;
  readonly padIndex: number;
  event: Event | null;
  /** Current emotion intensity (categorical + factor), at the model's time. */
  value: number;
  /** `value` at the start of the current integration step. */
  prev: number;
  /** Running average of `value`. */
  average: number;
  /** Mood set with setMood, shown in addition to the running average. */
  baseline: number;
}

interface Impulse {
  readonly pad: PAD;
  readonly t0: number;
  readonly timing: Timing;
  readonly end: number;
}

/**
 * The paper's computational model of emotion (section 2): categorical events and/or a PAD factor
 * state drive emotion intensities; the mood is a running average of them; the face shows
 * emotions plus mood (mood with a closed jaw). The caller owns time: call {@link update} with the
 * elapsed seconds. Fully deterministic.
 *
 * **Events.** `trigger('joy', 0.3)` rises linearly to 0.3 over the onset, holds, and decays linearly to 0.
 * Different emotions overlap freely and add up in the face.
 *
 * **Re-trigger.** Triggering an emotion that is still active replaces its event: the new onset starts from
 * the emotion's current intensity and ramps linearly to the new target, then holds and decays as usual.
 * The intensity stays continuous and never exceeds the largest target; repeated triggers extend the peak.
 *
 * **Mood.** Each emotion's mood is an exponential running average of its intensity,
 * dm/dt = (e − m) / τ with τ = `mood.timeConstant` (default 10 s), shown as `baseline + gain × m`
 * (gain default 1; `setMood` sets the baseline). Once the emotions have decayed, the mood is what shows.
 * The average is integrated exactly over the piecewise-linear envelopes, so the result does not depend
 * on the frame rate.
 *
 * **Factor mode.** `setPAD(p, a, d)` sets a PAD state, `triggerPAD(impulse)` adds an impulse that follows the
 * event envelope; emotion intensities from the PAD state (see {@link padToIntensities}) add to the
 * categorical ones.
 */
export class EmotionModel {
  readonly #set: ExpressionSet;
  readonly #timing: Timing;
  readonly #tau: number;
  readonly #gain: number;
  readonly #maxSubstep: number;
  readonly #pad;
  readonly #padValues: Float64Array;
  readonly #slots: Slot[] = [];
  readonly #slotById = new Map<string, Slot>();
  readonly #listeners = new Set<(e: EmotionModelEvent) => void>();
  #impulses: Impulse[] = [];
  #base: [number, number, number] = [0, 0, 0];
  #time = 0;

  constructor(options: EmotionModelOptions = {}) {
    this.#set = options.expressions ?? defaultExpressions;
    this.#timing = resolveTiming(options.timing);
    this.#tau = requirePositive('mood.timeConstant', options.mood?.timeConstant ?? 10);
    this.#gain = requireNonNegative('mood.gain', options.mood?.gain ?? 1);
    this.#maxSubstep = requirePositive('maxSubstep', options.maxSubstep ?? 1 / 240);
    this.#pad = createPadMapping(options.pad);
    this.#padValues = new Float64Array(this.#pad.ids.length);
    for (const id of this.#pad.ids) this.#set.normalise(id);
    for (const id of this.#set.ids) this.#slot(id);
  }

  /** Model time in seconds since creation. */
  get time(): number {
    return this.#time;
  }

  /** The default timing of events (seconds). */
  get timing(): Timing {
    return this.#timing;
  }

  /** The expressions the model's labels refer to. */
  get expressions(): ExpressionSet {
    return this.#set;
  }

  /**
   * Triggers an emotion event now, e.g. `trigger('joy', 0.3)`.
   * @param label expression id or alias
   * @param intensity target intensity, a gain ≥ 0 (default 1; the paper's stimuli used 1.2 and 2.4)
   * @param options.timing per-event durations in seconds (defaults to the model's)
   * @returns the canonical id
   */
  trigger(label: string, intensity = 1, options: { readonly timing?: Partial<Timing> } = {}): string {
    const id = this.#set.normalise(label);
    requireNonNegative('intensity', intensity);
    const timing = options.timing ? resolveTiming({ ...this.#timing, ...options.timing }) : this.#timing;
    const slot = this.#slot(id);
    const current = slot.event
      ? envelope(this.#time - slot.event.t0, slot.event.target, slot.event.timing, slot.event.start)
      : 0;
    slot.event = {
      t0: this.#time,
      target: intensity,
      start: current,
      timing,
      end: this.#time + totalDuration(timing),
    };
    this.#emit({ type: 'start', id, time: this.#time, intensity });
    return id;
  }

  /**
   * Sets the persistent PAD state (factor mode). Each component nominally in [−1, 1]; not clamped.
   */
  setPAD(pleasure: number, arousal: number, dominance: number): void {
    const pad = requirePAD('pad', [pleasure, arousal, dominance]);
    this.#base = [pad[0], pad[1], pad[2]];
    this.#refresh();
  }

  /** The current PAD state: the persistent state plus active impulses. */
  get pad(): PAD {
    return this.#effectivePad(this.#time);
  }

  /**
   * Adds a PAD impulse now: the state moves by `impulse × envelope(t)`, with the event timing
   * (onset / hold / decay), then returns.
   */
  triggerPAD(impulse: PAD, options: { readonly timing?: Partial<Timing> } = {}): void {
    const pad = requirePAD('impulse', impulse);
    const timing = options.timing ? resolveTiming({ ...this.#timing, ...options.timing }) : this.#timing;
    this.#impulses.push({ pad, t0: this.#time, timing, end: this.#time + totalDuration(timing) });
  }

  /**
   * Sets the mood baseline, e.g. `setMood({ sad: 0.5 })` or `setMood('sad', 0.5)`; ids not named go to 0.
   * The running average of emotions is shown on top of it.
   */
  setMood(mood: Intensities | string, intensity = 1): void {
    const entries = typeof mood === 'string' ? [[mood, intensity] as const] : Object.entries(mood);
    const next = new Map<Slot, number>();
    for (const [name, value] of entries) {
      const id = this.#set.normalise(name);
      next.set(this.#slot(id), requireNonNegative(`mood.${id}`, value));
    }
    for (const slot of this.#slots) slot.baseline = next.get(slot) ?? 0;
  }

  /**
   * Advances the model clock by `dt` seconds and integrates the mood.
   * @throws EmofaceError when dt is negative, NaN or infinite.
   */
  update(dt: number): void {
    requireNonNegative('dt', dt);
    const end = this.#time + dt;
    while (this.#time < end) {
      let next = end;
      for (const s of this.#slots) {
        const ev = s.event;
        if (!ev) continue;
        // The envelope's breakpoints (end of onset, end of hold, end), without allocating.
        const b1 = ev.t0 + ev.timing.onset;
        const b2 = b1 + ev.timing.hold;
        if (b1 > this.#time && b1 < next) next = b1;
        if (b2 > this.#time && b2 < next) next = b2;
        if (ev.end > this.#time && ev.end < next) next = ev.end;
      }
      for (const im of this.#impulses) {
        if (im.end > this.#time) next = Math.min(next, this.#time + this.#maxSubstep, im.end);
      }
      this.#step(next - this.#time);
      this.#time = next;
      this.#retire();
    }
  }

  /** Advances the clock to absolute model time `t` seconds (≥ the current time). */
  advanceTo(t: number): void {
    requireFinite('t', t);
    if (t < this.#time) {
      throw new EmofaceError(
        't',
        t,
        `advanceTo(t) cannot go back in time: t = ${t} < current time ${this.#time}`,
      );
    }
    this.update(t - this.#time);
  }

  /** Current intensity of one emotion (categorical + factor). */
  emotion(label: string): number {
    return this.#slotById.get(this.#set.normalise(label))?.value ?? 0;
  }

  /** Current emotion intensities of every expression in the set, by canonical id. */
  emotions(): Record<string, number> {
    return Object.fromEntries(this.#slots.map((s) => [s.id, s.value]));
  }

  /** Current mood per expression: baseline + gain × running average. */
  mood(): Record<string, number> {
    return Object.fromEntries(this.#slots.map((s) => [s.id, s.baseline + this.#gain * s.average]));
  }

  /** Ids whose categorical event has not finished yet. */
  active(): string[] {
    return this.#slots.filter((s) => s.event).map((s) => s.id);
  }

  /**
   * The face now: blend(emotions) + blend(mood) with the mood's Jaw left out, as a
   * {@link FeatureField} (Table 1 frame, metres). Writes into `out` when given (no allocation).
   */
  field(out: FeatureField = createField()): FeatureField {
    out.fill(0);
    const mood = this.#moodScratch;
    mood.fill(0);
    for (const s of this.#slots) {
      if (s.value !== 0) addScaled(out, s.field, s.value);
      const m = s.baseline + this.#gain * s.average;
      if (m !== 0) addScaled(mood, s.field, m);
    }
    zeroJaw(mood);
    addScaled(out, mood, 1);
    return out;
  }

  /** Calls `listener` on every start and end of an emotion event. Returns an unsubscribe function. */
  subscribe(listener: (event: EmotionModelEvent) => void): () => void {
    if (typeof listener !== 'function')
      throw new EmofaceError(
        'listener',
        listener,
        `listener must be a function, got ${describeValue(listener)}`,
      );
    this.#listeners.add(listener);
    return () => this.#listeners.delete(listener);
  }

  readonly #moodScratch = createField();

  #slot(id: string): Slot {
    let slot = this.#slotById.get(id);
    if (!slot) {
      slot = {
        id,
        field: this.#set.field(id),
        padIndex: this.#pad.ids.indexOf(id),
        event: null,
        value: 0,
        prev: 0,
        average: 0,
        baseline: 0,
      };
      this.#slots.push(slot);
      this.#slotById.set(id, slot);
    }
    return slot;
  }

  #effectivePad(t: number): PAD {
    let [p, a, d] = this.#base;
    for (const im of this.#impulses) {
      const k = envelope(t - im.t0, 1, im.timing);
      p += k * im.pad[0];
      a += k * im.pad[1];
      d += k * im.pad[2];
    }
    return [p, a, d];
  }

  /** Emotion intensities at time t into each slot's `value`. */
  #evaluate(t: number): void {
    const [p, a, d] = this.#effectivePad(t);
    this.#pad.evaluate(p, a, d, this.#padValues);
    for (const s of this.#slots) {
      const ev = s.event;
      const cat = ev ? envelope(t - ev.t0, ev.target, ev.timing, ev.start) : 0;
      s.value = cat + (s.padIndex >= 0 ? this.#padValues[s.padIndex]! : 0);
    }
  }

  #refresh(): void {
    this.#evaluate(this.#time);
  }

  /** One linear segment of length h: exact exponential average of a linear input. */
  #step(h: number): void {
    if (h <= 0) return;
    const tau = this.#tau;
    const decay = Math.exp(-h / tau);
    for (const s of this.#slots) s.prev = s.value;
    this.#evaluate(this.#time + h);
    for (const s of this.#slots) {
      const k = (s.value - s.prev) / h;
      s.average = s.value - tau * k + (s.average - s.prev + tau * k) * decay;
    }
  }

  #retire(): void {
    for (const s of this.#slots) {
      if (s.event && this.#time >= s.event.end) {
        const { target } = s.event;
        s.event = null;
        this.#emit({ type: 'end', id: s.id, time: this.#time, intensity: target });
      }
    }
    if (this.#impulses.length) this.#impulses = this.#impulses.filter((im) => im.end > this.#time);
    this.#refresh();
  }

  #emit(event: EmotionModelEvent): void {
    for (const l of this.#listeners) l(event);
  }
}
