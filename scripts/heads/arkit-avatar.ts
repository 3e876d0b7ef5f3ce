/**
 * The CC0 full-body ARKit avatar (`npm run heads` → public/avatars/): MakeHuman's hm08 base mesh
 * standing at the origin, skinned to the MakeHuman standard skeleton with its CC0 weights, carrying
 * MakeHuman's own 52 sculpted ARKit face units (`anny/data/faceunits01/targets/faceunits/`) as morph
 * targets — shapes emoface did not make, so the retargeting is tested on someone else's sculpting.
 *
 * Layout as such exports have it: separate meshes `HeadMesh` (skin above the neck, all 52 targets),
 * `Teeth` (teeth and tongue, the same 52 targets), `BodyMesh`, `EyeLeft` and `EyeRight` (on the
 * `LeftEye`/`RightEye` bones); a `Head` bone; metres, +y up, facing +z.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Document, Logger, NodeIO, type Material, type Node as GltfNode } from '@gltf-transform/core';
import { EXTMeshoptCompression, EXTTextureWebP, KHRTextureBasisu } from '@gltf-transform/extensions';
import { unzipSync } from 'fflate';
import { MeshoptEncoder } from 'meshoptimizer';
import { ARKIT_SHAPES } from '../../src/render/arkit.js';
import { vertexNormals } from '../../src/rig/geometry.js';
import { arkitMapJson, fitArkitFace } from '../../src/rig/arkit-fit.js';
import { dracoGlb, vrm0, vrm1 } from './avatar-variants.js';
import { buildEye, srgbToLinear } from './eyes.js';
import { avatarSkinImage, encodeJpegRgba } from './avatar-skin.js';
import { compactFaces, compactFacesUv, parseObj, parseTarget, type ObjMesh } from './obj.js';
import { WHEEL, sourceText, type SourceFiles } from './source.js';
import { encodeKtx2, encodeWebp } from './texture-codecs.js';

/** Folder of the faceunits inside the wheel. */
export const FACEUNITS_DIR = 'anny/data/faceunits01/targets/faceunits/';
/** The avatar's file name in public/avatars/. */
export const AVATAR_FILE = 'mh-arkit.glb';
/** hm08 decimetres → metres. */
const DM_TO_M = 0.1;
/** hm08 body vertices are 0…13379; helpers (eyes, teeth, tongue, lashes…) follow. */
const BODY_VERTEX_COUNT = 13380;
/** The head mesh is the skin above this height relative to the eye centres (m), as for the bundled heads. */
const NECK_SPLIT = -0.165;
/** Bones renamed to the names avatar exports use. */
const BONE_NAMES: Readonly<Record<string, string>> = {
  root: 'Hips',
  head: 'Head',
  neck01: 'Neck',
  'eye.L': 'LeftEye',
  'eye.R': 'RightEye',
};

/** The faceunit targets, read straight out of the wheel (ARKit name → sparse offsets in dm). */
export function readFaceUnits(cacheDir: string): Map<string, ReturnType<typeof parseTarget>> {
  const wheel = new Uint8Array(readFileSync(join(cacheDir, WHEEL.name)));
  const files = unzipSync(wheel, { filter: (f) => f.name.startsWith(FACEUNITS_DIR) });
  const out = new Map<string, ReturnType<typeof parseTarget>>();
  for (const name of ARKIT_SHAPES) {
    const data = files[`${FACEUNITS_DIR}${name}.target`];
    if (!data) throw new Error(`${WHEEL.name} has no ${FACEUNITS_DIR}${name}.target`);
    out.set(name, parseTarget(new TextDecoder().decode(data)));
  }
  return out;
}

interface Rig {
  readonly [bone: string]: {
    parent?: string;
    head: { strategy: string; cube_name?: string; vertex_index?: number; vertex_indices?: number[] };
  };
}

/** One mesh of the avatar before writing. */
interface Part {
  readonly name: string;
  /** hm08 vertex per part vertex. */
  readonly source: Int32Array;
  readonly indices: Uint32Array;
  readonly material: string;
  readonly morphs: boolean;
  /** TEXCOORD_0 (two per vertex), for the textured skin parts. */
  readonly uvs?: Float32Array;
}

function groupIds(groups: Record<string, [number, number][]>, name: string): number[] {
  const r = groups[name];
  if (!r) throw new Error(`basemesh_vertex_groups.json has no group "${name}"`);
  const out: number[] = [];
  for (const [a, b] of r) for (let i = a; i <= b; i++) out.push(i);
  return out;
}

function part(
  obj: ObjMesh,
  name: string,
  material: string,
  morphs: boolean,
  keep: (f: number, verts: readonly number[]) => boolean,
  textured = false,
): Part {
  if (textured) {
    const { source, indices: tris, uvs } = compactFacesUv(obj, keep);
    return { name, source: Int32Array.from(source), indices: Uint32Array.from(tris), material, morphs, uvs };
  }
  const { source, indices: tris } = compactFaces(obj, keep);
  return { name, source: Int32Array.from(source), indices: Uint32Array.from(tris), material, morphs };
}

/** What {@link buildArkitAvatar} returns. */
export interface ArkitAvatar {
  /** The uncompressed glb. */
  readonly glb: Uint8Array;
  /** The same document with EXT_meshopt_compression and its skin map as WebP (EXT_texture_webp). */
  readonly meshopt: Uint8Array;
  /** EXT_meshopt_compression with the skin map as KTX2 / Basis Universal (KHR_texture_basisu). */
  readonly ktx2: Uint8Array;
  /** The skin map's bytes: JPEG (glb, Draco, VRM), WebP and KTX2. */
  readonly textures: { readonly jpeg: Uint8Array; readonly webp: Uint8Array; readonly ktx2: Uint8Array };
  /** The same document with KHR_draco_mesh_compression (JPEG skin map). */
  readonly draco: Uint8Array;
  /** The glb as VRM 1.0 and as VRM 0.x (avatar-variants.ts). */
  readonly vrm1: Uint8Array;
  readonly vrm0: Uint8Array;
  /** Neutral positions of the head mesh (m) and its ARKit deltas, for the retargeting. */
  /** The fitted map (the file `npm run retarget` writes), also in the glb's `Avatar` extras. */
  readonly map: object;
  readonly face: {
    readonly positions: Float64Array;
    readonly shapes: Map<string, Float64Array>;
    readonly source: Int32Array;
  };
}

/**
 * Builds the avatar. Deterministic: same wheel, same bytes.
 * @param files the wheel's mpfb2 files (`readSourceFiles`)
 * @param cacheDir where the wheel is (for the faceunits)
 */
export async function buildArkitAvatar(files: SourceFiles, cacheDir: string): Promise<ArkitAvatar> {
  const obj = parseObj(sourceText(files, '3dobjs/base.obj'));
  const groups = JSON.parse(sourceText(files, 'mesh_metadata/basemesh_vertex_groups.json')) as Record<
    string,
    [number, number][]
  >;
  const rig = JSON.parse(sourceText(files, 'rigs/standard/rig.default.json')) as Rig;
  const weights = (
    JSON.parse(sourceText(files, 'rigs/standard/weights.default.json')) as {
      weights: Record<string, [number, number][]>;
    }
  ).weights;
  const units = readFaceUnits(cacheDir);

  // Metres, standing on y = 0.
  const P = Float64Array.from(obj.positions, (x) => x * DM_TO_M);
  let minY = Infinity;
  for (let v = 0; v < BODY_VERTEX_COUNT; v++) minY = Math.min(minY, P[3 * v + 1]!);
  for (let v = 0; v < P.length / 3; v++) P[3 * v + 1]! -= minY;
  const mean = (ids: readonly number[]) => {
    const m = [0, 0, 0];
    for (const i of ids) for (let k = 0; k < 3; k++) m[k]! += P[3 * i + k]! / ids.length;
    return m as [number, number, number];
  };
  const eyeL = mean(groupIds(groups, 'joint-l-eye'));
  const eyeR = mean(groupIds(groups, 'joint-r-eye'));
  const splitY = (eyeL[1] + eyeR[1]) / 2 + NECK_SPLIT;

  // Parts.
  const inGroup = (g: string) => (f: number) => obj.faceGroups[f] === g;
  const head = part(
    obj,
    'HeadMesh',
    'Skin',
    true,
    (f, vs) => inGroup('body')(f) && vs.every((v) => P[3 * v + 1]! > splitY),
    true,
  );
  const body = part(
    obj,
    'BodyMesh',
    'Skin',
    false,
    (f, vs) => inGroup('body')(f) && !vs.every((v) => P[3 * v + 1]! > splitY),
    true,
  );
  const teeth = part(obj, 'Teeth', 'Teeth', true, (f) =>
    ['helper-upper-teeth', 'helper-lower-teeth', 'helper-tongue'].includes(obj.faceGroups[f]!),
  );

  // Normals over the whole skin so the head/body seam is smooth.
  const skinAll = part(obj, 'skin', 'Skin', false, inGroup('body'));
  const skinPos = Float64Array.from(
    { length: 3 * skinAll.source.length },
    (_, i) => P[3 * skinAll.source[Math.floor(i / 3)]! + (i % 3)]!,
  );
  const skinNormals = vertexNormals(skinPos, skinAll.indices);
  const normalOf = new Map<number, number>();
  skinAll.source.forEach((v, k) => normalOf.set(v, k));

  // Skeleton: joint world positions (rest pose, no rotations).
  const bones = Object.keys(rig);
  const jointPos = new Map<string, [number, number, number]>();
  for (const b of bones) {
    const h = rig[b]!.head;
    const p =
      h.strategy === 'CUBE'
        ? mean(groupIds(groups, h.cube_name!))
        : h.strategy === 'VERTEX'
          ? mean([h.vertex_index!])
          : mean(h.vertex_indices!);
    jointPos.set(b, p);
  }
  // Per vertex: the four largest bone weights, normalised.
  const perVertex = new Map<number, [number, number][]>();
  bones.forEach((b, j) => {
    for (const [v, w] of weights[b] ?? []) {
      let l = perVertex.get(v);
      if (!l) perVertex.set(v, (l = []));
      l.push([j, w]);
    }
  });
  const rootJoint = bones.indexOf('root');
  const skinOf = (p: Part) => {
    const joints = new Uint16Array(4 * p.source.length);
    const ws = new Float32Array(4 * p.source.length);
    p.source.forEach((v, k) => {
      const l = [...(perVertex.get(v) ?? [])].sort((a, b) => b[1] - a[1] || a[0] - b[0]).slice(0, 4);
      if (l.length === 0) l.push([rootJoint, 1]);
      const s = l.reduce((t, [, w]) => t + w, 0);
      l.forEach(([j, w], i) => {
        joints[4 * k + i] = j;
        ws[4 * k + i] = w / s;
      });
    });
    return { joints, weights: ws };
  };

  // Documents.
  const doc = new Document();
  doc.getRoot().getAsset().generator = 'emoface scripts/heads/arkit-avatar.ts';
  const buffer = doc.createBuffer();
  const mats = new Map<string, Material>();
  const material = (name: string, srgb: readonly [number, number, number], roughness: number) => {
    const m = doc
      .createMaterial(name)
      .setBaseColorFactor([...srgbToLinear(srgb), 1])
      .setMetallicFactor(0)
      .setRoughnessFactor(roughness);
    mats.set(name, m);
    return m;
  };
  // The skin colour map (avatar-skin.ts) on the hm08 uv layout; the factor stays white.
  const skinImage = avatarSkinImage(files.get('textures/mpfb_lips.jpg')!);
  const textures = {
    jpeg: encodeJpegRgba(skinImage, 90),
    webp: await encodeWebp(skinImage, { quality: 90 }),
    ktx2: await encodeKtx2(skinImage),
  };
  const skinMap = doc.createTexture('SkinColor').setImage(textures.jpeg).setMimeType('image/jpeg');
  material('Skin', [1, 1, 1], 0.55).setBaseColorTexture(skinMap);
  material('Teeth', [0.86, 0.84, 0.78], 0.3);
  const eyeMat = doc
    .createMaterial('Eye')
    .setBaseColorFactor([1, 1, 1, 1])
    .setMetallicFactor(0)
    .setRoughnessFactor(0.08);

  const nodes = new Map<string, GltfNode>();
  for (const b of bones) nodes.set(b, doc.createNode(BONE_NAMES[b] ?? b));
  for (const b of bones) {
    const parent = rig[b]!.parent;
    const p = jointPos.get(b)!;
    const pp = parent ? jointPos.get(parent)! : [0, 0, 0];
    nodes.get(b)!.setTranslation([p[0] - pp[0]!, p[1] - pp[1]!, p[2] - pp[2]!]);
    if (parent) nodes.get(parent)!.addChild(nodes.get(b)!);
  }
  const ibm = new Float32Array(16 * bones.length);
  bones.forEach((b, j) => {
    const p = jointPos.get(b)!;
    ibm.set([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -p[0], -p[1], -p[2], 1], 16 * j);
  });
  const skin = doc.createSkin('Skeleton').setSkeleton(nodes.get('root')!);
  skin.setInverseBindMatrices(doc.createAccessor().setType('MAT4').setArray(ibm).setBuffer(buffer));
  for (const b of bones) skin.addJoint(nodes.get(b)!);

  const scene = doc.createScene('Avatar');
  const avatar = doc.createNode('Avatar');
  scene.addChild(avatar);
  avatar.addChild(nodes.get('root')!);

  const faceShapes = new Map<string, Float64Array>();
  for (const p of [head, teeth, body]) {
    const n = p.source.length;
    const pos = new Float32Array(3 * n);
    const nor = new Float32Array(3 * n);
    const own =
      p.morphs && p.name === 'Teeth'
        ? vertexNormals(
            Float64Array.from({ length: 3 * n }, (_, i) => P[3 * p.source[Math.floor(i / 3)]! + (i % 3)]!),
            p.indices,
          )
        : null;
    p.source.forEach((v, k) => {
      for (let d = 0; d < 3; d++) pos[3 * k + d] = P[3 * v + d]!;
      const s = normalOf.get(v);
      for (let d = 0; d < 3; d++)
        nor[3 * k + d] = own ? own[3 * k + d]! : s !== undefined ? skinNormals[3 * s + d]! : 0;
    });
    const { joints, weights: ws } = skinOf(p);
    const prim = doc
      .createPrimitive()
      .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(pos).setBuffer(buffer))
      .setAttribute('NORMAL', doc.createAccessor().setType('VEC3').setArray(nor).setBuffer(buffer))
      .setAttribute('JOINTS_0', doc.createAccessor().setType('VEC4').setArray(joints).setBuffer(buffer))
      .setAttribute('WEIGHTS_0', doc.createAccessor().setType('VEC4').setArray(ws).setBuffer(buffer))
      .setIndices(doc.createAccessor().setType('SCALAR').setArray(p.indices).setBuffer(buffer))
      .setMaterial(mats.get(p.material)!);
    if (p.uvs)
      prim.setAttribute('TEXCOORD_0', doc.createAccessor().setType('VEC2').setArray(p.uvs).setBuffer(buffer));
    const mesh = doc.createMesh(p.name).addPrimitive(prim);
    if (p.morphs) {
      // hm08 vertex → its part vertices (more than one where a uv seam split it).
      const index = new Map<number, number[]>();
      p.source.forEach((v, k) => {
        const l = index.get(v);
        if (l) l.push(k);
        else index.set(v, [k]);
      });
      for (const name of ARKIT_SHAPES) {
        const t = units.get(name)!;
        const d = new Float32Array(3 * n);
        for (let i = 0; i < t.indices.length; i++)
          for (const k of index.get(t.indices[i]!) ?? [])
            for (let c = 0; c < 3; c++) d[3 * k + c] = t.offsets[3 * i + c]! * DM_TO_M;
        prim.addTarget(
          doc
            .createPrimitiveTarget(name)
            .setAttribute(
              'POSITION',
              doc.createAccessor().setType('VEC3').setArray(d).setSparse(true).setBuffer(buffer),
            ),
        );
        if (p === head) faceShapes.set(name, Float64Array.from(d));
      }
      mesh.setWeights(ARKIT_SHAPES.map(() => 0)).setExtras({ targetNames: [...ARKIT_SHAPES] });
    }
    avatar.addChild(doc.createNode(p.name).setMesh(mesh).setSkin(skin));
  }

  // Eyes: procedural eyeballs on the eye bones (origin at the eyeball centre, looking along +z).
  const helper = groupIds(groups, 'helper-l-eye').map((i) =>
    Math.hypot(P[3 * i]! - eyeL[0], P[3 * i + 1]! - eyeL[1], P[3 * i + 2]! - eyeL[2]),
  );
  helper.sort((a, b) => a - b);
  const eye = buildEye({
    radius: helper[Math.floor(helper.length / 2)]!,
    corneaRadius: helper[helper.length - 1]!,
    irisRadius: 0.0058,
    pupilRadius: 0.0018,
    iris: srgbToLinear([0.3, 0.38, 0.45]),
    irisInner: srgbToLinear([0.4, 0.36, 0.22]),
    sclera: srgbToLinear([0.74, 0.71, 0.68]),
    scleraShade: 1,
  });
  for (const [bone, name, c] of [
    ['eye.L', 'EyeLeft', eyeL],
    ['eye.R', 'EyeRight', eyeR],
  ] as const) {
    const prim = doc
      .createPrimitive()
      .setAttribute(
        'POSITION',
        doc.createAccessor().setType('VEC3').setArray(eye.positions).setBuffer(buffer),
      )
      .setAttribute('NORMAL', doc.createAccessor().setType('VEC3').setArray(eye.normals).setBuffer(buffer))
      .setAttribute('COLOR_0', doc.createAccessor().setType('VEC3').setArray(eye.colors).setBuffer(buffer))
      .setIndices(doc.createAccessor().setType('SCALAR').setArray(eye.indices).setBuffer(buffer))
      .setMaterial(eyeMat);
    const j = jointPos.get(bone)!;
    nodes.get(bone)!.addChild(
      doc
        .createNode(name)
        .setTranslation([c[0] - j[0], c[1] - j[1], c[2] - j[2]])
        .setMesh(doc.createMesh(name).addPrimitive(prim)),
    );
  }
  const facePos = Float64Array.from(
    { length: 3 * head.source.length },
    (_, i) => P[3 * head.source[Math.floor(i / 3)]! + (i % 3)]!,
  );
  const face = { positions: facePos, shapes: faceShapes, source: head.source };
  const fit = fitArkitFace(face);
  const map = arkitMapJson(fit, { file: AVATAR_FILE, mesh: head.name, vertices: head.source.length });
  avatar.setExtras({
    emoface: {
      source: `MakeHuman hm08 base mesh, standard rig and faceunits01 (CC0) from ${WHEEL.pip}`,
      units: 'm',
      frame: '+z front, +y up, +x character left',
      arkitMap: map,
    },
  });

  const io = () => new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR));
  const glb = await io().writeBinary(doc);
  await MeshoptEncoder.ready;
  doc
    .createExtension(EXTMeshoptCompression)
    .setRequired(true)
    .setEncoderOptions({ method: EXTMeshoptCompression.EncoderMethod.FILTER });
  const draco = await dracoGlb(doc);
  const meshoptIo = () =>
    io()
      .registerExtensions([EXTMeshoptCompression])
      .registerDependencies({ 'meshopt.encoder': MeshoptEncoder });
  // The same document with the skin map as WebP, then as KTX2 (each extension required: no fallback).
  const webpExt = doc.createExtension(EXTTextureWebP).setRequired(true);
  skinMap.setImage(textures.webp).setMimeType('image/webp');
  const meshopt = await meshoptIo().registerExtensions([EXTTextureWebP]).writeBinary(doc);
  webpExt.dispose();
  const basisExt = doc.createExtension(KHRTextureBasisu).setRequired(true);
  skinMap.setImage(textures.ktx2).setMimeType('image/ktx2');
  const ktx2 = await meshoptIo().registerExtensions([KHRTextureBasisu]).writeBinary(doc);
  basisExt.dispose();
  skinMap.setImage(textures.jpeg).setMimeType('image/jpeg');
  return { glb, meshopt, ktx2, draco, textures, vrm1: vrm1(glb), vrm0: vrm0(glb), face, map };
}
