/**
 * The bundled heads through their sculpted shapes (scripts/heads/sculpted.ts → public/heads/<name>.sculpted.glb):
 * reproducible, fitted at the heads' own rig anchors, and the residual at the anchors per expression
 * and gain bounded at what was measured — recomputed here from the file's own targets and map, not
 * read from its report. Skipped without the wheel in .cache/anny.
 */
import { existsSync, readFileSync } from 'node:fs';
import { Logger, NodeIO, type Primitive } from '@gltf-transform/core';
import { EXTMeshoptCompression, KHRMeshQuantization } from '@gltf-transform/extensions';
import { MeshoptDecoder } from 'meshoptimizer';
import { describe, expect, it } from 'vitest';
import { EXPRESSION_IDS, FEATURES, defaultExpressions, toRendererFrame } from '../src/engine/index.js';
import { ARKIT_IDLE_SHAPES, ARKIT_SHAPES, parseArkitMap, applyArkitMap } from '../src/render/arkit.js';
import { SCULPTED_FORMAT, SCULPTED_PREFIX } from '../src/render/sculpted-format.js';
import { readFaceUnits } from '../scripts/heads/arkit-avatar.js';
import { HEADS, buildHead, type BuiltHead } from '../scripts/heads/head.js';
import { buildSculpted } from '../scripts/heads/sculpted.js';
import { ENGINE_EXPRESSIONS } from '../scripts/heads/targets.js';
import { WHEEL, loadWheel, readSourceFiles } from '../scripts/heads/source.js';

const cached = existsSync(`.cache/anny/${WHEEL.name}`);

/**
 * Largest residual at the 18 anchors (mm) per expression at [1.2, 2.4], as measured 2026-12-15: the
 * sculpted units cannot reach Table 1 (weights stay within [0, 1]), most of all at the brows of angry.
 */
const MEASURED: Record<string, Record<string, [number, number]>> = {
  male: {
    joy: [9.357, 18.713],
    sad: [6.526, 13.053],
    angry: [16.051, 32.102],
    surprised: [9.534, 19.068],
    disgusted: [12.228, 24.457],
    afraid: [10.737, 21.473],
    enthusiastic: [3.715, 7.43],
    furious: [6.95, 13.9],
    frustrated: [6.624, 13.247],
    evil: [8.026, 16.051],
  },
  female: {
    joy: [8.623, 17.246],
    sad: [6.492, 12.983],
    angry: [15.827, 31.655],
    surprised: [9.605, 19.209],
    disgusted: [12.077, 24.155],
    afraid: [10.131, 20.261],
    enthusiastic: [3.871, 7.741],
    furious: [6.953, 13.906],
    frustrated: [6.54, 13.08],
    evil: [7.914, 15.827],
  },
};

async function readCompanion(name: string) {
  await MeshoptDecoder.ready;
  const io = new NodeIO()
    .setLogger(new Logger(Logger.Verbosity.ERROR))
    .registerExtensions([EXTMeshoptCompression, KHRMeshQuantization])
    .registerDependencies({ 'meshopt.decoder': MeshoptDecoder });
  return io.readBinary(new Uint8Array(readFileSync(`public/heads/${name}.sculpted.glb`)));
}

describe.skipIf(!cached)('the bundled heads through their sculpted shapes', () => {
  const built = (async () => {
    const files = readSourceFiles(loadWheel('.cache/anny'));
    const units = readFaceUnits('.cache/anny');
    const out = new Map<string, { head: BuiltHead; glb: Uint8Array }>();
    for (const spec of HEADS) {
      const head = await buildHead(files, spec, ENGINE_EXPRESSIONS);
      out.set(spec.name, { head, glb: (await buildSculpted(head.parts, units, spec.name)).glb });
    }
    return out;
  })();

  it('rebuilds byte-identical companion files', { timeout: 180_000 }, async () => {
    for (const [name, b] of await built)
      expect(
        Buffer.from(b.glb).equals(readFileSync(`public/heads/${name}.sculpted.glb`)),
        `${name}.sculpted.glb differs from a fresh build`,
      ).toBe(true);
  });

  for (const spec of HEADS) {
    it(`${spec.name}: carries the 39 driven ARKit shapes on the Face's primitives, fitted at the rig's anchors`, async () => {
      const doc = await readCompanion(spec.name);
      const node = doc.getRoot().listNodes()[0]!;
      const extras = node.getExtras() as { emoface: { format: string; arkitMap: unknown } };
      expect(extras.emoface.format).toBe(SCULPTED_FORMAT);
      const map = parseArkitMap(extras.emoface.arkitMap);
      expect(map.shapes).toEqual(ARKIT_SHAPES.filter((s) => !ARKIT_IDLE_SHAPES.includes(s)));
      const prims = node.getMesh()!.listPrimitives();
      expect(prims.length).toBe(4); // skin, hair, mouth, cavity: the Face's order
      for (const p of prims)
        expect(p.listTargets().map((t) => t.getName())).toEqual(
          map.shapes.map((s) => `${SCULPTED_PREFIX}${s}`),
        );

      // The anchors are the rig's (rig JSON), so Table 1 is asked where the regions path meets it.
      const rig = JSON.parse(readFileSync(`public/heads/${spec.name}.rig.json`, 'utf8')) as {
        anchors: { feature: string; skinVertex: number }[];
      };
      const anchors = (
        extras.emoface.arkitMap as { anchors: Record<string, { vertex: number; from: string }> }
      ).anchors;
      for (const a of rig.anchors)
        expect(anchors[a.feature]).toMatchObject({ vertex: a.skinVertex, from: 'rig' });

      // The companion's skin is the head's: same neutral positions as the head's skin primitive.
      const { head } = (await built).get(spec.name)!;
      const skin = prims[0]!.getAttribute('POSITION')!.getArray()!;
      const headSkin = head.parts.outer.gather(head.parts.head.skin.positions);
      let d = 0;
      for (let i = 0; i < skin.length; i++) d = Math.max(d, Math.abs(skin[i]! - headSkin[i]!));
      expect(d).toBeLessThan(1e-6);
    });

    it(`${spec.name}: the residual at the anchors per expression and gain is what was measured`, async () => {
      const doc = await readCompanion(spec.name);
      const node = doc.getRoot().listNodes()[0]!;
      const json = (
        node.getExtras() as {
          emoface: { arkitMap: { fits: { id: string; gain: number; maxResidualMm: number }[] } };
        }
      ).emoface.arkitMap;
      const map = parseArkitMap(json);
      const { head } = (await built).get(spec.name)!;
      const skin: Primitive = node.getMesh()!.listPrimitives()[0]!;
      const rigAnchors = head.parts.rig.anchors;
      // A from the file: each shape's delta at each anchor (renderer frame, m).
      const deltas = skin.listTargets().map((t) => {
        const acc = t.getAttribute('POSITION')!;
        return FEATURES.map((f) => {
          const a = rigAnchors.find((r) => r.feature === f)!;
          return acc.getElement(head.parts.outer.local.get(a.skinVertex)!, [0, 0, 0]);
        });
      });
      const w = new Float64Array(map.shapes.length);
      for (const id of EXPRESSION_IDS)
        for (const [g, gain] of [1.2, 2.4].entries()) {
          const field = Float64Array.from(defaultExpressions.field(id), (x) => x * gain);
          applyArkitMap(map, field, w);
          for (const x of w) expect(x >= 0 && x <= 1).toBe(true);
          let max = 0;
          FEATURES.forEach((_, i) => {
            const want = toRendererFrame([field[3 * i]!, field[3 * i + 1]!, field[3 * i + 2]!]);
            const got = [0, 0, 0];
            deltas.forEach((dk, k) => dk[i]!.forEach((v, c) => (got[c]! += w[k]! * v)));
            max = Math.max(max, Math.hypot(got[0]! - want[0], got[1]! - want[1], got[2]! - want[2]));
          });
          const reported = json.fits.find((f) => f.id === id && f.gain === gain)!.maxResidualMm;
          // The file's int16 targets (30 µm steps) and 6-decimal map give the report to within 0.1 mm.
          expect(Math.abs(max * 1000 - reported), `${id} at ${gain}`).toBeLessThan(0.1);
          expect(reported, `${spec.name} ${id} at ${gain}`).toBeCloseTo(MEASURED[spec.name]![id]![g]!, 2);
        }
      // What the sculpted units cannot reach: nowhere near the 1 mm that would make them the default.
      expect(Math.min(...json.fits.map((f) => f.maxResidualMm))).toBeGreaterThan(3);
    });
  }
});
