/** A glTF fixture for the bad-input tests: one triangle in a mesh named "Box", no face, no ARKit shapes. */
import { Document, Logger, NodeIO } from '@gltf-transform/core';

/** The .glb bytes of a file with neither an emoface rig nor ARKit blendshapes. */
export async function noFaceGlb(): Promise<Buffer> {
  const doc = new Document();
  const buf = doc.createBuffer();
  const prim = doc.createPrimitive().setAttribute(
    'POSITION',
    doc
      .createAccessor()
      .setType('VEC3')
      .setArray(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]))
      .setBuffer(buf),
  );
  doc.createScene().addChild(doc.createNode('Box').setMesh(doc.createMesh('Box').addPrimitive(prim)));
  return Buffer.from(await new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR)).writeBinary(doc));
}
