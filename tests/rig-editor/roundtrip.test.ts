/**
 * The rig editor's glTF path in Node: a bundled head opens with its rig, re-exports with the same
 * targets (within the int16 quantisation of the source), the export binds in src/render, the automatic
 * guess lands near the bundled anchors on the stripped head, and the rig JSON validates.
 */
import { readFileSync } from 'node:fs';
import Ajv2020 from 'ajv/dist/2020.js';
import { NodeIO, type Document } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { describe, expect, it } from 'vitest';
import { FEATURES } from '../../src/engine/index.js';
import { REQUIRED_TARGETS, loadHead } from '../../src/render/index.js';
import { autoPlace, eyeCentres } from '../../src/rig/autoplace.js';
import { editorRigJson, importRig, RigFormatError } from '../../src/rig/format.js';
import { readHead, writeRiggedHead } from '../../src/rig/gltf.js';
import { HeadRigging } from '../../src/rig/rigging.js';
import { compose, translation } from '../../src/rig/affine.js';

const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
const read = (name: string) => io.readBinary(new Uint8Array(readFileSync(`public/heads/${name}.glb`)));
const rigJson = (name: string) =>
  JSON.parse(readFileSync(`public/heads/${name}.rig.json`, 'utf8')) as unknown;
const STEP = 1 / 32767; // int16-normalised targets of the bundled heads (m)

/** All target deltas of the Face mesh, by name, concatenated over primitives. */
function faceTargets(doc: Document): Map<string, Float32Array> {
  const mesh = doc
    .getRoot()
    .listMeshes()
    .find((m) => m.getName() === 'Face')!;
  const names = (mesh.getExtras() as { targetNames: string[] }).targetNames;
  const out = new Map<string, Float32Array>();
  names.forEach((name, k) => {
    const parts = mesh.listPrimitives().map((p) => {
      const a = p.listTargets()[k]!.getAttribute('POSITION')!;
      const arr = new Float32Array(3 * a.getCount());
      const e = [0, 0, 0];
      for (let v = 0; v < a.getCount(); v++) arr.set(a.getElement(v, e), 3 * v);
      return arr;
    });
    const all = new Float32Array(parts.reduce((n, p) => n + p.length, 0));
    let o = 0;
    for (const p of parts) all.set(p, (o += p.length) - p.length);
    out.set(name, all);
  });
  return out;
}

const maxDiff = (a: Float32Array, b: Float32Array) =>
  a.reduce((m, x, i) => Math.max(m, Math.abs(x - b[i]!)), 0);

describe.each(['male', 'female'])('bundled %s head in the editor', (name) => {
  it('opens with its rig and re-exports the same 66 targets within the quantisation step', async () => {
    const before = faceTargets(await read(name));
    const doc = await read(name);
    const source = readHead(doc);
    expect(source.primitives).toHaveLength(4);
    expect(source.eyes.left).toHaveLength(1);
    const rig = importRig(rigJson(name));
    expect(rig.kind).toBe('bundled');
    const rigging = new HeadRigging(source, rig.anchors, rig.regions);
    expect(rigging.fromFile.size).toBe(18);
    writeRiggedHead(source, rigging.output());
    const bytes = await io.writeBinary(doc);
    const after = faceTargets(await io.readBinary(bytes));
    expect([...after.keys()]).toEqual([...before.keys()]);
    for (const [t, a] of before) expect(maxDiff(a, after.get(t)!), t).toBeLessThanOrEqual(3 * STEP);
    const head = await loadHead(
      bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer,
    );
    for (const t of REQUIRED_TARGETS) expect(head.targetNames).toContain(t);
    expect(head.pivots.eyeLeft.x).toBeCloseTo(rigging.eyes().left[0], 5);
    // The generated skin textures, the skin's uvs and their description survive the export.
    const out = await io.readBinary(bytes);
    const names = out
      .getRoot()
      .listTextures()
      .map((t) => t.getName());
    for (const t of ['SkinDetail', 'SkinPores', 'Wrinkles']) expect(names).toContain(t);
    const skinPrim = out
      .getRoot()
      .listMeshes()
      .find((m) => m.getName() === 'Face')!
      .listPrimitives()
      .find((p) => p.getMaterial()?.getName() === 'Skin')!;
    expect(skinPrim.getAttribute('TEXCOORD_0')).not.toBeNull();
    const extras = out
      .getRoot()
      .listNodes()
      .find((n) => n.getName() === 'Head')!
      .getExtras() as { emoface: { skin?: { textures?: object } } };
    expect(extras.emoface.skin?.textures).toBeDefined();
  });
});

describe('an unrigged head (male with its targets and Head extras stripped)', () => {
  async function stripped() {
    const doc = await read('male');
    for (const m of doc.getRoot().listMeshes()) {
      for (const p of m.listPrimitives()) for (const t of p.listTargets()) p.removeTarget(t);
      m.setExtras({});
    }
    for (const n of doc.getRoot().listNodes()) n.setExtras({});
    return doc;
  }

  it('gets a first guess of every anchor within 8 mm of the bundled rig (standard orientation)', async () => {
    const source = readHead(await stripped());
    expect(source.primitives.every((p) => p.fileWeights === null)).toBe(true);
    const rigging = new HeadRigging(source, importRig(rigJson('male')).anchors, undefined, {
      keepFileWeights: false,
    });
    // The eyes as the editor finds them: the eyeball primitives (the stripped file has no pivots).
    expect(source.pivots).toBeNull();
    const guess = autoPlace(rigging.mesh, { eyes: eyeCentres(source) });
    const bundled = importRig(rigJson('male')).anchors;
    const far: string[] = [];
    for (const f of FEATURES) {
      const d = Math.hypot(...guess.anchors[f].map((x, k) => x - bundled[f][k]!));
      if (d > 0.008) far.push(`${f} ${(d * 1000).toFixed(1)} mm`);
    }
    expect(far).toEqual([]);
    expect(guess.scale).toBeGreaterThan(0.9);
    expect(guess.scale).toBeLessThan(1.1);
  });

  it('exports a head with the renderer’s targets and a rig JSON valid under schemas/rig.schema.json', async () => {
    const doc = await stripped();
    const source = readHead(doc, translation(0, 0.5, 0)); // any working frame; the export re-centres on the eyes
    const rigging = new HeadRigging(source, autoPlace(weld(source)).anchors);
    expect(rigging.fromFile.size).toBe(0);
    const out = rigging.output();
    const toHead = writeRiggedHead(source, out);
    const bytes = await io.writeBinary(doc);
    const head = await loadHead(
      bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer,
    );
    expect(head.targetNames).toEqual([...REQUIRED_TARGETS]);
    expect(head.pivots.eyeLeft.y).toBeCloseTo(0, 6);
    const t = faceTargets(await io.readBinary(bytes));
    const joy = t.get('joy')!;
    expect(joy.some((x) => Math.abs(x) > 0.003)).toBe(true);
    const blink = t.get('Blink.Left')!;
    expect(blink.some((x) => Math.abs(x) > 0.004)).toBe(true);

    const mid = out.pivots.eyeLeft.map((x, k) => (x + out.pivots.eyeRight[k]!) / 2);
    const json = editorRigJson({
      head: 'test',
      glb: 'test.glb',
      sourceTransform: compose(toHead, source.transform),
      anchors: Object.fromEntries(
        FEATURES.map((f) => [f, rigging.anchors[f].map((x, k) => x - mid[k]!)]),
      ) as never,
      regions: rigging.regions,
      fromFile: rigging.fromFile,
      pivots: out.pivots,
      eyeRadius: out.eyeRadius,
      lidAngles: rigging.lidAngles(),
    });
    const ajv = new Ajv2020({ allErrors: true, strict: true });
    const validate = ajv.compile(JSON.parse(readFileSync('schemas/rig.schema.json', 'utf8')) as object);
    expect(validate(json), JSON.stringify(validate.errors)).toBe(true);
    const back = importRig(JSON.parse(JSON.stringify(json)));
    expect(back.kind).toBe('editor');
    expect(back.regions).toEqual(rigging.regions);
    expect(back.sourceTransform![7]).toBeCloseTo(0.5 - mid[1]!, 6);
    expect(() => importRig({ ...json, anchors: json.anchors.slice(1) })).toThrow(RigFormatError);
    expect(() => importRig({ ...json, format: 'x' })).toThrow(/format/);
  });
});

function weld(source: ReturnType<typeof readHead>) {
  return new HeadRigging(source, importRig(rigJson('male')).anchors, undefined, { keepFileWeights: false })
    .mesh;
}
