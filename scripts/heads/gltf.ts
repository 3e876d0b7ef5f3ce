/** Writes one head as a glb with glTF Transform: `Face` (all morph targets), `EyeLeft`, `EyeRight`. */
import { Document, Logger, NodeIO, type Material, type Primitive } from '@gltf-transform/core';
import { compactNormals } from '../../src/rig/normals.js';
import type { EyeMesh } from './eyes.js';

/** One primitive of the Face mesh. */
export interface FacePrimitive {
  readonly name: string;
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  /** Linear RGB per vertex, 0…1 (stored as normalised bytes), or null for none. */
  readonly colors: Float32Array | null;
  readonly indices: Uint16Array | Uint32Array;
  readonly material: MaterialSpec;
  /** Texture coordinates (two per vertex, 0…1, stored as normalised uint16), or absent for none. */
  readonly uvs?: Float32Array;
  /** Displacement per target name (same order for every primitive), xyz per vertex, m. */
  readonly targets: ReadonlyMap<string, Float32Array>;
  /** Normal delta per target name (per metre for the basis targets, at weight 1 otherwise). */
  readonly normalTargets: ReadonlyMap<string, Float32Array>;
}

/** A metallic-roughness material. */
export interface MaterialSpec {
  readonly name: string;
  /** Linear RGBA. */
  readonly baseColor: readonly [number, number, number, number];
  readonly roughness: number;
  readonly doubleSided?: boolean;
}

/** Everything in one head file. */
export interface HeadFile {
  readonly primitives: readonly FacePrimitive[];
  readonly targetNames: readonly string[];
  readonly eyes: { readonly left: readonly number[]; readonly right: readonly number[] };
  readonly eyeMeshes: { readonly left: EyeMesh; readonly right: EyeMesh };
  readonly eyeMaterial: MaterialSpec;
  /** Stored as `extras.emoface` on the `Head` node. */
  readonly extras: Record<string, unknown>;
  readonly generator: string;
  /** Images stored as glTF textures (named; the skin shader finds them by name). */
  readonly images?: readonly { name: string; mimeType: string; data: Uint8Array }[];
  /**
   * Targets whose positions are stored as float32 with {@link FLOAT_TARGET_BITS} of mantissa instead of
   * normalised int16 ({@link TARGET_STEP}): the baked expressions (see {@link FLOAT_TARGET_BITS}).
   */
  readonly floatTargets?: readonly string[];
}

/** Quantisation step of the morph targets (m): normalised int16 over ±1 m (KHR_mesh_quantization). */
export const TARGET_STEP = 1 / 32767;
/**
 * Mantissa bits of the float32 targets ({@link HeadFile.floatTargets}): a relative error under 1.3 × 10⁻⁴
 * (≤ 1.7 µm on a baked expression's largest 13 mm move, against int16's 15 µm), the low bits zeroed so
 * the file compresses better. The baked expressions are played at gains up to 2.4, where int16's error
 * (2.4 × 15 µm = 37 µm) turned over triangles that the expression nearly collapses beside the lip
 * corners (female disgust: 6 more of 8164 at 2.4); with 12 bits the glb folds exactly the triangles
 * the unquantised field does (scripts/fold-gap.ts).
 */
export const FLOAT_TARGET_BITS = 12;
const QUANTIZED = 'emoface:q';

/** Float → normalised int (round to nearest), as KHR_mesh_quantization stores it. */
function quantize(
  values: Float32Array,
  max: number,
  Out: Int16ArrayConstructor | Int8ArrayConstructor,
): Int16Array | Int8Array {
  const out = new Out(values.length);
  for (let i = 0; i < values.length; i++) out[i] = Math.round(Math.min(1, Math.max(-1, values[i]!)) * max);
  return out;
}

/**
 * glTF Transform writes sparse values of normalised accessors wrongly, so quantised accessors are
 * written as plain integers and marked normalised here, in the glb's JSON chunk (min/max stay in
 * integer units, as the spec wants for normalised accessors).
 */
function markNormalized(glb: Uint8Array): Uint8Array {
  const view = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLength))) as {
    accessors: {
      name?: string;
      componentType: number;
      normalized?: boolean;
      min?: number[];
      max?: number[];
    }[];
    extensionsUsed?: string[];
    extensionsRequired?: string[];
  };
  for (const a of json.accessors) {
    if (a.name !== QUANTIZED) continue;
    delete a.name;
    a.normalized = true;
  }
  json.extensionsUsed = [...(json.extensionsUsed ?? []), 'KHR_mesh_quantization'];
  json.extensionsRequired = [...(json.extensionsRequired ?? []), 'KHR_mesh_quantization'];
  let text = JSON.stringify(json);
  while (text.length % 4 !== 0) text += ' ';
  const jsonBytes = new TextEncoder().encode(text);
  const rest = glb.subarray(20 + jsonLength);
  const out = new Uint8Array(20 + jsonBytes.length + rest.length);
  const o = new DataView(out.buffer);
  out.set(glb.subarray(0, 12));
  o.setUint32(8, out.length, true);
  o.setUint32(12, jsonBytes.length, true);
  o.setUint32(16, 0x4e4f534a, true);
  out.set(jsonBytes, 20);
  out.set(rest, 20 + jsonBytes.length);
  return out;
}

function toBytes(colors: Float32Array): Uint8Array {
  return Uint8Array.from(colors, (c) => Math.round(Math.min(1, Math.max(0, c)) * 255));
}

/** Builds the glb bytes. Deterministic: same input, same bytes. */
export async function writeHeadGlb(head: HeadFile): Promise<Uint8Array> {
  const doc = new Document();
  doc.getRoot().getAsset().generator = head.generator;
  const buffer = doc.createBuffer();
  const materials = new Map<string, Material>();
  const material = (m: MaterialSpec) => {
    let mat = materials.get(m.name);
    if (!mat) {
      mat = doc
        .createMaterial(m.name)
        .setBaseColorFactor([...m.baseColor])
        .setMetallicFactor(0)
        .setRoughnessFactor(m.roughness)
        .setDoubleSided(m.doubleSided ?? false);
      materials.set(m.name, mat);
    }
    return mat;
  };
  const primitive = (
    positions: Float32Array,
    normals: Float32Array,
    colors: Float32Array | null,
    indices: Uint16Array | Uint32Array,
    mat: MaterialSpec,
  ): Primitive => {
    const prim = doc
      .createPrimitive()
      .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(positions).setBuffer(buffer))
      .setAttribute(
        'NORMAL',
        doc
          .createAccessor(QUANTIZED)
          .setType('VEC3')
          .setArray(quantize(normals, 127, Int8Array))
          .setBuffer(buffer),
      )
      .setIndices(doc.createAccessor().setType('SCALAR').setArray(indices).setBuffer(buffer))
      .setMaterial(material(mat));
    if (colors) {
      prim.setAttribute(
        'COLOR_0',
        doc.createAccessor().setType('VEC3').setArray(toBytes(colors)).setNormalized(true).setBuffer(buffer),
      );
    }
    return prim;
  };

  /**
   * Normalised int8 where every component fits in ±1 (step 1/127: the expressions and blinks), else
   * sparse float32 with components under 0.05 dropped and 6 bits of mantissa (the basis targets, per
   * metre: at a 5 cm move that is under 0.15°, and under 0.8 % of the delta).
   */
  const normalDelta = (d: Float32Array) => {
    let max = 0;
    for (const x of d) max = Math.max(max, Math.abs(x));
    const acc = doc.createAccessor(max <= 1 ? QUANTIZED : undefined).setType('VEC3');
    return acc
      .setArray(max <= 1 ? quantize(d, 127, Int8Array) : compactNormals(d, 0.05, 6))
      .setSparse(true)
      .setBuffer(buffer);
  };

  for (const im of head.images ?? []) doc.createTexture(im.name).setImage(im.data).setMimeType(im.mimeType);
  const mesh = doc.createMesh('Face');
  const floatTargets = new Set(head.floatTargets ?? []);
  for (const p of head.primitives) {
    const prim = primitive(p.positions, p.normals, p.colors, p.indices, p.material);
    if (p.uvs) {
      const uv = Uint16Array.from(p.uvs, (x) => Math.round(Math.min(1, Math.max(0, x)) * 65535));
      prim.setAttribute(
        'TEXCOORD_0',
        doc.createAccessor().setType('VEC2').setArray(uv).setNormalized(true).setBuffer(buffer),
      );
    }
    for (const name of head.targetNames) {
      const d = p.targets.get(name);
      if (!d) throw new Error(`primitive ${p.name} lacks target ${name}`);
      const float = floatTargets.has(name);
      const acc = doc
        .createAccessor(float ? undefined : QUANTIZED)
        .setType('VEC3')
        .setArray(float ? compactNormals(d, 0, FLOAT_TARGET_BITS) : quantize(d, 32767, Int16Array))
        .setSparse(true)
        .setBuffer(buffer);
      const nd = p.normalTargets.get(name);
      if (!nd) throw new Error(`primitive ${p.name} lacks the normals of target ${name}`);
      prim.addTarget(
        doc.createPrimitiveTarget(name).setAttribute('POSITION', acc).setAttribute('NORMAL', normalDelta(nd)),
      );
    }
    mesh.addPrimitive(prim);
  }
  mesh.setWeights(head.targetNames.map(() => 0));
  mesh.setExtras({ targetNames: [...head.targetNames] });

  const root = doc.createNode('Head').setExtras({ emoface: head.extras });
  root.addChild(doc.createNode('Face').setMesh(mesh));
  for (const side of ['left', 'right'] as const) {
    const e = head.eyeMeshes[side];
    const eyeMesh = doc.createMesh(side === 'left' ? 'EyeLeftMesh' : 'EyeRightMesh');
    eyeMesh.addPrimitive(primitive(e.positions, e.normals, e.colors, e.indices, head.eyeMaterial));
    const c = head.eyes[side];
    root.addChild(
      doc
        .createNode(side === 'left' ? 'EyeLeft' : 'EyeRight')
        .setTranslation([c[0]!, c[1]!, c[2]!])
        .setMesh(eyeMesh),
    );
  }
  doc.createScene('HeadScene').addChild(root);
  return markNormalized(await new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR)).writeBinary(doc));
}
