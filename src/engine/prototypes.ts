import table1 from './data/table1.json' with { type: 'json' };
import { FEATURES, createField, type FeatureField, type FeatureName, type Vec3 } from './features.js';

/** Table 1's column names, in the table's order. */
export const TABLE1_PROTOTYPES = Object.freeze([
  'surprise',
  'happy',
  'sad',
  'angry',
  'disgust',
  'fear',
] as const);

/** One of Table 1's six prototype columns. */
export type Table1Prototype = (typeof TABLE1_PROTOTYPES)[number];

/**
 * Table 1 exactly as printed: per prototype and feature, the anchor displacement `[z, x, y]` in metres
 * at intensity 1 (+z front, +x right = character's left, +y down). Frozen data.
 */
export const TABLE1: Readonly<Record<Table1Prototype, Readonly<Record<FeatureName, Vec3>>>> = Object.freeze(
  Object.fromEntries(
    TABLE1_PROTOTYPES.map((p) => {
      const col = (table1.prototypes as Record<string, Record<string, number[]>>)[p];
      if (!col) throw new Error(`table1.json lacks prototype ${p}`);
      const entries = FEATURES.map((f) => {
        const v = col[f];
        if (!v || v.length !== 3) throw new Error(`table1.json: ${p}.${f} must be [z, x, y]`);
        return [f, Object.freeze([v[0]!, v[1]!, v[2]!] as const)] as const;
      });
      return [p, Object.freeze(Object.fromEntries(entries))];
    }),
  ) as Record<Table1Prototype, Record<FeatureName, Vec3>>,
);

/** Packs one Table 1 column into a new {@link FeatureField}. */
export function table1Field(prototype: Table1Prototype): FeatureField {
  const out = createField();
  const col = TABLE1[prototype];
  FEATURES.forEach((f, i) => {
    const v = col[f];
    out[3 * i] = v[0];
    out[3 * i + 1] = v[1];
    out[3 * i + 2] = v[2];
  });
  return out;
}
