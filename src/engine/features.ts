import table1 from './data/table1.json' with { type: 'json' };

/**
 * The 18 MPEG-4 feature anchors of the paper (Table 1), in Table 1's order.
 * "Left" is the character's left, which is +x.
 */
export const FEATURES = Object.freeze([
  'Jaw',
  'Nostrils',
  'LipLowerLeft',
  'LipLowerRight',
  'LipUpperLeft',
  'LipUpperRight',
  'LipCornerLeft',
  'LipCornerRight',
  'CheekLeft',
  'CheekRight',
  'LidLowerLeft',
  'LidLowerRight',
  'LidUpperLeft',
  'LidUpperRight',
  'BrowInnerLeft',
  'BrowInnerRight',
  'BrowOuterLeft',
  'BrowOuterRight',
] as const);

/** One of the 18 feature names of Table 1. */
export type FeatureName = (typeof FEATURES)[number];

/** Number of features (18). */
export const FEATURE_COUNT = FEATURES.length;

/**
 * Length of a {@link FeatureField}: 18 features × 3 components = 54.
 */
export const FIELD_LENGTH = FEATURE_COUNT * 3;

/** A displacement `[z, x, y]` in metres in Table 1's frame: +z front, +x right (character's left), +y down. */
export type Vec3 = readonly [number, number, number];

/**
 * All 18 feature displacements packed in one array of 54 numbers, feature-major in
 * {@link FEATURES} order, each feature as `[z, x, y]` in Table 1's frame, metres.
 * `field[3 * i + 0]` is feature i's z, `+1` its x, `+2` its y.
 */
export type FeatureField = Float64Array;

/** Name of Table 1's frame and units, used in JSON output: `[z, x, y]`, metres. */
export const TABLE1_FRAME = 'table1-zxy-m';

const INDEX = new Map<string, number>(FEATURES.map((f, i) => [f, i]));

/** Index of a feature in {@link FEATURES}, or -1 when the name is not a feature. */
export function featureIndex(name: string): number {
  return INDEX.get(name) ?? -1;
}

/** Type guard: is `name` one of the 18 feature names (exact spelling)? */
export function isFeatureName(name: string): name is FeatureName {
  return INDEX.has(name);
}

/** A new all-zero {@link FeatureField}. */
export function createField(): FeatureField {
  return new Float64Array(FIELD_LENGTH);
}

/**
 * Converts a Table 1 vector `[z, x, y]` (+y down) into the renderer's frame
 * `[x, y, z]` (head looking along +z, +y up, +x the character's left): `(x, −y, z)`.
 */
export function toRendererFrame(v: Vec3): [number, number, number] {
  return [v[1], -v[2], v[0]];
}

/** Unpacks a field into a record of Table 1 vectors, one per feature. */
export function fieldToRecord(field: FeatureField): Record<FeatureName, [number, number, number]> {
  const out = {} as Record<FeatureName, [number, number, number]>;
  FEATURES.forEach((f, i) => {
    out[f] = [field[3 * i]!, field[3 * i + 1]!, field[3 * i + 2]!];
  });
  return out;
}

// The data file and the constant above must agree; fail at import time if the data was edited.
if (table1.features.join() !== FEATURES.join()) {
  throw new Error('src/engine/data/table1.json lists features that differ from FEATURES');
}
