import { EmofaceError } from './errors.js';
import { FIELD_LENGTH, createField, type FeatureField } from './features.js';
import { defaultExpressions, type ExpressionSet } from './expressions.js';
import { describeValue } from './validate.js';

/** Emotion intensities by expression id or alias, e.g. `{ joy: 0.3, angry: 0.3 }`. Each a gain ≥ 0. */
export type Intensities = Readonly<Record<string, number>>;

/** Options of {@link blend}. */
export interface BlendOptions {
  /** Blend as mood: the same sum, but the Jaw never moves (closed mouth, as in the paper). Default false. */
  readonly mood?: boolean;
  /** Which expressions the ids refer to. Default {@link defaultExpressions}. */
  readonly expressions?: ExpressionSet;
  /** Write into this field instead of a new one. It is overwritten, not added to. */
  readonly out?: FeatureField;
}

/**
 * The paper's additive blender: each feature's displacement is Σ over emotions of intensity × that
 * emotion's prototype vector (geometric intensity: doubling every intensity doubles every displacement).
 *
 * @returns a {@link FeatureField} (54 numbers, Table 1 frame `[z, x, y]`, metres).
 * @throws EmofaceError for an unknown id or an intensity that is negative, NaN or infinite.
 * @example blend({ joy: 0.5, angry: 0.5 }) // the same field as expression "evil" at 1
 */
export function blend(intensities: Intensities, options: BlendOptions = {}): FeatureField {
  const set = options.expressions ?? defaultExpressions;
  const out = options.out ?? createField();
  out.fill(0);
  for (const [name, w] of Object.entries(intensities)) {
    if (typeof w !== 'number' || !Number.isFinite(w) || w < 0) {
      throw new EmofaceError(
        `intensities.${name}`,
        w,
        `intensity of ${name} must be a finite number ≥ 0, got ${describeValue(w)}`,
      );
    }
    if (w === 0) {
      set.normalise(name);
      continue;
    }
    addScaled(out, set.field(name), w);
  }
  if (options.mood) zeroJaw(out);
  return out;
}

/** `out += gain × field`, in place (no allocation). */
export function addScaled(out: FeatureField, field: FeatureField, gain: number): void {
  for (let i = 0; i < FIELD_LENGTH; i++) out[i] = out[i]! + gain * field[i]!;
}

/** Sets the Jaw feature (index 0) to zero: mood is expressed with a closed mouth. */
export function zeroJaw(field: FeatureField): void {
  field[0] = 0;
  field[1] = 0;
  field[2] = 0;
}
