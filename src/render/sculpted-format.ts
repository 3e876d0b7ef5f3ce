/**
 * The sculpted companion of a bundled head (`<name>.sculpted.glb`, built by `npm run heads`, read by
 * sculpted.ts): names shared by the build and the renderer. Pure: no three.js here.
 */

/** `extras.emoface.format` of a companion file. */
export const SCULPTED_FORMAT = 'emoface-sculpted/1';
/** Name of the companion's mesh and node. */
export const SCULPTED_MESH = 'FaceSculpted';
/** Prefix of the companion's target names on the Face mesh (`sculpted.mouthSmileLeft`). */
export const SCULPTED_PREFIX = 'sculpted.';

/** How a head realises the feature field: its falloff regions (default) or sculpted face units. */
export type Deformation = 'regions' | 'sculpted';
/** The allowed values of `deformation`, default first. */
export const DEFORMATIONS: readonly Deformation[] = Object.freeze(['regions', 'sculpted']);

/** True for an allowed `deformation` value. */
export function isDeformation(x: unknown): x is Deformation {
  return x === 'regions' || x === 'sculpted';
}

/** The companion URL of a head URL: `…/male.glb` → `…/male.sculpted.glb` (query and hash kept). */
export function sculptedUrl(headUrl: string): string {
  const m = /^([^?#]*?)(\.glb)?([?#].*)?$/i.exec(headUrl)!;
  return `${m[1]}.sculpted.glb${m[3] ?? ''}`;
}
