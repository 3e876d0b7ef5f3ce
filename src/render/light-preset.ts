/**
 * Names of the light presets, shared by the render command, the batch spec, the protocol, the viewer and
 * `<emoface-head>`. Pure data (no three.js), so argument and protocol validation can use it anywhere.
 */

/**
 * The light presets:
 * - `studio` (default): a portrait light — warm key with soft self-shadowing, cool fill, rim, an
 *   image-based environment (a room, the key's softbox, a rim strip; ./studio-environment.ts) for the
 *   ambient and the speculars' shape, Khronos PBR Neutral tone mapping.
 * - `flat`: the original look (three direction lights and a hemisphere light, no shadows, no
 *   environment), kept for comparison with earlier stimuli.
 */
export const LIGHT_PRESETS = Object.freeze(['studio', 'flat'] as const);

/** A light preset name: `'studio'` or `'flat'`. */
export type LightPresetName = (typeof LIGHT_PRESETS)[number];

/** The default light preset: `'studio'`. */
export const DEFAULT_LIGHT: LightPresetName = 'studio';

/** True when `value` names a light preset. */
export function isLightPreset(value: unknown): value is LightPresetName {
  return typeof value === 'string' && (LIGHT_PRESETS as readonly string[]).includes(value);
}

/**
 * Reads a light preset name. `what` names the setting in the message (e.g. `--light`).
 * @throws Error naming the bad value and the allowed ones.
 */
export function parseLightPreset(value: unknown, what = 'light'): LightPresetName {
  if (isLightPreset(value)) return value;
  throw new Error(`${what} must be ${LIGHT_PRESETS.join(' or ')}, got ${JSON.stringify(value ?? null)}`);
}
