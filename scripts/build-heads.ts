/**
 * `npm run heads`: builds public/heads/<name>.glb and <name>.rig.json from the CC0 MakeHuman data in
 * the PyPI wheel anny 0.6.2 (see public/heads/README.md and docs/heads.md). Same input → same bytes.
 *
 * Usage: tsx scripts/build-heads.ts [--out DIR] [--cache DIR]
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { HEADS, buildHead } from './heads/head.js';
import { ENGINE_EXPRESSIONS } from './heads/targets.js';
import { loadWheel, readSourceFiles } from './heads/source.js';

async function main(): Promise<void> {
  const { values } = parseArgs({
    options: {
      out: { type: 'string', default: 'public/heads' },
      cache: { type: 'string', default: '.cache/anny' },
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
}

main().catch((e: unknown) => {
  console.error(e);
  process.exit(1);
});
