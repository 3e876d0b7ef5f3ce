/**
 * NORMAL deltas of every Face target (src/rig/normals.ts): the skin's over the whole skin (outer skin,
 * lips and mouth interior in one welded mesh, so no seam where the primitives meet), the brow hairs' and
 * lashes' interpolated from the skin under their roots (as their positions are), the teeth's and tongue's
 * over each part. Basis targets, per metre of displacement: the skin's fitted (secant) over the
 * expressions' operating range (src/rig/secant.ts), the teeth's and tongue's first order (they move
 * nearly rigidly); expressions and blinks: exact at weight 1.
 */
import { BASIS_AXES, BASIS_TARGETS } from '../../src/render/names.js';
import { secantDeltas, targetNormals } from '../../src/rig/normals.js';
import { operatingFields } from '../../src/rig/secant.js';
import type { HeadBase } from './base.js';
import type { HairPart } from './hair.js';
import { hairFromSkin, mouthParts, type ExpressionSource, type TargetSet } from './targets.js';

/** The basis weights (m, `BASIS_TARGETS` order) of each expression of `source` at intensity 1. */
function expressionWeights(source: ExpressionSource): Float64Array[] {
  return source.ids.map((id) => {
    const vec = source.vectors(id);
    return Float64Array.from(source.features.flatMap((f) => [...source.toRenderer(vec[f]!)]));
  });
}

/** The normal deltas of `targets`, same names and shape. */
export function normalTargets(
  head: HeadBase,
  hair: HairPart,
  targets: TargetSet,
  expressions: ExpressionSource,
): TargetSet {
  const names = expressions.features.flatMap((f) => BASIS_AXES.map((axis) => `${f}.${axis}`));
  if (names.join() !== BASIS_TARGETS.join())
    throw new Error(`normalTargets: expression features ${expressions.features.join()} are not the basis`);
  const fitted = secantDeltas(
    head.skin.positions,
    head.skin.indices,
    BASIS_TARGETS.map((n) => targets.get(n)!.skin),
    operatingFields(expressionWeights(expressions)),
  );
  const basis = new Set(BASIS_TARGETS);
  const parts = mouthParts(head);
  const out: TargetSet = new Map();
  for (const [name, t] of targets) {
    const kind = basis.has(name) ? 'firstOrder' : 'exact';
    const b = BASIS_TARGETS.indexOf(name);
    const skin = Float32Array.from(
      b >= 0 ? fitted[b]! : targetNormals(head.skin.positions, head.skin.indices, t.skin, kind),
    );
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
