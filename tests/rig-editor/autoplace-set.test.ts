/**
 * The rig editor's automatic placement (src/rig/autoplace.ts `autoPlace`) on every head of the catalogue
 * in this checkout, as the editor opens it (the glb's primitives welded, the eyes from the file's
 * pivots): it finds all 18 anchors on each, and each lands within AUTO_TOLERANCE of the anchor the
 * heads build put there (the rig JSON's). tests/heads-anchors.test.ts checks the same placement against
 * the bundled heads' hm08 vertices (needs the wheel). `EMOFACE_ANCHOR_TABLE=1` prints the distances.
 */
import { existsSync, readFileSync } from 'node:fs';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { describe, expect, it } from 'vitest';
import { FEATURES, type FeatureName } from '../../src/engine/index.js';
import { autoPlace, eyeCentres } from '../../src/rig/autoplace.js';
import { readHead } from '../../src/rig/gltf.js';
import { weldPrimitives } from '../../src/rig/mesh.js';

const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
const HEADS = (
  JSON.parse(readFileSync('public/heads/heads.json', 'utf8')) as { heads: { id: string; file: string }[] }
).heads.filter((h) => existsSync(`public/heads/${h.file}`));

/**
 * How far (m) the automatic placement may land from the build's anchor. Measured worst over the twelve
 * heads (2026-12-22): chin 15.2 mm (male-young-african: the build's chin is the top of its search
 * window there, 8.6 mm from the hm08 landmark; autoPlace's 6.7 mm on the other side), cheeks 9.8,
 * brows 6.8, lip corners 4.9, subnasale 4.1, lips 3.7, lids 4.7.
 */
export const AUTO_TOLERANCE = (f: FeatureName) =>
  f === 'Jaw' ? 0.017 : /^(Cheek|Brow)/.test(f) ? 0.011 : 0.0055;

describe.each(HEADS)('autoPlace on $id', ({ id, file }) => {
  it('finds every anchor near the heads build’s', async () => {
    const source = readHead(await io.readBinary(new Uint8Array(readFileSync(`public/heads/${file}`))));
    const eyes = eyeCentres(source);
    expect(eyes, 'the bundled heads carry their eye pivots').not.toBeNull();
    const placed = autoPlace(weldPrimitives(source.primitives), { eyes });
    const rig = JSON.parse(readFileSync(`public/heads/${file.replace(/\.glb$/, '.rig.json')}`, 'utf8')) as {
      anchors: { feature: FeatureName; position: number[] }[];
    };
    const rows: string[] = [];
    for (const f of FEATURES) {
      const p = placed.anchors[f],
        q = rig.anchors.find((a) => a.feature === f)!.position;
      const d = Math.hypot(p[0] - q[0]!, p[1] - q[1]!, p[2] - q[2]!);
      rows.push(`${f} ${(d * 1000).toFixed(1)}`);
      expect(d, `${id} ${f}: ${(d * 1000).toFixed(1)} mm from the build's anchor`).toBeLessThanOrEqual(
        AUTO_TOLERANCE(f),
      );
    }
    expect(placed.scale).toBeGreaterThan(0.85);
    expect(placed.scale).toBeLessThan(1.15);
    if (process.env['EMOFACE_ANCHOR_TABLE']) console.log(`${id}: ${rows.join(', ')}`);
  }, 60_000);
});
