/**
 * NORMAL deltas of every Face target (src/rig/normals.ts): the skin's over the whole skin (outer skin,
 * lips and mouth interior in one welded mesh, so no seam where the primitives meet), the brow hairs' and
 * lashes' interpolated from the skin under their roots (as their positions are), the teeth's and tongue's
 * over each part. Basis targets: first order, per metre of displacement; expressions and blinks: exact
 * at weight 1.
 */
import { BASIS_TARGETS } from '../../src/render/names.js';
import { targetNormals } from '../../src/rig/normals.js';
import type { HeadBase } from './base.js';
import type { HairPart } from './hair.js';
import { hairFromSkin, mouthParts, type TargetSet } from './targets.js';

/** The normal deltas of `targets`, same names and shape. */
export function normalTargets(head: HeadBase, hair: HairPart, targets: TargetSet): TargetSet {
  const basis = new Set(BASIS_TARGETS);
  const parts = mouthParts(head);
  const out: TargetSet = new Map();
  for (const [name, t] of targets) {
    const kind = basis.has(name) ? 'firstOrder' : 'exact';
    const skin = Float32Array.from(targetNormals(head.skin.positions, head.skin.indices, t.skin, kind));
    const mouth = new Float32Array(t.mouth.length);
    let offset = 0;
    for (const p of parts) {
      const n = 3 * p.source.length;
      mouth.set(targetNormals(p.positions, p.indices, t.mouth.subarray(offset, offset + n), kind), offset);
      offset += n;
    }
    out.set(name, { skin, hair: hairFromSkin(hair, skin), mouth });
  }
  return out;
}
