/**
 * The head catalogue `public/heads/heads.json` (schemas/heads.schema.json): one entry per head of the set
 * (id, identity, macro weights, files, size, sha256, bundled, skin words) and the observer's reading of
 * its neutral face, which the observer step (`scripts/heads-neutral.ts`) writes and a rebuild keeps for as
 * long as the head's glb has the same sha256.
 */
import { createHash } from 'node:crypto';
import type { Heads, HeadsHead } from '../../src/generated/schema-types.js';
import type { HeadSpec } from './head.js';
import { ALIASES } from './set.js';
import { WHEEL } from './source.js';

/** The catalogue's file name in public/heads/. */
export const CATALOGUE_FILE = 'heads.json';

/** sha256 of bytes, hex. */
export const sha256 = (bytes: Uint8Array) => createHash('sha256').update(bytes).digest('hex');

/** The macro target name of a target file (`targets/macrodetails/asian-male-old.target.gz` → `asian-male-old`). */
export const macroName = (file: string) => file.replace(/^.*\//, '').replace(/\.target\.gz$/, '');

/** One catalogue entry of a built head; `neutral` is kept from `previous` when the glb is unchanged. */
export function catalogueEntry(spec: HeadSpec, glb: Uint8Array, previous?: HeadsHead): HeadsHead {
  const id = spec.identity;
  if (!id) throw new Error(`${spec.name}: a catalogue entry needs an identity`);
  const digest = sha256(glb);
  return {
    id: id.id,
    sex: id.sex,
    age: id.age,
    ancestry: id.ancestry,
    macro: Object.fromEntries(spec.macroTargets.map((t) => [macroName(t.file), t.weight])),
    file: `${spec.name}.glb`,
    rig: `${spec.name}.rig.json`,
    bytes: glb.length,
    sha256: digest,
    bundled: spec.bundled === true,
    ...(spec.skinWords ? { skin: spec.skinWords } : {}),
    ...(previous?.neutral && previous.sha256 === digest ? { neutral: previous.neutral } : {}),
  };
}

/** The catalogue document (heads in `entries`' order, the set's aliases). */
export function catalogue(entries: readonly HeadsHead[]): Heads {
  return {
    schemaVersion: 'emoface-heads/1',
    source: { wheel: WHEEL.name, sha256: WHEEL.sha256 },
    heads: [...entries],
    aliases: { ...ALIASES },
  };
}

/** The catalogue as written: two-space JSON and a final newline. */
export const catalogueText = (c: Heads) => JSON.stringify(c, null, 2) + '\n';
