import { EmofaceError } from './errors.js';
import {
  FEATURES,
  FIELD_LENGTH,
  createField,
  fieldToRecord,
  isFeatureName,
  type FeatureField,
  type FeatureName,
  type Vec3,
} from './features.js';
import { table1Field, type Table1Prototype } from './prototypes.js';
import { describeValue, requireFinite, requireNonNegative } from './validate.js';

/** The six basic expressions, by the paper's rating labels. */
export const BASIC_EXPRESSIONS = Object.freeze([
  'joy',
  'sad',
  'angry',
  'surprised',
  'disgusted',
  'afraid',
] as const);

/** The four blends the paper evaluated. */
export const BLENDED_EXPRESSIONS = Object.freeze(['enthusiastic', 'furious', 'frustrated', 'evil'] as const);

/** The paper's ten expressions, which are also its ten rating labels, in the paper's order. */
export const EXPRESSION_IDS = Object.freeze([...BASIC_EXPRESSIONS, ...BLENDED_EXPRESSIONS] as const);

/** A basic expression id. */
export type BasicExpressionId = (typeof BASIC_EXPRESSIONS)[number];
/** One of the paper's ten expression ids. */
export type ExpressionId = (typeof EXPRESSION_IDS)[number];

/** Which Table 1 column each basic expression is. */
export const BASIC_TO_TABLE1: Readonly<Record<BasicExpressionId, Table1Prototype>> = Object.freeze({
  joy: 'happy',
  sad: 'sad',
  angry: 'angry',
  surprised: 'surprise',
  disgusted: 'disgust',
  afraid: 'fear',
});

/** The paper's blends as weights over basic expressions (e.g. evil = ½ joy + ½ angry). */
export const BLEND_WEIGHTS: Readonly<
  Record<(typeof BLENDED_EXPRESSIONS)[number], Readonly<Partial<Record<BasicExpressionId, number>>>>
> = Object.freeze({
  enthusiastic: Object.freeze({ joy: 0.5, surprised: 0.5 }),
  furious: Object.freeze({ angry: 0.5, surprised: 0.5 }),
  frustrated: Object.freeze({ sad: 0.5, angry: 0.5 }),
  evil: Object.freeze({ joy: 0.5, angry: 0.5 }),
});

/**
 * Accepted aliases, normalised to canonical ids (case-insensitive). Table 1's column names are included.
 */
export const EXPRESSION_ALIASES: Readonly<Record<string, ExpressionId>> = Object.freeze({
  happy: 'joy',
  happiness: 'joy',
  sadness: 'sad',
  anger: 'angry',
  surprise: 'surprised',
  disgust: 'disgusted',
  fear: 'afraid',
  fearful: 'afraid',
  scared: 'afraid',
});

/** A user-defined expression: weights over already registered expressions, or raw per-feature vectors. */
export type ExpressionDefinition =
  | { readonly weights: Readonly<Record<string, number>> }
  | { readonly features: Readonly<Partial<Record<FeatureName, Vec3>>> };

const ID_PATTERN = /^[a-z][a-z0-9_-]*$/;

/**
 * A set of named expressions, each a fixed {@link FeatureField} at intensity 1 (Table 1 frame, metres).
 * {@link createExpressionSet} gives one holding the paper's ten; register your own with
 * {@link ExpressionSet.register}. Sets are independent of each other.
 */
export class ExpressionSet {
  readonly #fields = new Map<string, FeatureField>();
  readonly #aliases = new Map<string, string>();

  /** All registered ids, in registration order (the paper's ten first). */
  get ids(): readonly string[] {
    return [...this.#fields.keys()];
  }

  /** Whether `name` (an id or alias, any case) is known. */
  has(name: string): boolean {
    return this.#resolve(name) !== undefined;
  }

  /**
   * The canonical id for an id or alias (case-insensitive, surrounding spaces ignored).
   * @throws EmofaceError naming the value and the allowed ids when it is unknown.
   */
  normalise(name: unknown): string {
    if (typeof name !== 'string') {
      throw new EmofaceError(
        'expression',
        name,
        `expression must be a string, got ${describeValue(name)}; allowed: ${this.ids.join(', ')}`,
      );
    }
    const id = this.#resolve(name);
    if (id === undefined) {
      throw new EmofaceError(
        'expression',
        name,
        `unknown expression ${describeValue(name)}; allowed: ${this.ids.join(', ')} (aliases: ${[...this.#aliases.keys()].join(', ')})`,
      );
    }
    return id;
  }

  /**
   * The expression's field at intensity 1 (read-only view; do not modify).
   * @throws EmofaceError for an unknown name.
   */
  field(name: string): FeatureField {
    return this.#fields.get(this.normalise(name))!;
  }

  /**
   * The expression's 18 vectors `[z, x, y]` in metres (Table 1 frame) at `intensity` (default 1, a gain ≥ 0).
   */
  vectors(name: string, intensity = 1): Record<FeatureName, [number, number, number]> {
    requireNonNegative('intensity', intensity);
    const f = this.field(name);
    const out = createField();
    for (let i = 0; i < FIELD_LENGTH; i++) out[i] = f[i]! * intensity;
    return fieldToRecord(out);
  }

  /**
   * Registers a new expression under a lower-case id (`/^[a-z][a-z0-9_-]*$/`).
   * Either `weights` over already known expressions (a linear sum, like the paper's blends), or raw
   * `features`: per-feature `[z, x, y]` in metres at intensity 1; features left out are zero.
   * @throws EmofaceError for a taken or malformed id, unknown features or expressions, or non-finite numbers.
   */
  register(id: string, definition: ExpressionDefinition): this {
    if (typeof id !== 'string' || !ID_PATTERN.test(id)) {
      throw new EmofaceError('id', id, `expression id must match ${ID_PATTERN}, got ${describeValue(id)}`);
    }
    if (this.#fields.has(id) || this.#aliases.has(id)) {
      throw new EmofaceError('id', id, `expression id ${describeValue(id)} is already registered`);
    }
    this.#fields.set(id, this.#build(id, definition));
    return this;
  }

  /** Adds an alias (lower-cased) for a registered expression. */
  alias(alias: string, target: string): this {
    const key = alias.trim().toLowerCase();
    if (this.#fields.has(key))
      throw new EmofaceError('alias', alias, `alias ${describeValue(alias)} is already an expression id`);
    this.#aliases.set(key, this.normalise(target));
    return this;
  }

  #build(id: string, definition: ExpressionDefinition): FeatureField {
    const out = createField();
    if ('weights' in definition) {
      const entries = Object.entries(definition.weights);
      if (entries.length === 0)
        throw new EmofaceError(
          'weights',
          definition.weights,
          `expression ${id}: weights must name at least one expression`,
        );
      for (const [name, w] of entries) {
        requireFinite(`weights.${name}`, w);
        const src = this.field(name);
        for (let i = 0; i < FIELD_LENGTH; i++) out[i] = out[i]! + w * src[i]!;
      }
      return out;
    }
    if ('features' in definition) {
      for (const [name, v] of Object.entries(definition.features)) {
        if (!isFeatureName(name)) {
          throw new EmofaceError(
            'features',
            name,
            `unknown feature ${describeValue(name)}; allowed: ${FEATURES.join(', ')}`,
          );
        }
        if (!Array.isArray(v) || v.length !== 3) {
          throw new EmofaceError(
            `features.${name}`,
            v,
            `features.${name} must be [z, x, y] in metres, got ${describeValue(v)}`,
          );
        }
        const i = FEATURES.indexOf(name);
        v.forEach((c, k) => {
          out[3 * i + k] = requireFinite(`features.${name}[${k}]`, c);
        });
      }
      return out;
    }
    throw new EmofaceError(
      'definition',
      definition,
      `expression ${id}: definition needs "weights" or "features"`,
    );
  }

  #resolve(name: string): string | undefined {
    const key = name.trim().toLowerCase();
    if (this.#fields.has(key)) return key;
    return this.#aliases.get(key);
  }
}

/** A new {@link ExpressionSet} holding the paper's ten expressions and the common aliases. */
export function createExpressionSet(): ExpressionSet {
  const set = new ExpressionSet();
  for (const id of BASIC_EXPRESSIONS)
    set.register(id, { features: fieldToRecord(table1Field(BASIC_TO_TABLE1[id])) });
  for (const id of BLENDED_EXPRESSIONS) set.register(id, { weights: BLEND_WEIGHTS[id] });
  for (const [alias, target] of Object.entries(EXPRESSION_ALIASES)) set.alias(alias, target);
  return set;
}

/** The shared default set (the paper's ten). Register custom expressions on your own set instead. */
export const defaultExpressions: ExpressionSet = createExpressionSet();

/**
 * The 18 vectors `[z, x, y]` (metres, Table 1 frame) of an expression at a gain (default 1), from the default set.
 * @example expressionVectors('evil', 2.4).LipCornerLeft // [-0.006, 0.006, -0.0084]
 */
export function expressionVectors(id: string, intensity = 1): Record<FeatureName, [number, number, number]> {
  return defaultExpressions.vectors(id, intensity);
}

/** Normalises an id or alias of the default set to its canonical id, e.g. `"Happy"` → `"joy"`. */
export function normaliseExpressionId(name: string): string {
  return defaultExpressions.normalise(name);
}
