/**
 * Reproducibility: rebuilding the heads from the cached wheel gives the committed bytes.
 * Skipped when the wheel is not in .cache/anny (run `npm run heads` once to fetch it).
 */
import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { HEADS, buildHead } from '../scripts/heads/head.js';
import { ENGINE_EXPRESSIONS } from '../scripts/heads/targets.js';
import { WHEEL, loadWheel, readSourceFiles } from '../scripts/heads/source.js';

const cached = existsSync(`.cache/anny/${WHEEL.name}`);

describe.skipIf(!cached)('npm run heads', () => {
  it('rebuilds byte-identical glb and rig JSON files', { timeout: 180_000 }, async () => {
    const files = readSourceFiles(loadWheel('.cache/anny'));
    const expressions = ENGINE_EXPRESSIONS;
    for (const spec of HEADS) {
      const { glb, rig } = await buildHead(files, spec, expressions);
      const committed = readFileSync(`public/heads/${spec.name}.glb`);
      expect(Buffer.from(glb).equals(committed), `${spec.name}.glb differs from a fresh build`).toBe(true);
      expect(JSON.stringify(rig, null, 2) + '\n').toBe(
        readFileSync(`public/heads/${spec.name}.rig.json`, 'utf8'),
      );
    }
  });
});
