/** Writes one head as a glb with glTF Transform: `Face` (all morph targets), `EyeLeft`, `EyeRight`. */
import { Document, NodeIO, type Material, type Primitive } from '@gltf-transform/core';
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
  /** Displacement per target name (same order for every primitive), xyz per vertex, m. */
  readonly targets: ReadonlyMap<string, Float32Array>;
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
      .setAttribute('NORMAL', doc.createAccessor().setType('VEC3').setArray(normals).setBuffer(buffer))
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

  const mesh = doc.createMesh('Face');
  for (const p of head.primitives) {
    const prim = primitive(p.positions, p.normals, p.colors, p.indices, p.material);
    for (const name of head.targetNames) {
      const d = p.targets.get(name);
      if (!d) throw new Error(`primitive ${p.name} lacks target ${name}`);
      const acc = doc.createAccessor().setType('VEC3').setArray(d).setSparse(true).setBuffer(buffer);
      prim.addTarget(doc.createPrimitiveTarget(name).setAttribute('POSITION', acc));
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
  return new NodeIO().writeBinary(doc);
}
