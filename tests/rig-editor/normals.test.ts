/**
 * The rig editor's export carries NORMAL deltas on every Face target (src/rig/normals.ts), as the
 * bundled heads do, and three.js's loader hands them to the renderer (morphAttributes.normal, relative).
 */
import { readFileSync } from 'node:fs';
import { NodeIO, type Document } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { describe, expect, it } from 'vitest';
import { FEATURES, expressionVectors, toRendererFrame } from '../../src/engine/index.js';
import { BASIS_TARGETS, REQUIRED_TARGETS, loadHead } from '../../src/render/index.js';
import { importRig } from '../../src/rig/format.js';
import { readHead, writeRiggedHead } from '../../src/rig/gltf.js';
import { blendNormals } from '../../src/rig/normals.js';
import { HeadRigging } from '../../src/rig/rigging.js';

const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
const bundled = () => new Uint8Array(readFileSync('public/heads/male.glb'));

/** Per Face primitive, per target name: the NORMAL delta (xyz per vertex), or null where absent. */
function normalTargets(doc: Document): Map<string, Float32Array | null>[] {
  const mesh = doc
    .getRoot()
    .listMeshes()
    .find((m) => m.getName() === 'Face')!;
  const names = (mesh.getExtras() as { targetNames: string[] }).targetNames;
  return mesh.listPrimitives().map(
    (p) =>
      new Map(
        names.map((name, k) => {
          const a = p.listTargets()[k]!.getAttribute('NORMAL');
          if (!a) return [name, null];
          const out = new Float32Array(3 * a.getCount());
          const e = [0, 0, 0];
          for (let v = 0; v < a.getCount(); v++) out.set(a.getElement(v, e), 3 * v);
          return [name, out];
        }),
      ),
  );
}

async function exported(): Promise<Uint8Array> {
  const doc = await io.readBinary(bundled());
  const source = readHead(doc);
  const rig = importRig(JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')) as unknown);
  writeRiggedHead(source, new HeadRigging(source, rig.anchors, rig.regions).output());
  return io.writeBinary(doc);
}

const buffer = (b: Uint8Array) => b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;

describe('rig editor export: NORMAL deltas', () => {
  it('gives every target of every Face primitive a NORMAL delta, as the bundled head has', async () => {
    const bytes = await exported();
    const after = normalTargets(await io.readBinary(bytes));
    const before = normalTargets(await io.readBinary(bundled()));
    expect(after).toHaveLength(4);
    for (const prim of after) {
      expect([...prim.keys()]).toEqual([...REQUIRED_TARGETS]);
      for (const [name, d] of prim) expect(d, name).not.toBeNull();
    }
    // The skin's expression and blink deltas (exact at weight 1) match the bundled head's within its
    // int8 step and the rounding of the positions the export starts from.
    for (const name of ['joy', 'angry', 'Blink.Left']) {
      const a = after[0]!.get(name)!,
        b = before[0]!.get(name)!;
      // A vertex that flips (a fold-over) has no exact delta within ±1: both sides clamp it there
      // (src/rig/normals.ts), so it is compared by count only.
      let worst = 0;
      let clamped = 0;
      for (let v = 0; v < a.length / 3; v++) {
        const row = [0, 1, 2].map((k) => b[3 * v + k]!);
        if (row.some((x) => Math.abs(x) > 0.99)) {
          clamped++;
          continue;
        }
        for (let k = 0; k < 3; k++) worst = Math.max(worst, Math.abs(a[3 * v + k]! - b[3 * v + k]!));
      }
      expect(worst, name).toBeLessThan(0.05);
      expect(clamped, name).toBeLessThan(20);
      expect(
        a.some((x) => Math.abs(x) > 0.1),
        name,
      ).toBe(true);
    }
  });

  it('fits the basis deltas as the heads build does (src/rig/secant.ts): joy at 2.4 shades as in the bundled head', async () => {
    const docs = [await io.readBinary(await exported()), await io.readBinary(bundled())];
    const [after, before] = docs.map((d) => normalTargets(d)[0]!);
    const [nAfter, nBefore] = docs.map((d) => {
      const p = d
        .getRoot()
        .listMeshes()
        .find((m) => m.getName() === 'Face')!
        .listPrimitives()[0]!;
      const a = p.getAttribute('NORMAL')!;
      const out = new Float32Array(3 * a.getCount());
      const e = [0, 0, 0];
      for (let v = 0; v < a.getCount(); v++) out.set(a.getElement(v, e), 3 * v);
      return out;
    });
    const vec = expressionVectors('joy', 2.4);
    const w = FEATURES.flatMap((f) => [...toRendererFrame(vec[f])]);
    const shade = (n: Float32Array, t: Map<string, Float32Array | null>) =>
      blendNormals(
        n,
        BASIS_TARGETS.map((b) => t.get(b)!),
        w,
      );
    const a = shade(nAfter!, after!),
      b = shade(nBefore!, before!);
    const angles: number[] = [];
    for (let v = 0; v < a.length / 3; v++) {
      // Vertices the bundled head's basis deltas turn under joy.
      const moved = BASIS_TARGETS.some(
        (t, j) => w[j] !== 0 && [0, 1, 2].some((k) => before!.get(t)![3 * v + k] !== 0),
      );
      if (!moved) continue;
      const c = a[3 * v]! * b[3 * v]! + a[3 * v + 1]! * b[3 * v + 1]! + a[3 * v + 2]! * b[3 * v + 2]!;
      angles.push((Math.acos(Math.min(1, c)) * 180) / Math.PI);
    }
    angles.sort((x, y) => x - y);
    const p99 = angles[Math.floor(0.99 * angles.length)]!;
    console.log(
      `editor export vs bundled head, joy at 2.4: ${angles.length} vertices, p99 ${p99.toFixed(2)}°`,
    );
    expect(angles.length).toBeGreaterThan(500);
    expect(p99).toBeLessThan(2); // with first-order deltas in the export: 21°
  });

  it('reaches three.js: the loaded Face meshes have relative morph normals for all 66 targets', async () => {
    for (const bytes of [bundled(), await exported()]) {
      const head = await loadHead(buffer(bytes));
      for (const m of head.faceMeshes) {
        const normals = m.geometry.morphAttributes.normal;
        expect(normals, m.name).toHaveLength(REQUIRED_TARGETS.length);
        expect(m.geometry.morphTargetsRelative).toBe(true);
        expect((m.material as { flatShading?: boolean }).flatShading, m.name).toBe(false); // smooth: uses NORMAL
      }
      const skin = head.faceMeshes[0]!.geometry.morphAttributes.normal![REQUIRED_TARGETS.indexOf('joy')]!;
      let max = 0;
      for (let v = 0; v < skin.count; v++) max = Math.max(max, Math.abs(skin.getY(v)));
      expect(max).toBeGreaterThan(0.1);
    }
  });
});
