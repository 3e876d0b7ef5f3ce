/**
 * Does a built head fold what its rig folds? Rebuilds each named head's rig and baked expressions in
 * memory (unquantised, as the fold probe does, scripts/fold-probe.ts) and reads the same head's
 * `public/heads/<name>.glb` + `.rig.json` (as tests/rig.test.ts does: the skin primitive's positions and
 * the decoded expression targets, the glabella zone from the rig JSON's anchors), then prints per
 * expression and gain the fold-overs outside the forced glabella fold (src/rig/folds.ts) of both, the
 * triangles that fold in only one of them (skin vertex numbers and the nearest anchor), the largest
 * difference between the glb's target and the field (m), and whether the two glabella zones agree.
 * Exits 1 when any count differs.
 *
 * PNG=dir writes `<dir>/<head>-<expression>-<gain>.png` (scripts/fold-picture.ts) of what the file folds,
 * close up on the mouth (ZOOM=0 for the whole face), IDS=a,b limiting the expressions.
 *
 * Usage: [GAIN=1.2,2.4] [DIR=public/heads] [PNG=dir] [IDS=a,b] tsx scripts/fold-gap.ts [head ...]
 *        (default: male female; any head of the set by file stem, e.g. female-old-african)
 */
import { NodeIO } from '@gltf-transform/core';
import { KHRMeshQuantization } from '@gltf-transform/extensions';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { EXPRESSION_IDS } from '../src/engine/index.js';
import { countFolds, foldedTriangles, glabellaZone } from '../src/rig/folds.js';
import { foldPicture } from './fold-picture.js';
import { rigHead } from './heads/head.js';
import { splitSkin } from './heads/primitives.js';
import { nearestAnchor } from './heads/rig.js';
import { HEAD_SET, SET_TARGET_FILES } from './heads/set.js';
import { loadWheel, readSourceFiles } from './heads/source.js';
import { ENGINE_EXPRESSIONS, basisTargets, expressionTargets } from './heads/targets.js';

const dir = process.env['DIR'] ?? 'public/heads';
const gains = (process.env['GAIN'] ?? '1.2,2.4').split(',').map(Number);
const names = process.argv.slice(2).length ? process.argv.slice(2) : ['male', 'female'];
const ids = process.env['IDS'] ? process.env['IDS'].split(',') : EXPRESSION_IDS;
const pngDir = process.env['PNG'];
const zoom = process.env['ZOOM'] !== '0';
const files = readSourceFiles(loadWheel('.cache/anny'), SET_TARGET_FILES);
const io = new NodeIO().registerExtensions([KHRMeshQuantization]);
let differs = false;

for (const name of names) {
  const spec = HEAD_SET.find((s) => s.name === name);
  if (!spec) throw new Error(`no head "${name}"; known: ${HEAD_SET.map((s) => s.name).join(', ')}`);
  // In memory, as scripts/heads/head.ts `buildHead` builds it.
  const { head, rig, hair, mouth } = rigHead(files, spec);
  const expr = expressionTargets(basisTargets(head, rig, hair), ENGINE_EXPRESSIONS);
  const { outer } = splitSkin(head, mouth.interior);
  const P = head.skin.positions;
  const tris = Array.from(outer.indices, (k) => outer.verts[k]!);
  const anchor = (f: string) => rig.anchors.find((a) => a.feature === f)!.position;
  const zone = glabellaZone({
    positions: P,
    indices: tris,
    anchors: [anchor('BrowInnerLeft'), anchor('BrowInnerRight')],
  });

  // The file, as tests/rig.test.ts reads it.
  const doc = await io.read(`${dir}/${name}.glb`);
  const json = JSON.parse(readFileSync(`${dir}/${name}.rig.json`, 'utf8')) as {
    anchors: { feature: string; position: number[] }[];
  };
  const face = doc
    .getRoot()
    .listMeshes()
    .find((m) => m.getName() === 'Face')!;
  const targetNames = (face.getExtras() as { targetNames: string[] }).targetNames;
  const skin = face.listPrimitives()[0]!;
  const G = skin.getAttribute('POSITION')!.getArray()!;
  const GI = skin.getIndices()!.getArray()!;
  if (GI.length !== outer.indices.length || G.length !== 3 * outer.verts.length)
    throw new Error(`${name}: the glb's skin is not the rebuilt outer skin (run npm run heads)`);
  const at = (f: string) => json.anchors.find((a) => a.feature === f)!.position;
  const fileZone = glabellaZone({
    positions: G,
    indices: GI,
    anchors: [at('BrowInnerLeft'), at('BrowInnerRight')],
  });
  const zoneDiff = zone.filter((z, t) => z !== fileZone[t]).length;
  if (zoneDiff) differs = true;
  console.log(
    `${name}: ${GI.length / 3} triangles; glabella zone ${zone.filter(Boolean).length} (file ${fileZone.filter(Boolean).length}, ${zoneDiff} differ)`,
  );

  const near = (v: number) => {
    const a = nearestAnchor(P, rig.anchors, v);
    return `${a.feature} ${(1000 * a.distance).toFixed(1)} mm`;
  };
  const pct = (x: number) => (100 * x).toFixed(2);
  for (const id of ids) {
    const D = expr.get(id)!.skin;
    const acc = skin.listTargets()[targetNames.indexOf(id)]!.getAttribute('POSITION')!;
    const F = new Float64Array(3 * acc.getCount());
    const el: number[] = [];
    for (let v = 0; v < acc.getCount(); v++) F.set(acc.getElement(v, el), 3 * v);
    let err = 0;
    outer.verts.forEach((sv, i) => {
      for (let d = 0; d < 3; d++) err = Math.max(err, Math.abs(F[3 * i + d]! - D[3 * sv + d]!));
    });
    const cells = gains.map((gain) => {
      const mem = foldedTriangles({ positions: P, indices: tris, delta: D, gain });
      const file = foldedTriangles({ positions: G, indices: GI, delta: F, gain });
      const a = countFolds(mem, zone),
        b = countFolds(file, fileZone);
      if (a.folded !== b.folded || a.inZone !== b.inZone) differs = true;
      if (pngDir) {
        mkdirSync(pngDir, { recursive: true });
        const mouthY = (at('LipCornerLeft')[1]! + at('LipCornerRight')[1]!) / 2;
        const png = foldPicture({
          positions: G,
          indices: GI,
          delta: F,
          gain,
          folded: file,
          zone: fileZone,
          anchors: json.anchors.map((an) => an.position),
          ...(zoom ? { scale: 12000, centre: [0, mouthY + 0.008] as const } : {}),
        });
        writeFileSync(`${pngDir}/${name}-${id}-${gain}.png`, png);
      }
      const only = (x: boolean[], y: boolean[]) =>
        x.flatMap((f, t) =>
          f && !y[t] ? [`${tris.slice(3 * t, 3 * t + 3).join(',')} (${near(tris[3 * t]!)})`] : [],
        );
      const onlyFile = only(file, mem),
        onlyMem = only(mem, file);
      return (
        `${gain}: outside ${pct(a.outside)} / file ${pct(b.outside)} %` +
        (onlyFile.length ? `; only in the file: ${onlyFile.join('; ')}` : '') +
        (onlyMem.length ? `; only in memory: ${onlyMem.join('; ')}` : '')
      );
    });
    console.log(`  ${id.padEnd(12)} |file − field| ≤ ${err.toExponential(1)} m; ${cells.join(' | ')}`);
  }
}
process.exit(differs ? 1 : 0);
