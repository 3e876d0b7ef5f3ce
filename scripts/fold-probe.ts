/**
 * Fold-over probe for the rig's regions, without writing the heads: builds each bundled head's rig and
 * expression targets in memory and prints, per expression, the % of outer skin triangles that flip at a
 * gain (as tests/rig.test.ts counts them). With WHERE=1, which anchor each flipped triangle is nearest to.
 *
 * Usage: [GAIN=2.4] [WHERE=1] tsx scripts/fold-probe.ts [male|female]
 */
import { EXPRESSION_IDS } from '../src/engine/index.js';
import { buildHeadBase } from './heads/base.js';
import { HEADS } from './heads/head.js';
import { buildRig, openEyes } from './heads/rig.js';
import { mouthInterior } from './heads/colors.js';
import { ENGINE_EXPRESSIONS, basisTargets, expressionTargets } from './heads/targets.js';
import { buildHair } from './heads/hair.js';
import { loadWheel, readSourceFiles } from './heads/source.js';

const files = readSourceFiles(loadWheel('.cache/anny'));
const expressions = ENGINE_EXPRESSIONS;
const only = process.argv[2];
for (const spec of HEADS) {
  if (only && spec.name !== only) continue;
  const head = buildHeadBase(files, spec.macroTargets);
  openEyes(head, spec.eyeOpening);
  const rig = buildRig(head);
  const hair = buildHair(head.skin, head.eyeCentres, head.corneaRadius, {
    browHairs: 10,
    lashes: 4,
    lowerLashes: 2,
    seed: 1,
    browLength: 1,
  });
  const mouth = mouthInterior(head, rig);
  const basis = basisTargets(head, rig, hair);
  const expr = expressionTargets(basis, expressions);
  const P = head.skin.positions;
  // The outer skin: triangles not all of whose vertices are mouth interior (primitives.ts splitSkin).
  const tris: number[] = [];
  for (let t = 0; t < head.skin.indices.length; t += 3) {
    const tri = [0, 1, 2].map((k) => head.skin.indices[t + k]!);
    if (!tri.every((v) => mouth.interior(v) > 0.5)) tris.push(...tri);
  }
  const nrm = (D: Float32Array | null, s: number, t: number) => {
    const p = (k: number, d: number) => P[3 * tris[t + k]! + d]! + (D ? s * D[3 * tris[t + k]! + d]! : 0);
    const u = [0, 1, 2].map((d) => p(1, d) - p(0, d)),
      w = [0, 1, 2].map((d) => p(2, d) - p(0, d));
    return [u[1]! * w[2]! - u[2]! * w[1]!, u[2]! * w[0]! - u[0]! * w[2]!, u[0]! * w[1]! - u[1]! * w[0]!];
  };
  const near = (v: number) => {
    let best = '',
      bd = Infinity;
    for (const a of rig.anchors) {
      const d = Math.hypot(
        P[3 * v]! - a.position[0],
        P[3 * v + 1]! - a.position[1],
        P[3 * v + 2]! - a.position[2],
      );
      if (d < bd) {
        bd = d;
        best = a.feature.replace(/Left|Right/, '');
      }
    }
    return best;
  };
  const line: string[] = [];
  let tot = 0;
  for (const id of EXPRESSION_IDS) {
    const D = expr.get(id)!.skin;
    for (const s of [Number(process.env.GAIN ?? 2.4)]) {
      let f = 0;
      const where: Record<string, number> = {};
      for (let t = 0; t < tris.length; t += 3) {
        const a = nrm(null, 0, t),
          b = nrm(D, s, t);
        if (a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]! < 0) {
          f++;
          const k = near(tris[t]!);
          where[k] = (where[k] ?? 0) + 1;
        }
      }
      const pct = (100 * f) / (tris.length / 3);
      tot = Math.max(tot, pct);
      line.push(`${id} ${pct.toFixed(2)} ${process.env.WHERE ? JSON.stringify(where) : ''}`);
    }
  }
  console.log(spec.name, 'max', tot.toFixed(2), '\n ' + line.join('\n '));
}
