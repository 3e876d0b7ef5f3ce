/**
 * The sculpted companion of a bundled head (`npm run heads` → public/heads/<name>.sculpted.glb): the
 * same Face primitives carrying MakeHuman's sculpted ARKit face units (the CC0 faceunits01 targets, the
 * ones the ARKit avatar carries) instead of the falloff regions, and the fitted map from the 54 feature
 * displacements to their weights, solved at the head's own anchors (the rig's, so Table 1 is asked at
 * the same vertices as in the regions path). The renderer fetches it only for `deformation: sculpted`
 * (src/render/sculpted.ts), so the default path costs nothing.
 *
 * File: one mesh `FaceSculpted` with the Face's four primitives in order (skin, hair, mouth, cavity),
 * each with its neutral POSITION (to check it belongs to the head) and one morph target per driven
 * shape (POSITION and NORMAL deltas, normalised int16 / int8, KHR_mesh_quantization), meshopt-compressed;
 * the map and its report in the node's `extras.emoface`.
 */
import { Document, Logger, NodeIO } from '@gltf-transform/core';
import { EXTMeshoptCompression, KHRMeshQuantization } from '@gltf-transform/extensions';
import { MeshoptEncoder } from 'meshoptimizer';
import { SCULPTED_FORMAT, SCULPTED_MESH, SCULPTED_PREFIX } from '../../src/render/sculpted-format.js';
import { arkitMapJson, fitArkitFace, type ArkitFit } from '../../src/rig/arkit-fit.js';
import type { LocatedAnchor } from '../../src/rig/arkit-anchors.js';
import { targetNormals } from '../../src/rig/normals.js';
import type { FeatureName } from '../../src/engine/index.js';
import type { ArkitMap as ArkitMapFile } from '../../src/generated/schema-types.js';
import type { HeadBase } from './base.js';
import type { HairPart } from './hair.js';
import type { SkinSubset } from './primitives.js';
import type { Rig } from './rig.js';
import { hairFromSkin, mouthParts } from './targets.js';

/** hm08 decimetres → metres (the faceunit offsets are in hm08 units). */
const DM_TO_M = 0.1;

/** What the companion is built from (scripts/heads/head.ts `buildHead` returns it). */
export interface SculptParts {
  readonly head: HeadBase;
  readonly rig: Rig;
  readonly hair: HairPart;
  readonly outer: SkinSubset;
  readonly cavity: SkinSubset;
}

/** A faceunit target: hm08 vertex indices and their offsets (dm), as `parseTarget` reads them. */
export interface FaceUnit {
  readonly indices: ArrayLike<number>;
  readonly offsets: ArrayLike<number>;
}

/** What {@link buildSculpted} returns. */
export interface SculptedCompanion {
  readonly glb: Uint8Array;
  /** The fitted map file (also in the glb). */
  readonly map: ArkitMapFile;
  readonly fit: ArkitFit;
}

/** The faceunit's deltas on a part (m per vertex, xyz), by the part's hm08 `source` (−1: none). */
function partDeltas(unit: FaceUnit, source: Int32Array): Float64Array {
  const at = new Map<number, number>();
  for (let i = 0; i < unit.indices.length; i++) at.set(unit.indices[i]!, i);
  const out = new Float64Array(3 * source.length);
  source.forEach((v, k) => {
    const i = v >= 0 ? at.get(v) : undefined;
    if (i === undefined) return;
    for (let d = 0; d < 3; d++) out[3 * k + d] = unit.offsets[3 * i + d]! * DM_TO_M;
  });
  return out;
}

const int16 = (d: ArrayLike<number>) =>
  Int16Array.from(d as ArrayLike<number> & Iterable<number>, (x) =>
    Math.round(Math.min(1, Math.max(-1, x)) * 32767),
  );
const int8 = (d: ArrayLike<number>) =>
  Int8Array.from(d as ArrayLike<number> & Iterable<number>, (x) =>
    Math.round(Math.min(1, Math.max(-1, x)) * 127),
  );

/**
 * Builds one head's companion. Deterministic: same parts and units, same bytes.
 * @param units ARKit name → faceunit (scripts/heads/arkit-avatar.ts `readFaceUnits`)
 * @param name the head's name, stored in the map's source
 */
export async function buildSculpted(
  parts: SculptParts,
  units: ReadonlyMap<string, FaceUnit>,
  name: string,
): Promise<SculptedCompanion> {
  const { head, rig, hair, outer, cavity } = parts;
  const skinDeltas = new Map<string, Float64Array>();
  for (const [shape, unit] of units) skinDeltas.set(shape, partDeltas(unit, head.skin.source));

  // The fit, at the rig's anchors (the vertices the regions path meets Table 1 at).
  const anchors = Object.fromEntries(
    rig.anchors.map((a) => [
      a.feature,
      { vertex: a.skinVertex, position: a.position, from: 'rig' } satisfies LocatedAnchor,
    ]),
  ) as Record<FeatureName, LocatedAnchor>;
  const fit = fitArkitFace({ positions: head.skin.positions, shapes: skinDeltas }, { anchors });
  const fitted = arkitMapJson(fit, {
    file: `${name}.sculpted.glb`,
    mesh: SCULPTED_MESH,
    vertices: outer.verts.length,
  });
  // Anchor vertices as numbered in the skin primitive (as the rig JSON numbers them).
  const map: ArkitMapFile = {
    ...fitted,
    anchors: Object.fromEntries(
      Object.entries(fitted.anchors as Record<string, { vertex: number }>).map(([f, a]) => [
        f,
        { ...a, vertex: outer.local.get(a.vertex)! },
      ]),
    ) as ArkitMapFile['anchors'],
  };
  const shapes = fit.retarget.map.shapes;

  // Per primitive (the Face's order: skin, hair, mouth, cavity): neutral positions, deltas and normal deltas.
  const mouth = mouthParts(head);
  const mouthCount = mouth.reduce((s, p) => s + p.source.length, 0);
  const mouthPositions = new Float32Array(3 * mouthCount);
  mouth.reduce((o, p) => (mouthPositions.set(p.positions, 3 * o), o + p.source.length), 0);
  const prims = [
    {
      name: 'skin',
      positions: outer.gather(head.skin.positions),
      pos: [] as Float32Array[],
      nor: [] as Float32Array[],
    },
    {
      name: 'hair',
      positions: Float32Array.from(hair.positions),
      pos: [] as Float32Array[],
      nor: [] as Float32Array[],
    },
    { name: 'mouth', positions: mouthPositions, pos: [] as Float32Array[], nor: [] as Float32Array[] },
    {
      name: 'cavity',
      positions: cavity.gather(head.skin.positions),
      pos: [] as Float32Array[],
      nor: [] as Float32Array[],
    },
  ];
  for (const shape of shapes) {
    const skin = skinDeltas.get(shape)!;
    const skinN = targetNormals(head.skin.positions, head.skin.indices, skin, 'exact');
    const m = new Float32Array(3 * mouthCount),
      mN = new Float32Array(3 * mouthCount);
    let o = 0;
    for (const p of mouth) {
      const d = partDeltas(units.get(shape)!, p.source);
      m.set(d, 3 * o);
      mN.set(targetNormals(p.positions, p.indices, d, 'exact'), 3 * o);
      o += p.source.length;
    }
    const s32 = Float32Array.from(skin),
      n32 = Float32Array.from(skinN);
    prims[0]!.pos.push(outer.gather(s32));
    prims[0]!.nor.push(outer.gather(n32));
    prims[1]!.pos.push(hairFromSkin(hair, s32));
    prims[1]!.nor.push(hairFromSkin(hair, n32));
    prims[2]!.pos.push(m);
    prims[2]!.nor.push(mN);
    prims[3]!.pos.push(cavity.gather(s32));
    prims[3]!.nor.push(cavity.gather(n32));
  }

  const doc = new Document();
  doc.getRoot().getAsset().generator = 'emoface scripts/heads/sculpted.ts';
  doc.createExtension(KHRMeshQuantization).setRequired(true);
  const buffer = doc.createBuffer();
  const mesh = doc.createMesh(SCULPTED_MESH);
  for (const p of prims) {
    const prim = doc
      .createPrimitive()
      .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(p.positions).setBuffer(buffer));
    shapes.forEach((shape, k) => {
      prim.addTarget(
        doc
          .createPrimitiveTarget(`${SCULPTED_PREFIX}${shape}`)
          .setAttribute(
            'POSITION',
            doc
              .createAccessor()
              .setType('VEC3')
              .setArray(int16(p.pos[k]!))
              .setNormalized(true)
              .setBuffer(buffer),
          )
          .setAttribute(
            'NORMAL',
            doc
              .createAccessor()
              .setType('VEC3')
              .setArray(int8(p.nor[k]!))
              .setNormalized(true)
              .setBuffer(buffer),
          ),
      );
    });
    mesh.addPrimitive(prim);
  }
  mesh
    .setWeights(shapes.map(() => 0))
    .setExtras({ targetNames: shapes.map((s) => `${SCULPTED_PREFIX}${s}`) });
  const node = doc
    .createNode(SCULPTED_MESH)
    .setMesh(mesh)
    .setExtras({
      emoface: {
        format: SCULPTED_FORMAT,
        head: name,
        source: 'MakeHuman faceunits01 (CC0) on the bundled head, fitted at its rig anchors',
        units: 'm',
        arkitMap: map,
      },
    });
  doc.createScene('Sculpted').addChild(node);
  await MeshoptEncoder.ready;
  doc
    .createExtension(EXTMeshoptCompression)
    .setRequired(true)
    .setEncoderOptions({ method: EXTMeshoptCompression.EncoderMethod.QUANTIZE });
  const glb = await new NodeIO()
    .setLogger(new Logger(Logger.Verbosity.ERROR))
    .registerExtensions([EXTMeshoptCompression, KHRMeshQuantization])
    .registerDependencies({ 'meshopt.encoder': MeshoptEncoder })
    .writeBinary(doc);
  return { glb, map, fit };
}
