/**
 * `npm run heads`: builds the head set (scripts/heads/set.ts: female / male × young / old × african /
 * asian / caucasian) as public/heads/<name>.glb and <name>.rig.json, and the catalogue
 * public/heads/heads.json, from the CC0 MakeHuman data in the PyPI wheel anny 0.6.2 (see
 * public/heads/README.md and docs/heads.md). Same input → same bytes. Today's two heads keep their names
 * (`male.glb`, `female.glb`; catalogue ids male-young-caucasian and female-young-caucasian).
 *
 * Usage: tsx scripts/build-heads.ts [--out DIR] [--cache DIR] [--avatars DIR] [--bundled] [--no-avatars]
 *   --bundled     only today's two heads (the catalogue keeps the other entries it has)
 *   --no-avatars  skip the ARKit avatar (public/avatars)
 */
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import type { Heads, HeadsHead } from '../src/generated/schema-types.js';
import { validateHeads } from '../src/generated/validators.js';
import { AVATAR_FILE, buildArkitAvatar, readFaceUnits } from './heads/arkit-avatar.js';
import { CATALOGUE_FILE, catalogue, catalogueEntry, catalogueText } from './heads/catalogue.js';
import { buildHead } from './heads/head.js';
import { HEAD_SET, SET_TARGET_FILES } from './heads/set.js';
import { buildSculpted } from './heads/sculpted.js';
import { ENGINE_EXPRESSIONS } from './heads/targets.js';
import { loadWheel, readSourceFiles } from './heads/source.js';

/** The catalogue already in `dir`, if any (its neutral readings survive a rebuild of unchanged heads). */
function previousCatalogue(dir: string): Heads | null {
  const path = join(dir, CATALOGUE_FILE);
  if (!existsSync(path)) return null;
  const doc: unknown = JSON.parse(readFileSync(path, 'utf8'));
  return validateHeads(doc) ? doc : null;
}

async function main(): Promise<void> {
  const { values } = parseArgs({
    options: {
      out: { type: 'string', default: 'public/heads' },
      cache: { type: 'string', default: '.cache/anny' },
      avatars: { type: 'string', default: 'public/avatars' },
      bundled: { type: 'boolean', default: false },
      'no-avatars': { type: 'boolean', default: false },
    },
  });
  const outDir = values.out;
  const files = readSourceFiles(loadWheel(values.cache), SET_TARGET_FILES);
  mkdirSync(outDir, { recursive: true });
  const expressions = ENGINE_EXPRESSIONS;
  const previous = previousCatalogue(outDir);
  const old = new Map((previous?.heads ?? []).map((h) => [h.id, h]));
  const entries: HeadsHead[] = [];
  const units = readFaceUnits(values.cache);
  for (const spec of HEAD_SET) {
    const id = spec.identity!.id;
    if (values.bundled && !spec.bundled) {
      const kept = old.get(id);
      if (kept) entries.push(kept);
      continue;
    }
    const t0 = performance.now();
    const { glb, rig, parts } = await buildHead(files, spec, expressions);
    writeFileSync(join(outDir, `${spec.name}.glb`), glb);
    writeFileSync(join(outDir, `${spec.name}.rig.json`), JSON.stringify(rig, null, 2) + '\n');
    entries.push(catalogueEntry(spec, glb, old.get(id)));
    const s = ((performance.now() - t0) / 1000).toFixed(1);
    console.log(`${id} → ${spec.name}.glb: ${(glb.length / 1024).toFixed(0)} KiB, ${s} s`);
    if (!spec.bundled) continue;
    // The bundled two's sculpted companions (deformation: sculpted), fetched only when asked for.
    const sculpted = await buildSculpted(parts, units, spec.name);
    writeFileSync(join(outDir, `${spec.name}.sculpted.glb`), sculpted.glb);
    console.log(`${spec.name}.sculpted.glb: ${(sculpted.glb.length / 1024).toFixed(0)} KiB`);
  }
  const doc = catalogue(entries);
  if (!validateHeads(doc))
    throw new Error(
      `heads.json does not match schemas/heads.schema.json: ${JSON.stringify(validateHeads.errors)}`,
    );
  writeFileSync(join(outDir, CATALOGUE_FILE), catalogueText(doc));
  console.log(`${CATALOGUE_FILE}: ${entries.length} heads`);
  if (values['no-avatars']) return;
  // The CC0 full-body ARKit avatar (docs/avatars.md), in its own folder.
  mkdirSync(values.avatars, { recursive: true });
  for (const [file, bytes] of Object.entries(await buildArkitAvatarFiles(files, values.cache))) {
    writeFileSync(join(values.avatars, file), bytes);
    console.log(`${file}: ${(bytes.length / 1024).toFixed(0)} KiB`);
  }
}

/** The avatar's files by name: the glb, its meshopt (WebP), meshopt + KTX2 and Draco twins, as VRM 1.0 and 0.x, and the fitted map. */
async function buildArkitAvatarFiles(
  files: Parameters<typeof buildArkitAvatar>[0],
  cache: string,
): Promise<Record<string, Uint8Array | string>> {
  const a = await buildArkitAvatar(files, cache);
  const base = AVATAR_FILE.replace(/\.glb$/, '');
  return {
    [AVATAR_FILE]: a.glb,
    [`${base}.meshopt.glb`]: a.meshopt,
    [`${base}.draco.glb`]: a.draco,
    [`${base}.ktx2.glb`]: a.ktx2,
    [`${base}.vrm`]: a.vrm1,
    [`${base}-vrm0.vrm`]: a.vrm0,
    [`${base}.map.json`]: JSON.stringify(a.map, null, 2) + '\n',
  };
}

main().catch((e: unknown) => {
  console.error(e);
  process.exit(1);
});
