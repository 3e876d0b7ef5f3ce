/**
 * Fold-over probe for the rig's regions, without writing the heads: builds each bundled head's rig and
 * expression targets in memory and prints, per expression and gain, the % of outer skin triangles that
 * flip (src/rig/folds.ts, as tests/rig.test.ts counts them), how many of them lie in the forced glabella
 * fold's zone (`glabellaZone`) and the % outside it. With WHERE=1, which anchor each flipped triangle
 * outside the zone is nearest to.
 *
 * REGIONS='{"BrowInner":{"radius":0.03}}' tries other region parameters: per feature without Left/Right,
 * merged over `BUNDLED_REGIONS` (src/rig/params.ts) for both sides.
 *
 * ONLY=regex moves only the features whose names match (their basis targets × the expression's Table 1
 * vectors, couplings included), so which regions fold together shows: e.g. ONLY='^(Cheek|Lid)' for the
 * cheek raise against the lids, ONLY='^LipCorner' for the corners alone.
 *
 * PNG=dir writes `<dir>/<head>-<expression>-<gain>.png` (scripts/fold-picture.ts): the face from the
 * front, neutral and deformed, the flipped triangles red (blue in the glabella zone), the anchors green.
 * IDS=joy,disgusted limits the expressions.
 *
 * Usage: [GAIN=1.2,2.4] [WHERE=1] [REGIONS=json] [ONLY=regex] [PNG=dir] [IDS=a,b]
 *        tsx scripts/fold-probe.ts [male|female]
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { BASIS_AXES } from '../src/render/names.js';
import { foldPicture } from './fold-picture.js';
import { EXPRESSION_IDS, FEATURES, type FeatureName } from '../src/engine/index.js';
import { BUNDLED_REGIONS, type RegionSettings } from '../src/rig/params.js';
import { HEADS, rigHead } from './heads/head.js';
import { nearestAnchor } from './heads/rig.js';
import { ENGINE_EXPRESSIONS, basisTargets, expressionTargets } from './heads/targets.js';
import { loadWheel, readSourceFiles } from './heads/source.js';
import { countFolds, foldedTriangles, glabellaZone } from '../src/rig/folds.js';

const override = JSON.parse(process.env.REGIONS ?? '{}') as Record<string, Partial<RegionSettings>>;
const regions = Object.fromEntries(
  FEATURES.map((f) => [f, { ...BUNDLED_REGIONS[f], ...override[f.replace(/Left$|Right$/, '')] }]),
) as Record<FeatureName, RegionSettings>;
const files = readSourceFiles(loadWheel('.cache/anny'));
const expressions = ENGINE_EXPRESSIONS;
const headName = process.argv[2];
for (const spec of HEADS) {
  if (headName && spec.name !== headName) continue;
  // few hairs: the skin's targets do not depend on them
  const { head, rig, hair, mouth } = rigHead(files, spec, regions, {
    browHairs: 10,
    lashes: 4,
    lowerLashes: 2,
  });
  const basis = basisTargets(head, rig, hair);
  const expr = expressionTargets(basis, expressions);
  const P = head.skin.positions;
  // The outer skin: triangles not all of whose vertices are mouth interior (primitives.ts splitSkin).
  const tris: number[] = [];
  for (let t = 0; t < head.skin.indices.length; t += 3) {
    const tri = [0, 1, 2].map((k) => head.skin.indices[t + k]!);
    if (!tri.every((v) => mouth.interior(v) > 0.5)) tris.push(...tri);
  }
  const anchor = (f: string) => rig.anchors.find((a) => a.feature === f)!;
  const zone = glabellaZone({
    positions: P,
    indices: tris,
    anchors: [anchor('BrowInnerLeft').position, anchor('BrowInnerRight').position],
  });
  const near = (v: number) => nearestAnchor(P, rig.anchors, v).feature.replace(/Left|Right/, '');
  const pct = (x: number) => (100 * x).toFixed(2);
  const gains = (process.env.GAIN ?? '1.2,2.4').split(',').map(Number);
  const worst = gains.map(() => ({ total: 0, outside: 0 }));
  const line: string[] = [];
  const only = process.env.ONLY ? new RegExp(process.env.ONLY) : null;
  // The displacement of the matching features only: Σ their basis targets × the Table 1 vectors.
  const partial = (id: string): Float32Array => {
    const vec = expressions.vectors(id);
    const D = new Float32Array(P.length);
    for (const f of FEATURES) {
      if (!only!.test(f)) continue;
      const r = expressions.toRenderer(vec[f]!);
      BASIS_AXES.forEach((axis, k) => {
        if (r[k] === 0) return;
        const b = basis.get(`${f}.${axis}`)!.skin;
        for (let i = 0; i < D.length; i++) D[i]! += r[k]! * b[i]!;
      });
    }
    return D;
  };
  const ids = process.env.IDS ? process.env.IDS.split(',') : EXPRESSION_IDS;
  for (const id of ids) {
    const D = only ? partial(id) : expr.get(id)!.skin;
    const cells = gains.map((gain, g) => {
      const folded = foldedTriangles({ positions: P, indices: tris, delta: D, gain });
      const c = countFolds(folded, zone);
      if (process.env.PNG) {
        mkdirSync(process.env.PNG, { recursive: true });
        const png = foldPicture({
          positions: P,
          indices: tris,
          delta: D,
          gain,
          folded,
          zone,
          anchors: rig.anchors.map((a) => a.position),
        });
        writeFileSync(`${process.env.PNG}/${spec.name}-${id}-${gain}.png`, png);
      }
      worst[g]!.total = Math.max(worst[g]!.total, c.total);
      worst[g]!.outside = Math.max(worst[g]!.outside, c.outside);
      const where: Record<string, number> = {};
      folded.forEach((f, t) => {
        if (!f || zone[t]) return;
        const k = near(tris[3 * t]!);
        where[k] = (where[k] ?? 0) + 1;
      });
      return `${gain}: ${pct(c.total)} (glabella ${c.inZone}, outside ${pct(c.outside)})${process.env.WHERE ? ' ' + JSON.stringify(where) : ''}`;
    });
    line.push(`${id.padEnd(12)} ${cells.join(' | ')}`);
  }
  const zoneCount = zone.filter(Boolean).length;
  console.log(
    `${spec.name}: ${tris.length / 3} triangles, glabella zone ${zoneCount}; worst ` +
      gains.map((g, i) => `${g}: ${pct(worst[i]!.total)} (outside ${pct(worst[i]!.outside)})`).join(', '),
  );
  console.log(' ' + line.join('\n '));
}
