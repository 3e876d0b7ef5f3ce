/**
 * The CC0 ARKit avatar fixture (scripts/heads/arkit-avatar.ts → public/avatars/): reproducible, laid
 * out as avatar exports are, its anchors located from MakeHuman's own sculpted ARKit shapes where the
 * bundled heads' anchors are, and its fit reported. Skipped without the wheel in .cache/anny.
 */
import { existsSync, readFileSync } from 'node:fs';
import { Logger, NodeIO, type Accessor } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import jpeg from 'jpeg-js';
import { MeshoptDecoder } from 'meshoptimizer';
import Ajv2020 from 'ajv/dist/2020.js';
import { describe, expect, it } from 'vitest';
import { FEATURES } from '../src/engine/index.js';
import { ARKIT_SHAPES, parseArkitMap } from '../src/render/arkit.js';
import { AVATAR_FILE, buildArkitAvatar } from '../scripts/heads/arkit-avatar.js';
import { WHEEL, loadWheel, readSourceFiles } from '../scripts/heads/source.js';
import { decodeWebp } from '../scripts/heads/texture-codecs.js';

const cached = existsSync(`.cache/anny/${WHEEL.name}`);

describe.skipIf(!cached)('the ARKit avatar fixture', () => {
  const built = (async () => buildArkitAvatar(readSourceFiles(loadWheel('.cache/anny')), '.cache/anny'))();

  it(
    'rebuilds byte-identical glb, meshopt (WebP), meshopt + KTX2 and Draco glbs, VRM 1.0 and 0.x files and map',
    { timeout: 120_000 },
    async () => {
      const a = await built;
      expect(Buffer.from(a.glb).equals(readFileSync(`public/avatars/${AVATAR_FILE}`))).toBe(true);
      expect(Buffer.from(a.meshopt).equals(readFileSync('public/avatars/mh-arkit.meshopt.glb'))).toBe(true);
      expect(Buffer.from(a.draco).equals(readFileSync('public/avatars/mh-arkit.draco.glb'))).toBe(true);
      expect(Buffer.from(a.ktx2).equals(readFileSync('public/avatars/mh-arkit.ktx2.glb'))).toBe(true);
      expect(Buffer.from(a.vrm1).equals(readFileSync('public/avatars/mh-arkit.vrm'))).toBe(true);
      expect(Buffer.from(a.vrm0).equals(readFileSync('public/avatars/mh-arkit-vrm0.vrm'))).toBe(true);
      expect(JSON.stringify(a.map, null, 2) + '\n').toBe(
        readFileSync('public/avatars/mh-arkit.map.json', 'utf8'),
      );
    },
  );

  it('has the layout of an avatar export: separate meshes, 52 ARKit targets, a Head bone, skinning', async () => {
    const io = new NodeIO().setLogger(new Logger(Logger.Verbosity.ERROR));
    const doc = await io.readBinary(new Uint8Array(readFileSync(`public/avatars/${AVATAR_FILE}`)));
    const root = doc.getRoot();
    const meshes = Object.fromEntries(root.listMeshes().map((m) => [m.getName(), m]));
    expect(Object.keys(meshes).sort()).toEqual(['BodyMesh', 'EyeLeft', 'EyeRight', 'HeadMesh', 'Teeth']);
    for (const name of ['HeadMesh', 'Teeth'])
      expect((meshes[name]!.getExtras() as { targetNames: string[] }).targetNames).toEqual([...ARKIT_SHAPES]);
    const nodes = root.listNodes().map((n) => n.getName());
    for (const bone of ['Hips', 'Neck', 'Head', 'LeftEye', 'RightEye']) expect(nodes).toContain(bone);
    const skin = root.listSkins()[0]!;
    expect(skin.listJoints().length).toBe(163);
    // Standing 1.6–1.9 m tall, feet on the ground, in metres.
    const lo = meshes['BodyMesh']!.listPrimitives()[0]!.getAttribute('POSITION')!.getMin([0, 0, 0]);
    const hi = meshes['HeadMesh']!.listPrimitives()[0]!.getAttribute('POSITION')!.getMax([0, 0, 0]);
    expect(lo[1]).toBeCloseTo(0, 6);
    expect(hi[1]! > 1.5 && hi[1]! < 1.9).toBe(true);
    // The faceunit mouthSmileLeft moves 1,698 hm08 vertices by up to 18.7 mm; 58 of them are on helper
    // geometry the avatar does not carry (lashes), so 1,640 places on the head mesh (1,697 vertices:
    // where a uv seam splits a vertex, each copy moves alike).
    const headPrim = meshes['HeadMesh']!.listPrimitives()[0]!;
    const smile = headPrim.listTargets()[ARKIT_SHAPES.indexOf('mouthSmileLeft')]!;
    const d = smile.getAttribute('POSITION')!.getArray()!;
    const pos = headPrim.getAttribute('POSITION')!.getArray()!;
    const places = new Set<string>();
    let max = 0;
    for (let i = 0; i < d.length; i += 3) {
      const m = Math.hypot(d[i]!, d[i + 1]!, d[i + 2]!);
      if (m > 0) places.add(`${pos[i]},${pos[i + 1]},${pos[i + 2]}`);
      max = Math.max(max, m);
    }
    expect(places.size).toBe(1640);
    expect(max * 1000).toBeCloseTo(18.7, 1);
  });

  it('carries a skin colour map on the hm08 uvs, split at the seams: JPEG, WebP and KTX2 twins', async () => {
    await MeshoptDecoder.ready;
    const io = new NodeIO()
      .setLogger(new Logger(Logger.Verbosity.ERROR))
      .registerExtensions(ALL_EXTENSIONS)
      .registerDependencies({ 'meshopt.decoder': MeshoptDecoder });
    const read = async (f: string) => io.readBinary(new Uint8Array(readFileSync(`public/avatars/${f}`)));
    const skinMap = (doc: Awaited<ReturnType<typeof read>>) => {
      const skin = doc
        .getRoot()
        .listMaterials()
        .find((m) => m.getName() === 'Skin')!;
      return skin.getBaseColorTexture()!;
    };
    const plain = await read(AVATAR_FILE);
    const webp = await read('mh-arkit.meshopt.glb');
    const ktx2 = await read('mh-arkit.ktx2.glb');
    expect(skinMap(plain).getMimeType()).toBe('image/jpeg');
    expect(skinMap(webp).getMimeType()).toBe('image/webp');
    expect(skinMap(ktx2).getMimeType()).toBe('image/ktx2');
    expect(
      webp
        .getRoot()
        .listExtensionsRequired()
        .map((e) => e.extensionName),
    ).toContain('EXT_texture_webp');
    expect(
      ktx2
        .getRoot()
        .listExtensionsRequired()
        .map((e) => e.extensionName),
    ).toContain('KHR_texture_basisu');
    // «KTX 20» magic, Basis Universal ETC1S (supercompressionScheme 1: BasisLZ).
    const k = skinMap(ktx2).getImage()!;
    expect(Buffer.from(k.subarray(1, 7)).toString('latin1')).toBe('KTX 20');
    expect(new DataView(k.buffer, k.byteOffset).getUint32(44, true)).toBe(1);
    // The WebP decodes to the JPEG's pixels within a few levels (both lossy, from the same image).
    const a = jpeg.decode(skinMap(plain).getImage()!, { useTArray: true });
    const b = await decodeWebp(skinMap(webp).getImage()!);
    expect([b.width, b.height]).toEqual([a.width, a.height]);
    let sum = 0;
    for (let i = 0; i < a.data.length; i++) if (i % 4 !== 3) sum += Math.abs(a.data[i]! - b.data[i]!);
    expect(sum / ((a.data.length * 3) / 4)).toBeLessThan(1.5);
    // Seams are split as exporters do: no triangle spans the atlas (an unsplit seam would stretch one
    // triangle from one uv island to another), and the split copies sit exactly on their originals.
    for (const name of ['HeadMesh', 'BodyMesh']) {
      const p = plain
        .getRoot()
        .listMeshes()
        .find((m) => m.getName() === name)!
        .listPrimitives()[0]!;
      const uv = p.getAttribute('TEXCOORD_0')!.getArray()!;
      const ix = p.getIndices()!.getArray()!;
      let widest = 0;
      for (let t = 0; t < ix.length; t += 3)
        for (let c = 0; c < 2; c++) {
          const w = [ix[t]!, ix[t + 1]!, ix[t + 2]!].map((v) => uv[2 * v + c]!);
          widest = Math.max(widest, Math.max(...w) - Math.min(...w));
        }
      expect(widest, name).toBeLessThan(0.1); // measured 0.062; welded at the seams: 0.82
      for (const x of uv) expect(x >= 0 && x <= 1).toBe(true);
    }
  });

  it('decodes the meshopt file to exactly the same vertices and targets', async () => {
    await MeshoptDecoder.ready;
    const io = new NodeIO()
      .setLogger(new Logger(Logger.Verbosity.ERROR))
      .registerExtensions(ALL_EXTENSIONS)
      .registerDependencies({ 'meshopt.decoder': MeshoptDecoder });
    const plain = await io.readBinary(new Uint8Array(readFileSync(`public/avatars/${AVATAR_FILE}`)));
    const packed = await io.readBinary(new Uint8Array(readFileSync('public/avatars/mh-arkit.meshopt.glb')));
    // Per mesh: positions, indices, skin and targets bit-exact; normals to the int8 step meshopt's
    // filter stores them at (renormalised int8: within 0.02, about 1°).
    const meshes = (doc: typeof plain) => doc.getRoot().listMeshes();
    const pm = meshes(plain),
      km = meshes(packed);
    expect(km.map((m) => m.getName())).toEqual(pm.map((m) => m.getName()));
    const el = (acc: Accessor) => {
      const out: number[] = [];
      for (let i = 0; i < acc.getCount(); i++) out.push(...acc.getElement(i, []));
      return out;
    };
    // The meshopt index codec may rotate a triangle's corners; the triangles stay the same.
    const triangles = (ix: number[]) => {
      const out: string[] = [];
      for (let t = 0; t < ix.length; t += 3) {
        const c = [ix[t]!, ix[t + 1]!, ix[t + 2]!];
        const r = c.indexOf(Math.min(...c));
        out.push(`${c[r]},${c[(r + 1) % 3]},${c[(r + 2) % 3]}`);
      }
      return out;
    };
    pm.forEach((m, i) => {
      const p = m.listPrimitives()[0]!,
        k = km[i]!.listPrimitives()[0]!;
      expect(triangles(el(k.getIndices()!))).toEqual(triangles(el(p.getIndices()!)));
      for (const sem of ['POSITION', 'JOINTS_0', 'WEIGHTS_0'])
        if (p.getAttribute(sem))
          expect(el(k.getAttribute(sem)!), `${m.getName()} ${sem}`).toEqual(el(p.getAttribute(sem)!));
      const pn = el(p.getAttribute('NORMAL')!),
        kn = el(k.getAttribute('NORMAL')!);
      expect(Math.max(...pn.map((x, j) => Math.abs(x - kn[j]!)))).toBeLessThan(0.02);
      p.listTargets().forEach((t, j) =>
        expect(el(k.listTargets()[j]!.getAttribute('POSITION')!), `${m.getName()} target ${j}`).toEqual(
          el(t.getAttribute('POSITION')!),
        ),
      );
    });
  });

  it('locates each anchor within 7 mm of the bundled heads’ anchor on the same hm08 vertex', async () => {
    const { face, map } = await built;
    const rig = JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')) as {
      anchors: { feature: string; hm08Vertex: number }[];
    };
    const anchors = (map as { anchors: Record<string, { vertex: number }> }).anchors;
    const local = new Map([...face.source].map((v, k) => [v, k]));
    const P = face.positions;
    const far: string[] = [];
    for (const a of rig.anchors) {
      const k = local.get(a.hm08Vertex)!;
      const v = anchors[a.feature]!.vertex;
      const d = Math.hypot(
        P[3 * k]! - P[3 * v]!,
        P[3 * k + 1]! - P[3 * v + 1]!,
        P[3 * k + 2]! - P[3 * v + 2]!,
      );
      if (d > 0.007) far.push(`${a.feature} ${(d * 1000).toFixed(1)} mm`);
    }
    expect(far).toEqual([]);
  });

  it('reports the fit per expression: full rank on every anchor, and better than not moving at all', async () => {
    const { map } = await built;
    const m = map as {
      rank: number;
      unreachable: string[];
      fits: { id: string; gain: number; targetMm: number; maxResidualMm: number; rmsResidualMm: number }[];
    };
    const validate = new Ajv2020({ allErrors: true, strict: true }).compile(
      JSON.parse(readFileSync('schemas/arkit-map.schema.json', 'utf8')) as object,
    );
    expect(validate(map), JSON.stringify(validate.errors)).toBe(true);
    expect(parseArkitMap(map).shapes.length).toBe(39); // 52 − blink, gaze, tongue, mouthClose and cheekPuff
    expect(m.rank).toBe(39);
    expect(m.unreachable).toEqual([]);
    expect(m.fits.length).toBe(20);
    for (const f of m.fits) expect(f.maxResidualMm, `${f.id} at ${f.gain}`).toBeLessThan(f.targetMm);
    // What the sculpted shapes cannot reach: Table 1's brows move further than MakeHuman's brow units.
    const angry = m.fits.find((f) => f.id === 'angry' && f.gain === 2.4)!;
    expect(angry.maxResidualMm).toBeGreaterThan(20);
    expect(FEATURES.length).toBe(18);
  });
});
