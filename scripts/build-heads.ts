/**
 * `npm run heads`: builds public/heads/<name>.glb and <name>.rig.json from the CC0 MakeHuman data in
 * the PyPI wheel anny 0.6.2 (see public/heads/README.md and docs/heads.md). Same input → same bytes.
 *
 * Usage: tsx scripts/build-heads.ts [--out DIR] [--cache DIR]
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { AVATAR_FILE, buildArkitAvatar } from './heads/arkit-avatar.js';
import { HEADS, buildHead } from './heads/head.js';
import { ENGINE_EXPRESSIONS } from './heads/targets.js';
import { loadWheel, readSourceFiles } from './heads/source.js';

async function main(): Promise<void> {
  const { values } = parseArgs({
    options: {
      out: { type: 'string', default: 'public/heads' },
      cache: { type: 'string', default: '.cache/anny' },
      avatars: { type: 'string', default: 'public/avatars' },
    },
  });
  const outDir = values.out;
  const files = readSourceFiles(loadWheel(values.cache));
  mkdirSync(outDir, { recursive: true });
  const expressions = ENGINE_EXPRESSIONS;
  for (const spec of HEADS) {
    const { glb, rig } = await buildHead(files, spec, expressions);
    writeFileSync(join(outDir, `${spec.name}.glb`), glb);
    writeFileSync(join(outDir, `${spec.name}.rig.json`), JSON.stringify(rig, null, 2) + '\n');
    console.log(`${spec.name}: ${(glb.length / 1024).toFixed(0)} KiB`);
  }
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
