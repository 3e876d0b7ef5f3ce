/**
 * The fixture's other encodings, made from the same glTF document or its glb: Draco
 * (KHR_draco_mesh_compression, encoded by draco3dgltf) and VRM 1.0 / 0.x (the VRMC_vrm and VRM
 * extensions written into the glb's JSON, humanoid bones mapped from the MakeHuman standard rig). Same
 * input, same bytes.
 */
import { createRequire } from 'node:module';
import { Logger, NodeIO, type Document } from '@gltf-transform/core';
import { KHRDracoMeshCompression } from '@gltf-transform/extensions';

interface DracoModules {
  createEncoderModule(): Promise<unknown>;
  createDecoderModule(): Promise<unknown>;
}

/** The Draco-compressed glb of `doc` (positions at 16 bits over the bounds: 0.03 mm on 1.7 m). */
export async function dracoGlb(doc: Document): Promise<Uint8Array> {
  const draco3d = createRequire(import.meta.url)('draco3dgltf') as DracoModules;
  const ext = doc
    .createExtension(KHRDracoMeshCompression)
    .setRequired(true)
    .setEncoderOptions({
      method: KHRDracoMeshCompression.EncoderMethod.SEQUENTIAL,
      quantizationBits: { POSITION: 16, NORMAL: 12, COLOR: 10, TEX_COORD: 14, GENERIC: 16 },
    });
  const io = new NodeIO()
    .setLogger(new Logger(Logger.Verbosity.ERROR))
    .registerExtensions([KHRDracoMeshCompression])
    .registerDependencies({
      'draco3d.encoder': await draco3d.createEncoderModule(),
      'draco3d.decoder': await draco3d.createDecoderModule(),
    });
  try {
    return await io.writeBinary(doc);
  } finally {
    ext.dispose();
  }
}

/** VRM humanoid bone → MakeHuman standard rig bone (renamed ones by their new names). */
export const VRM_BONES: Readonly<Record<string, string>> = {
  hips: 'Hips',
  spine: 'spine04',
  chest: 'spine02',
  neck: 'Neck',
  head: 'Head',
  leftEye: 'LeftEye',
  rightEye: 'RightEye',
  leftShoulder: 'clavicle.L',
  leftUpperArm: 'upperarm01.L',
  leftLowerArm: 'lowerarm01.L',
  leftHand: 'wrist.L',
  rightShoulder: 'clavicle.R',
  rightUpperArm: 'upperarm01.R',
  rightLowerArm: 'lowerarm01.R',
  rightHand: 'wrist.R',
  leftUpperLeg: 'upperleg01.L',
  leftLowerLeg: 'lowerleg01.L',
  leftFoot: 'foot.L',
  rightUpperLeg: 'upperleg01.R',
  rightLowerLeg: 'lowerleg01.R',
  rightFoot: 'foot.R',
};

interface GltfJson {
  nodes: { name?: string; rotation?: number[] }[];
  extensionsUsed?: string[];
  extensions?: Record<string, unknown>;
}

/** Rewrites the JSON chunk of a glb. */
function patchGlb(glb: Uint8Array, patch: (json: GltfJson) => void): Uint8Array {
  const view = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLength))) as GltfJson;
  patch(json);
  let text = new TextEncoder().encode(JSON.stringify(json));
  const padded = Math.ceil(text.length / 4) * 4;
  const chunk = new Uint8Array(padded).fill(0x20);
  chunk.set(text);
  text = chunk;
  const rest = glb.subarray(20 + jsonLength);
  const out = new Uint8Array(12 + 8 + padded + rest.length);
  const ov = new DataView(out.buffer);
  out.set(glb.subarray(0, 12));
  ov.setUint32(8, out.length, true);
  ov.setUint32(12, padded, true);
  ov.setUint32(16, 0x4e4f534a, true); // "JSON"
  out.set(text, 20);
  out.set(rest, 20 + padded);
  return out;
}

const META_TITLE = 'MakeHuman ARKit avatar (emoface test fixture)';
const CC0 = 'https://creativecommons.org/publicdomain/zero/1.0/';

/** The glb as VRM 1.0 (VRMC_vrm: meta and humanoid; faces +z as VRM 1.0 does). */
export function vrm1(glb: Uint8Array): Uint8Array {
  return patchGlb(glb, (json) => {
    const node = (name: string) => json.nodes.findIndex((n) => n.name === name);
    json.extensionsUsed = [...(json.extensionsUsed ?? []), 'VRMC_vrm'];
    json.extensions = {
      ...json.extensions,
      VRMC_vrm: {
        specVersion: '1.0',
        meta: {
          name: META_TITLE,
          version: '1',
          authors: ['MakeHuman (CC0)', 'emoface'],
          // VRM 1.0 requires its own licence document here; the CC0 grant is the "other" licence.
          licenseUrl: 'https://vrm.dev/licenses/1.0/',
          otherLicenseUrl: CC0,
          avatarPermission: 'everyone',
          commercialUsage: 'corporation',
          allowRedistribution: true,
          modification: 'allowModificationRedistribution',
          creditNotation: 'unnecessary',
        },
        humanoid: {
          humanBones: Object.fromEntries(Object.entries(VRM_BONES).map(([b, n]) => [b, { node: node(n) }])),
        },
      },
    };
  });
}

/** The glb as VRM 0.x (the VRM extension; turned to face −z, as VRM 0.x files do). */
export function vrm0(glb: Uint8Array): Uint8Array {
  return patchGlb(glb, (json) => {
    const node = (name: string) => json.nodes.findIndex((n) => n.name === name);
    json.nodes[node('Avatar')]!.rotation = [0, 1, 0, 0];
    json.extensionsUsed = [...(json.extensionsUsed ?? []), 'VRM'];
    json.extensions = {
      ...json.extensions,
      VRM: {
        specVersion: '0.0',
        exporterVersion: 'emoface scripts/heads/avatar-variants.ts',
        meta: {
          title: META_TITLE,
          version: '1',
          author: 'MakeHuman (CC0), emoface',
          licenseName: 'CC0',
          otherLicenseUrl: CC0,
        },
        humanoid: {
          humanBones: Object.entries(VRM_BONES).map(([bone, n]) => ({
            bone,
            node: node(n),
            useDefaultValues: true,
          })),
        },
        blendShapeMaster: { blendShapeGroups: [] },
        materialProperties: [],
      },
    };
  });
}
