/**
 * The committed heads (public/heads/*.glb + *.rig.json): morph-target contract, rig regions, baked
 * expressions and blinks. Reads the glb with glTF Transform; numbers are asserted, so these fail when
 * the rig is wrong.
 */
import { existsSync, readFileSync } from 'node:fs';
import { Document, NodeIO, type Primitive } from '@gltf-transform/core';
import { KHRMeshQuantization } from '@gltf-transform/extensions';
import Ajv2020 from 'ajv/dist/2020.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { EXPRESSION_IDS, FEATURES, expressionVectors, toRendererFrame } from '../src/engine/index.js';
import { BASIS_AXES, REQUIRED_TARGETS } from '../src/render/names.js';
import { countFolds, foldedTriangles, glabellaZone } from '../src/rig/folds.js';
import { LIP_COUPLING } from '../scripts/heads/rig.js';

/** Morph targets are normalised int16 over ±1 m (KHR_mesh_quantization). */
const STEP = 1 / 32767;
/**
 * Every head of the catalogue (public/heads/heads.json) in this checkout, by file stem: today's two
 * (`male`, `female`) and the rest of the set when present (docs/heads.md, "The head set").
 */
const HEADS = (
  JSON.parse(readFileSync('public/heads/heads.json', 'utf8')) as { heads: { file: string }[] }
).heads
  .map((h) => h.file.replace(/\.glb$/, ''))
  .filter((name) => existsSync(`public/heads/${name}.glb`));

interface RigJson {
  pivots: { neck: number[]; eyeLeft: number[]; eyeRight: number[] };
  eyeRadius: number;
  corneaRadius: number;
  anchors: {
    feature: string;
    position: number[];
    skinVertex: number;
    region: { kind: string; peak: number; radius?: number; skinVertexCount: number; extent: number };
  }[];
  targetNames: string[];
}

interface Loaded {
  doc: Document;
  rig: RigJson;
  names: string[];
  /** Primitive name → target name → decoded xyz per vertex (m). */
  targets: Map<string, Map<string, Float64Array>>;
  /** Primitive name → neutral positions. */
  positions: Map<string, Float64Array>;
  /** Primitive name → triangle indices. */
  indices: Map<string, Uint32Array>;
}

const PRIMS = ['skin', 'hair', 'mouth', 'cavity'] as const;

function decode(prim: Primitive, names: string[]): Map<string, Float64Array> {
  const out = new Map<string, Float64Array>();
  prim.listTargets().forEach((t, i) => {
    const acc = t.getAttribute('POSITION')!;
    const arr = new Float64Array(acc.getCount() * 3);
    const el: number[] = [];
    for (let v = 0; v < acc.getCount(); v++) arr.set(acc.getElement(v, el), 3 * v);
    out.set(names[i]!, arr);
  });
  return out;
}

async function load(name: string): Promise<Loaded> {
  const io = new NodeIO().registerExtensions([KHRMeshQuantization]);
  const doc = await io.read(`public/heads/${name}.glb`);
  const rig = JSON.parse(readFileSync(`public/heads/${name}.rig.json`, 'utf8')) as RigJson;
  const face = doc
    .getRoot()
    .listMeshes()
    .find((m) => m.getName() === 'Face')!;
  const names = (face.getExtras() as { targetNames: string[] }).targetNames;
  const targets = new Map<string, Map<string, Float64Array>>();
  const positions = new Map<string, Float64Array>();
  const indices = new Map<string, Uint32Array>();
  face.listPrimitives().forEach((p, i) => {
    const key = PRIMS[i]!;
    targets.set(key, decode(p, names));
    positions.set(key, Float64Array.from(p.getAttribute('POSITION')!.getArray()!));
    indices.set(key, Uint32Array.from(p.getIndices()!.getArray()!));
  });
  return { doc, rig, names, targets, positions, indices };
}

/** Per-vertex weight of a feature (its .z target's z component; no coupling starts from z). */
function weights(h: Loaded, prim: string, feature: string): Float64Array {
  const d = h.targets.get(prim)!.get(`${feature}.z`)!;
  return Float64Array.from({ length: d.length / 3 }, (_, v) => d[3 * v + 2]!);
}
/**
 * Fold-over guards, shares of the outer skin triangles: outside the forced glabella fold at 2.4 (≤ 0.45 /
 * 0.49 %, male / female: disgusted; the goal is 0.5 %, each expression held to it below), all at 1.2
 * (≤ 0.10 / 0.13 %), and inside the glabella zone at 2.4 (≤ 0.20 / 0.66 %: angry) and 1.2 (≤ 0 / 0.07 %).
 * The built files fold exactly what the fold probe's unquantised field folds (scripts/fold-gap.ts):
 * the baked expressions are float32 (scripts/heads/gltf.ts `FLOAT_TARGET_BITS`). See docs/heads.md.
 */
const FOLD_GUARD = { outside24: 0.01, total12: 0.004, glabella24: 0.007, glabella12: 0.001 };
/**
 * The rest of the head set: the bundled heads' guards wherever a head meets them, and where it does not,
 * its own ceiling just above what it reaches (measured 2026-12-22 on the heads with float32 baked
 * expressions: female-young-asian outside the glabella at 2.4 1.13 %; glabella at 2.4 female-young-african
 * 0.75 %, female-old-african 0.71 %; joy and disgust around the narrower mouths are the worst). Every
 * other head meets the bundled guards. Regression guards, not the goal (docs/heads.md, "The rig checks on
 * every head").
 */
const SET_FOLD_GUARD: Readonly<Record<string, Partial<typeof FOLD_GUARD>>> = {
  'female-young-african': { glabella24: 0.008 },
  'female-old-african': { glabella24: 0.0075 },
  'female-young-asian': { outside24: 0.012 },
};
/** Largest gap (m) between the lid margins of a closed blink: 1.5 mm (every head but three asian ones). */
const BLINK_GAP = 0.0015;
/**
 * The heads whose closed lids leave a wider slit (measured 2026-12-22: female-young-asian 1.58 mm,
 * male-young-asian 1.87, male-old-asian 2.00; every other head ≤ 1.26 mm).
 */
const SET_BLINK_GAP: Readonly<Record<string, number>> = {
  'female-young-asian': 0.0017,
  'male-young-asian': 0.002,
  'male-old-asian': 0.0021,
};
/** Today's two heads, whose guards are the tight ones. */
const isBundled = (name: string) => name === 'male' || name === 'female';

const support = (w: Float64Array) => new Set([...w.keys()].filter((v) => w[v]! > 0));

describe.each(HEADS)('%s head', (name) => {
  let h: Loaded;
  beforeAll(async () => {
    h = await load(name);
  });

  it('has Face, EyeLeft and EyeRight nodes; every Face primitive carries all targets in order', () => {
    const nodes = h.doc
      .getRoot()
      .listNodes()
      .map((n) => n.getName());
    expect(nodes).toEqual(expect.arrayContaining(['Head', 'Face', 'EyeLeft', 'EyeRight']));
    expect(h.names.slice(0, REQUIRED_TARGETS.length)).toEqual([...REQUIRED_TARGETS]);
    expect(h.names).toEqual(h.rig.targetNames);
    const face = h.doc
      .getRoot()
      .listMeshes()
      .find((m) => m.getName() === 'Face')!;
    expect(face.listPrimitives()).toHaveLength(4);
    for (const p of face.listPrimitives()) {
      expect(p.listTargets().map((t) => t.getName())).toEqual(h.names);
    }
  });

  it('eyeballs are separate, never deformed, centred on the rig pivots, left at +x', () => {
    const root = h.doc.getRoot();
    for (const [node, pivot] of [
      ['EyeLeft', h.rig.pivots.eyeLeft],
      ['EyeRight', h.rig.pivots.eyeRight],
    ] as const) {
      const n = root.listNodes().find((x) => x.getName() === node)!;
      expect(n.getTranslation()[0]).toBeCloseTo(pivot[0]!, 5);
      expect(n.getTranslation()[1]).toBeCloseTo(pivot[1]!, 5);
      for (const p of n.getMesh()!.listPrimitives()) expect(p.listTargets()).toHaveLength(0);
    }
    expect(h.rig.pivots.eyeLeft[0]).toBeGreaterThan(0.02);
    expect(h.rig.pivots.eyeRight[0]).toBeLessThan(-0.02);
  });

  it("basis targets are weight × unit axis with weights in [0, 1], plus the lip corners' couplings", () => {
    let outside = 0,
      offAxis = 0,
      axisMismatch = 0,
      nonZero = 0;
    for (const prim of PRIMS) {
      for (const f of FEATURES) {
        const w = weights(h, prim, f);
        // Only the lip corners carry couplings (scripts/heads/rig.ts LIP_COUPLING): outward pull → lips
        // part (y) and roll (z), the x response fades at the midline; upward pull → cheek bunches (z);
        // up and back, the region stretched outward (`rise`). The .x one's x component is at most the
        // weight, the .z one's z component at least the weight and at most 1.
        const coupled = prim !== 'mouth' && f.startsWith('LipCorner');
        BASIS_AXES.forEach((axis, a) => {
          const d = h.targets.get(prim)!.get(`${f}.${axis}`)!;
          for (let v = 0; v < w.length; v++) {
            for (let c = 0; c < 3; c++) {
              const value = d[3 * v + c]!;
              if (c !== a) {
                if (value !== 0 && !coupled) offAxis++;
                continue;
              }
              if (coupled && a === 1) continue; // lips part / close with the corner's rise (not a weight)
              if (value < 0 || value > 1) outside++;
              if (coupled && a === 0 && value <= w[v]! + STEP) continue;
              if (coupled && a === 2 && value >= w[v]! - STEP) continue;
              if (Math.abs(value - w[v]!) > STEP) axisMismatch++;
              if (value > 0) nonZero++;
            }
          }
        });
      }
    }
    expect({ outside, offAxis, axisMismatch }).toEqual({ outside: 0, offAxis: 0, axisMismatch: 0 });
    expect(nonZero).toBeGreaterThan(1000);
  });

  it('each of the 18 anchor vertices moves exactly its Table 1 vector (+ overlapping regions), at 1.2 and 2.4', () => {
    const skin = h.targets.get('skin')!;
    expect(h.rig.anchors.map((a) => a.feature).sort()).toEqual([...FEATURES].sort());
    // Own response at the anchor vertex: exactly identity (peak 1 for all 18, the inner brows included).
    for (const a of h.rig.anchors) {
      expect(a.region.peak, a.feature).toBe(1);
      BASIS_AXES.forEach((axis, k) => {
        const t = skin.get(`${a.feature}.${axis}`)!;
        for (let c = 0; c < 3; c++)
          expect(t[3 * a.skinVertex + c]!, `${a.feature}.${axis}[${c}]`).toBeCloseTo(c === k ? 1 : 0, 4);
      });
    }
    // The inner brows share the midline but neither reaches the other's anchor, so where Table 1 carries
    // them past each other each still moves exactly its own vector.
    for (const [f, g] of [
      ['BrowInnerLeft', 'BrowInnerRight'],
      ['BrowInnerRight', 'BrowInnerLeft'],
    ] as const) {
      const a = h.rig.anchors.find((x) => x.feature === f)!;
      expect(weights(h, 'skin', g)[a.skinVertex], `${g} at ${f}`).toBe(0);
    }
    let isolated = 0;
    for (const id of EXPRESSION_IDS)
      for (const gain of [1.2, 2.4]) {
        const vec = expressionVectors(id, gain);
        for (const a of h.rig.anchors) {
          const move = [0, 0, 0],
            own = [0, 0, 0];
          let overlapped = false;
          for (const f of FEATURES) {
            const r = toRendererFrame(vec[f]);
            BASIS_AXES.forEach((axis, k) => {
              const t = skin.get(`${f}.${axis}`)!;
              for (let c = 0; c < 3; c++) {
                const m = r[k]! * t[3 * a.skinVertex + c]!;
                move[c]! += m;
                if (f === a.feature) own[c]! += m;
                else if (t[3 * a.skinVertex + c] !== 0) overlapped = true;
              }
            });
          }
          const table1 = toRendererFrame(vec[a.feature as (typeof FEATURES)[number]]);
          for (let c = 0; c < 3; c++) {
            // The anchor's own region moves it by exactly peak × Table 1 (to 1e-6 m); where no other region
            // reaches the anchor vertex, that is the whole move.
            expect(Math.abs(own[c]! - table1[c]!), `${id} ${gain} ${a.feature}`).toBeLessThan(1e-6);
            if (!overlapped) expect(Math.abs(move[c]! - table1[c]!)).toBeLessThan(1e-6);
          }
          if (!overlapped) isolated++;
        }
      }
    expect(isolated).toBeGreaterThan(0);
  });

  it('upper and lower lips never share a vertex, and the mouth is closed in neutral', () => {
    const upper = new Set([
      ...support(weights(h, 'skin', 'LipUpperLeft')),
      ...support(weights(h, 'skin', 'LipUpperRight')),
    ]);
    const lower = new Set([
      ...support(weights(h, 'skin', 'LipLowerLeft')),
      ...support(weights(h, 'skin', 'LipLowerRight')),
    ]);
    expect(upper.size).toBeGreaterThan(50);
    expect(lower.size).toBeGreaterThan(50);
    expect([...upper].filter((v) => lower.has(v))).toEqual([]);
    // Closed mouth: the two lip regions come within 1 mm of each other.
    const P = h.positions.get('skin')!;
    let closest = Infinity;
    for (const u of upper)
      for (const l of lower)
        closest = Math.min(
          closest,
          Math.hypot(P[3 * u]! - P[3 * l]!, P[3 * u + 1]! - P[3 * l + 1]!, P[3 * u + 2]! - P[3 * l + 2]!),
        );
    expect(closest).toBeLessThan(0.001);
  });

  it('upper and lower eyelids never share a vertex', () => {
    for (const side of ['Left', 'Right']) {
      const up = support(weights(h, 'skin', `LidUpper${side}`));
      const lo = support(weights(h, 'skin', `LidLower${side}`));
      expect(up.size).toBeGreaterThan(20);
      expect(lo.size).toBeGreaterThan(20);
      expect([...up].filter((v) => lo.has(v))).toEqual([]);
    }
  });

  it('each anchor moves only its own region, on its own side, as the rig JSON describes', () => {
    const P = h.positions.get('skin')!;
    for (const a of h.rig.anchors) {
      const w = weights(h, 'skin', a.feature);
      const moved = [...support(w)];
      // The lip corners' z (and y) response is their region plus the rise (the region stretched outward to
      // R·(1 + riseStretch), scripts/heads/rig.ts LIP_COUPLING), so it moves more skin than the region.
      const rise = a.feature.startsWith('LipCorner') ? LIP_COUPLING.riseStretch : 0;
      if (rise) expect(moved.length, a.feature).toBeGreaterThan(a.region.skinVertexCount);
      else expect(moved.length, a.feature).toBe(a.region.skinVertexCount);
      // The anchor sits on its vertex and is (nearly) the most weighted point.
      expect(P[3 * a.skinVertex]!).toBeCloseTo(a.position[0]!, 5);
      expect(w[a.skinVertex]!, a.feature).toBeGreaterThan(0.8 * a.region.peak);
      let maxW = 0,
        cx = 0,
        sw = 0;
      for (const v of moved) {
        const d = Math.hypot(
          P[3 * v]! - a.position[0]!,
          P[3 * v + 1]! - a.position[1]!,
          P[3 * v + 2]! - a.position[2]!,
        );
        if (a.region.radius !== undefined)
          expect(d, `${a.feature} vertex ${v}`).toBeLessThanOrEqual(a.region.radius * (1 + rise) + 1e-6);
        if (!rise) expect(d).toBeLessThanOrEqual(a.region.extent + 1e-6);
        maxW = Math.max(maxW, w[v]!);
        cx += w[v]! * P[3 * v]!;
        sw += w[v]!;
      }
      expect(maxW).toBeLessThanOrEqual(a.region.peak + STEP);
      if (a.feature.endsWith('Left')) expect(cx / sw, a.feature).toBeGreaterThan(0.005);
      if (a.feature.endsWith('Right')) expect(cx / sw, a.feature).toBeLessThan(-0.005);
      if (a.feature === 'Jaw' || a.feature === 'Nostrils') expect(Math.abs(cx / sw)).toBeLessThan(0.001);
    }
  });

  it('the jaw moves the lower teeth and tongue rigidly and leaves the upper teeth', () => {
    const w = weights(h, 'mouth', 'Jaw');
    const ones = [...w].filter((x) => x === 1).length;
    const zeros = [...w].filter((x) => x === 0).length;
    expect(ones + zeros).toBe(w.length);
    expect(zeros).toBeGreaterThan(20); // upper teeth
    expect(ones).toBeGreaterThan(w.length / 2); // lower teeth + tongue
    for (const f of FEATURES) if (f !== 'Jaw') expect(support(weights(h, 'mouth', f)).size, f).toBe(0);
  });

  it.each(EXPRESSION_IDS)('baked expression %s equals the basis weighted by the engine vectors', (id) => {
    const vectors = expressionVectors(id, 1);
    for (const prim of PRIMS) {
      const t = h.targets.get(prim)!;
      const baked = t.get(id)!;
      const sum = new Float64Array(baked.length);
      let gain = 0;
      for (const f of FEATURES) {
        const r = toRendererFrame(vectors[f]);
        BASIS_AXES.forEach((axis, a) => {
          const b = t.get(`${f}.${axis}`)!;
          gain += Math.abs(r[a]!);
          for (let i = 0; i < b.length; i++) sum[i]! += r[a]! * b[i]!;
        });
      }
      const tolerance = STEP * (0.5 + 0.5 * gain) + 1e-9;
      let worst = 0,
        largest = 0;
      for (let i = 0; i < sum.length; i++) {
        worst = Math.max(worst, Math.abs(sum[i]! - baked[i]!));
        largest = Math.max(largest, Math.abs(baked[i]!));
      }
      expect(worst, `${prim} ${id}`).toBeLessThanOrEqual(tolerance);
      if (prim === 'skin') expect(largest, id).toBeGreaterThan(0.003);
    }
  });

  it('Table 1 folds over few skin triangles outside the forced glabella fold, at 1.2 and 2.4 (src/rig/folds.ts)', () => {
    const P = h.positions.get('skin')!,
      I = h.indices.get('skin')!;
    const at = (f: string) => h.rig.anchors.find((a) => a.feature === f)!.position;
    const zone = glabellaZone({
      positions: P,
      indices: I,
      anchors: [at('BrowInnerLeft'), at('BrowInnerRight')],
    });
    expect(zone.filter(Boolean).length).toBeGreaterThan(50);
    const worst = { outside24: 0, total12: 0, glabella24: 0, glabella12: 0 };
    for (const id of EXPRESSION_IDS) {
      const D = h.targets.get('skin')!.get(id)!;
      const c24 = countFolds(foldedTriangles({ positions: P, indices: I, delta: D, gain: 2.4 }), zone);
      const c12 = countFolds(foldedTriangles({ positions: P, indices: I, delta: D, gain: 1.2 }), zone);
      worst.outside24 = Math.max(worst.outside24, c24.outside);
      worst.total12 = Math.max(worst.total12, c12.total);
      worst.glabella24 = Math.max(worst.glabella24, c24.inZone / c24.triangles);
      worst.glabella12 = Math.max(worst.glabella12, c12.inZone / c12.triangles);
    }
    if (process.env['EMOFACE_FOLD_TABLE'])
      console.log(
        `folds ${name}: outside 2.4 ${(100 * worst.outside24).toFixed(2)} %, all 1.2 ${(100 * worst.total12).toFixed(2)} %, glabella 2.4 ${(100 * worst.glabella24).toFixed(2)} %, 1.2 ${(100 * worst.glabella12).toFixed(3)} %`,
      );
    // Regression guards at what the bundled heads reach (docs/heads.md; the goal is 0.5 % outside at 2.4).
    const guard = { ...FOLD_GUARD, ...(isBundled(name) ? {} : SET_FOLD_GUARD[name]) };
    expect(worst.outside24).toBeLessThan(guard.outside24);
    expect(worst.total12).toBeLessThan(guard.total12);
    // The forced glabella fold: Table 1 carries the inner brows past each other above a gain of ≈ 1.23.
    expect(worst.glabella24).toBeLessThan(guard.glabella24);
    expect(worst.glabella12).toBeLessThan(guard.glabella12);
  });

  it('the cheeks and lids fold nothing at 2.4, and every expression ≤ 0.5 % on the bundled heads', () => {
    if (!isBundled(name)) return;
    const P = h.positions.get('skin')!,
      I = h.indices.get('skin')!;
    const t = h.targets.get('skin')!;
    const at = (f: string) => h.rig.anchors.find((a) => a.feature === f)!.position;
    const zone = glabellaZone({
      positions: P,
      indices: I,
      anchors: [at('BrowInnerLeft'), at('BrowInnerRight')],
    });
    for (const id of EXPRESSION_IDS) {
      // Only the cheeks and lids moving (their basis targets × the Table 1 vectors): src/rig/cheek.ts.
      const vectors = expressionVectors(id, 1);
      const D = new Float64Array(P.length);
      for (const f of FEATURES) {
        if (!/^(Cheek|Lid)/.test(f)) continue;
        const r = toRendererFrame(vectors[f]);
        BASIS_AXES.forEach((axis, a) => {
          const b = t.get(`${f}.${axis}`)!;
          for (let i = 0; i < b.length; i++) D[i]! += r[a]! * b[i]!;
        });
      }
      const own = countFolds(foldedTriangles({ positions: P, indices: I, delta: D, gain: 2.4 }), zone);
      expect(own.folded, `${id}: cheeks and lids alone`).toBe(0);
      const all = countFolds(
        foldedTriangles({ positions: P, indices: I, delta: t.get(id)!, gain: 2.4 }),
        zone,
      );
      // The goal, 0.5 %. The worst is disgust, 0.45 / 0.49 % (male / female; the same triangles as the fold
      // probe's, scripts/fold-gap.ts); with int16 baked expressions it was 0.51 / 0.56 % here.
      expect(all.outside, id).toBeLessThanOrEqual(0.005);
    }
  });

  it('each baked expression folds the triangles its basis sum folds (what the renderer draws), at 1.2 and 2.4', () => {
    const P = h.positions.get('skin')!,
      I = h.indices.get('skin')!;
    const t = h.targets.get('skin')!;
    for (const id of EXPRESSION_IDS) {
      const vectors = expressionVectors(id, 1);
      const sum = new Float64Array(P.length);
      for (const f of FEATURES) {
        const r = toRendererFrame(vectors[f]);
        BASIS_AXES.forEach((axis, a) => {
          if (r[a] === 0) return;
          const b = t.get(`${f}.${axis}`)!;
          for (let i = 0; i < b.length; i++) sum[i]! += r[a]! * b[i]!;
        });
      }
      // At most one triangle apart: one that the expression collapses to almost nothing turns on 60 nm
      // (male-young-african disgust at 2.4, female-young-asian joy at 1.2). With int16 baked expressions
      // (±15 µm) the bundled heads were up to 13 triangles apart at 2.4 (male disgust; female joy 8,
      // disgust 6: scripts/fold-gap.ts).
      for (const gain of [1.2, 2.4]) {
        const drawn = foldedTriangles({ positions: P, indices: I, delta: sum, gain });
        const baked = foldedTriangles({ positions: P, indices: I, delta: t.get(id)!, gain });
        const apart = baked.filter((f, k) => f !== drawn[k]).length;
        expect(apart, `${id} at ${gain}`).toBeLessThanOrEqual(isBundled(name) ? 0 : 1);
      }
    }
  });

  it.each(['Left', 'Right'])(
    'Blink.%s closes that eye: the lids meet and stay outside the cornea',
    (side) => {
      const blink = h.targets.get('skin')!.get(`Blink.${side}`)!;
      const P = h.positions.get('skin')!;
      const c = side === 'Left' ? h.rig.pivots.eyeLeft : h.rig.pivots.eyeRight;
      const sign = side === 'Left' ? 1 : -1;
      for (let v = 0; v < P.length / 3; v++) {
        if (blink[3 * v] || blink[3 * v + 1] || blink[3 * v + 2])
          expect(Math.sign(P[3 * v]!), `vertex ${v}`).toBe(sign);
      }
      const up = h.rig.anchors.find((a) => a.feature === `LidUpper${side}`)!.skinVertex;
      const lo = h.rig.anchors.find((a) => a.feature === `LidLower${side}`)!.skinVertex;
      const at = (v: number, t: number) =>
        [0, 1, 2].map((d) => P[3 * v + d]! + t * blink[3 * v + d]! - c[d]!);
      expect(at(up, 1)[1]! - at(up, 0)[1]!).toBeLessThan(-0.005); // upper margin comes down > 5 mm
      // and meets the lower one (within 1.5 mm; three asian heads: SET_BLINK_GAP)
      if (process.env['EMOFACE_FOLD_TABLE'])
        console.log(
          `blink gap ${name} ${side}: ${(1000 * Math.abs(at(up, 1)[1]! - at(lo, 1)[1]!)).toFixed(2)} mm`,
        );
      expect(Math.abs(at(up, 1)[1]! - at(lo, 1)[1]!)).toBeLessThan(SET_BLINK_GAP[name] ?? BLINK_GAP);
      for (let v = 0; v < P.length / 3; v++) {
        if (!(blink[3 * v + 1] || blink[3 * v + 2])) continue;
        const p0 = at(v, 0);
        if (p0[2]! <= 0 || Math.hypot(...p0) < h.rig.corneaRadius) continue;
        for (const t of [0.25, 0.5, 0.75, 1]) {
          expect(Math.hypot(...at(v, t)), `vertex ${v} at ${t}`).toBeGreaterThan(h.rig.corneaRadius - 0.0002);
        }
      }
    },
  );
});

describe('rig JSON', () => {
  const ajv = new Ajv2020({ allErrors: true, strict: true });
  const validate = ajv.compile(JSON.parse(readFileSync('schemas/rig.schema.json', 'utf8')) as object);

  it.each(HEADS)('%s.rig.json validates against schemas/rig.schema.json', (name) => {
    const rig = JSON.parse(readFileSync(`public/heads/${name}.rig.json`, 'utf8')) as unknown;
    expect(validate(rig), JSON.stringify(validate.errors)).toBe(true);
  });

  it('rejects a rig with a missing anchor or a weight peak above 1', () => {
    const rig = JSON.parse(readFileSync('public/heads/male.rig.json', 'utf8')) as RigJson;
    expect(validate({ ...rig, anchors: rig.anchors.slice(1) })).toBe(false);
    const bad = structuredClone(rig);
    bad.anchors[0]!.region.peak = 1.5;
    expect(validate(bad)).toBe(false);
  });
});
