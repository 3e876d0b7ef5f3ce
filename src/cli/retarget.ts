/**
 * `npm run -s retarget -- <avatar.glb> [--out map.json] [--embed avatar-out.glb]`
 *
 * Fits an ARKit avatar once (src/rig/arkit-fit.ts): locates the 18 anchors from its neutral mesh and
 * ARKit deltas, solves the linear map from the 54 feature displacements to its ARKit weights, and prints
 * the fit per expression (residual at the anchors in mm, at gains 1.2 and 2.4, and the shapes that
 * saturate). `--out` writes the map; `--embed` writes a copy of the avatar with the map inside
 * (`extras.emoface.arkitMap`), which the viewer, the study, the render command and `<emoface-head>` load
 * as is. Fits are cached by file hash in `.cache/retarget/`. Exit 2 with one line for bad input.
 */
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { basename, join } from 'node:path';
import { parseArgs } from 'node:util';
import { Logger, NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { MeshoptDecoder, MeshoptEncoder } from 'meshoptimizer';
import { arkitMapJson, fitArkitFace } from '../rig/arkit-fit.js';
import { embedArkitMap, readArkitFace } from '../rig/arkit-gltf.js';
import type { ExpressionFit } from '../rig/retarget.js';

const USAGE = 'usage: npm run -s retarget -- <avatar.glb> [--out map.json] [--embed avatar-out.glb]';
const CACHE = '.cache/retarget';

/** The glTF reader/writer with every extension glTF Transform knows and the meshopt codecs. */
export async function avatarIO(): Promise<NodeIO> {
  await Promise.all([MeshoptDecoder.ready, MeshoptEncoder.ready]);
  return new NodeIO()
    .setLogger(new Logger(Logger.Verbosity.ERROR))
    .registerExtensions(ALL_EXTENSIONS)
    .registerDependencies({ 'meshopt.decoder': MeshoptDecoder, 'meshopt.encoder': MeshoptEncoder });
}

/** The printed table. */
export function fitTable(map: {
  rank: number;
  shapes: string[];
  stillShapes: string[];
  unreachable: string[];
  fits: ExpressionFit[];
}): string {
  const lines = [
    `shapes ${map.shapes.length}, rank ${map.rank}` +
      (map.stillShapes.length ? `; moving no anchor: ${map.stillShapes.join(', ')}` : '') +
      (map.unreachable.length ? `; UNREACHABLE (no shape moves them): ${map.unreachable.join(', ')}` : ''),
    'expression     gain  asked mm  max residual mm  rms mm  worst anchor     saturated',
  ];
  for (const f of map.fits)
    lines.push(
      `${f.id.padEnd(14)} ${f.gain.toFixed(1).padStart(4)}  ${f.targetMm.toFixed(1).padStart(8)}  ${f.maxResidualMm.toFixed(1).padStart(15)}  ${f.rmsResidualMm.toFixed(1).padStart(6)}  ${f.worstFeature.padEnd(15)}  ${f.saturated.join(' ') || '-'}`,
    );
  return lines.join('\n');
}

async function main(argv: string[]): Promise<void> {
  const { values, positionals } = parseArgs({
    args: argv,
    options: { out: { type: 'string' }, embed: { type: 'string' } },
    allowPositionals: true,
  });
  if (positionals.length !== 1) throw new Error(`give one avatar file; ${USAGE}`);
  const file = positionals[0]!;
  if (!existsSync(file)) throw new Error(`${file}: no such file; ${USAGE}`);
  const bytes = new Uint8Array(readFileSync(file));
  const io = await avatarIO();
  let doc;
  try {
    doc = await io.readBinary(bytes);
  } catch (e) {
    throw new Error(`${file}: cannot read it as a glb: ${e instanceof Error ? e.message : String(e)}`);
  }
  const hash = createHash('sha256').update(bytes).digest('hex').slice(0, 16);
  const cached = join(CACHE, `${hash}.map.json`);
  let map: ReturnType<typeof arkitMapJson> & Parameters<typeof fitTable>[0];
  if (existsSync(cached)) {
    map = JSON.parse(readFileSync(cached, 'utf8')) as typeof map;
    console.error(`(fit cached in ${cached})`);
  } else {
    const face = readArkitFace(doc);
    const fit = fitArkitFace(face);
    map = arkitMapJson(fit, {
      file: basename(file),
      mesh: face.mesh,
      vertices: face.vertexCount,
    }) as typeof map;
    mkdirSync(CACHE, { recursive: true });
    writeFileSync(cached, JSON.stringify(map, null, 2) + '\n');
  }
  console.log(fitTable(map));
  if (values.out) {
    writeFileSync(values.out, JSON.stringify(map, null, 2) + '\n');
    console.log(`map written to ${values.out}`);
  }
  if (values.embed) {
    embedArkitMap(doc, map);
    writeFileSync(values.embed, await io.writeBinary(doc));
    console.log(`avatar with the map written to ${values.embed}`);
  }
}

main(process.argv.slice(2)).catch((e: unknown) => {
  console.error(`emoface retarget: ${e instanceof Error ? e.message : String(e)}`);
  process.exit(2);
});
