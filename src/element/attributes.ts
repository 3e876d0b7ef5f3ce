/**
 * Parsing of `<emoface-head>` attribute values. Pure functions: every bad value throws an
 * {@link EmofaceError} that names it and what is allowed.
 */
import { EmofaceError, resolveTiming, type Intensities, type Timing } from '../engine/index.js';
import { DEFAULT_LIGHT, LIGHT_PRESETS, isLightPreset, type LightPresetName } from '../render/light-preset.js';
import { DEFORMATIONS, isDeformation, type Deformation } from '../render/sculpted-format.js';

/** The built-in heads, shipped in the package under `emoface/heads/<name>.glb`. */
export const BUILTIN_HEADS = Object.freeze(['male', 'female'] as const);

/** The attributes `<emoface-head>` observes (each reflects a property of the same camelCased name). */
export const OBSERVED_ATTRIBUTES = Object.freeze([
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
  'light',
  'deformation',
  'seed',
] as const);

/** A number attribute: `null` (absent) gives `fallback`; anything else must be a finite number ≥ `min`. */
export function parseNumber(name: string, value: string | null, fallback: number, min = -Infinity): number {
  if (value === null || value.trim() === '') return fallback;
  const n = Number(value);
  if (!Number.isFinite(n) || n < min) {
    const allowed = min === -Infinity ? 'a finite number' : `a finite number ≥ ${min}`;
    throw new EmofaceError(name, value, `<emoface-head> attribute ${name}="${value}" must be ${allowed}`);
  }
  return n;
}

/**
 * A mood attribute: comma-separated `id` or `id value` (or `id:value`) entries, e.g. `"sad 0.4, joy 0.1"`.
 * An id without a value means 1. The empty string is no mood. Ids are not checked here (the model does).
 */
export function parseMood(value: string | null): Intensities {
  const out: Record<string, number> = {};
  if (value === null) return out;
  for (const part of value.split(',')) {
    const entry = part.trim();
    if (entry === '') continue;
    const m = /^([A-Za-z][\w-]*)\s*(?:[:\s]\s*([^\s:]+))?$/.exec(entry);
    if (!m) {
      throw new EmofaceError(
        'mood',
        value,
        `<emoface-head> attribute mood="${value}": cannot read "${entry}"; write e.g. "sad 0.4, joy 0.1"`,
      );
    }
    const n = m[2] === undefined ? 1 : Number(m[2]);
    if (!Number.isFinite(n) || n < 0) {
      throw new EmofaceError(
        'mood',
        value,
        `<emoface-head> attribute mood="${value}": ${m[1]} must be a finite number ≥ 0, got ${m[2]}`,
      );
    }
    out[m[1]!] = n;
  }
  return out;
}

/** Writes intensities in the mood attribute's format (`"sad 0.4, joy 0.1"`); zeros are left out. */
export function formatMood(mood: Intensities): string {
  return Object.entries(mood)
    .filter(([, v]) => v !== 0)
    .map(([id, v]) => `${id} ${v}`)
    .join(', ');
}

/** A timing attribute: `"onset hold decay"` in seconds, e.g. `"0.4 0.8 0.5"`; absent gives `undefined`. */
export function parseTiming(value: string | null): Timing | undefined {
  if (value === null || value.trim() === '') return undefined;
  const parts = value.trim().split(/[\s,]+/);
  if (parts.length !== 3) {
    throw new EmofaceError(
      'timing',
      value,
      `<emoface-head> attribute timing="${value}" must be three durations in seconds: "onset hold decay"`,
    );
  }
  const [onset, hold, decay] = parts.map((p) => parseNumber('timing', p, 0, 0)) as [number, number, number];
  return resolveTiming({ onset, hold, decay });
}

/** The distance attribute: camera distance in metres, > 0; absent gives 1. */
export function parseDistance(value: string | null): number {
  if (value === null || value.trim() === '') return 1;
  const n = Number(value);
  if (!Number.isFinite(n) || n <= 0) {
    throw new EmofaceError(
      'distance',
      value,
      `<emoface-head> attribute distance="${value}" must be a distance in metres > 0`,
    );
  }
  return n;
}

/** The view attribute: `frontal` (default) or `lateral`. */
export function parseView(value: string | null): 'frontal' | 'lateral' {
  if (value === null || value === '' || value === 'frontal') return 'frontal';
  if (value === 'lateral') return 'lateral';
  throw new EmofaceError(
    'view',
    value,
    `<emoface-head> attribute view="${value}" must be frontal or lateral`,
  );
}

/** The `light` attribute: `studio` (absent or empty) or `flat`. */
export function parseLight(value: string | null): LightPresetName {
  if (value === null || value === '') return DEFAULT_LIGHT;
  if (isLightPreset(value)) return value;
  throw new EmofaceError(
    'light',
    value,
    `<emoface-head> attribute light="${value}" must be ${LIGHT_PRESETS.join(' or ')}`,
  );
}

/** A deformation attribute: `regions` (absent or empty) or `sculpted`. */
export function parseDeformation(value: string | null): Deformation {
  if (value === null || value === '') return 'regions';
  if (isDeformation(value)) return value;
  throw new EmofaceError(
    'deformation',
    value,
    `<emoface-head> attribute deformation="${value}" must be ${DEFORMATIONS.join(' or ')}`,
  );
}

/**
 * Where a head comes from: a built-in name (`male`, `female`) resolves to `<base><name>.glb`, anything
 * else is taken as the URL of a rigged .glb. Relative URLs resolve against `baseUrl` (the document).
 */
export function headUrl(head: string, headsBase: string, baseUrl: string): string {
  const name = head.trim();
  if (name === '') {
    throw new EmofaceError(
      'head',
      head,
      `<emoface-head> attribute head must be ${BUILTIN_HEADS.join(' or ')} or a .glb URL`,
    );
  }
  if ((BUILTIN_HEADS as readonly string[]).includes(name)) {
    const base = headsBase === '' || headsBase.endsWith('/') ? headsBase : `${headsBase}/`;
    return new URL(`${name}.glb`, new URL(base, baseUrl)).href;
  }
  return new URL(name, baseUrl).href;
}

/**
 * The accessible name given to an element without its own `aria-label`: e.g. `"male face, joy"`, or
 * `"face"` for a head given by URL and no expression.
 */
export function faceLabel(head: string, expression: string | null): string {
  const expr = expression ? `, ${expression}` : '';
  const name = head === 'male' || head === 'female' ? `${head} ` : '';
  return `${name}face${expr}`;
}
