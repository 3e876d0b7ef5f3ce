/**
 * Shading follows the deformation (issue 14 item 2): every Face target of the committed heads carries
 * NORMAL deltas, and for the ten expressions at 2.4 and 1.2 and for seeded random blends, applied through
 * the 54 basis targets with the engine's field, the normal the shader uses — normalize(N + Σ w·ΔN) —
 * matches the normal recomputed from the deformed skin (area-weighted, over the outer skin and the mouth
 * interior welded). The blends are drawn here with the engine's blender, independently of the samples
 * the build fits the deltas to (src/rig/secant.ts).
 */
import { NodeIO, type Primitive } from '@gltf-transform/core';
import { KHRMeshQuantization } from '@gltf-transform/extensions';
import { beforeAll, describe, expect, it } from 'vitest';
import {
  BASIC_EXPRESSIONS,
  EXPRESSION_IDS,
  FEATURES,
  blend,
  createRng,
  expressionVectors,
  toRendererFrame,
  type Vec3,
} from '../src/engine/index.js';
import { BASIS_TARGETS, REQUIRED_TARGETS } from '../src/render/names.js';
import { weldPrimitives } from '../src/rig/mesh.js';
import { areaNormals, blendNormals } from '../src/rig/normals.js';

const HEADS = ['male', 'female'] as const;
const PRIMS = ['skin', 'hair', 'mouth', 'cavity'] as const;
const GAIN = 2.4;
/** Below this height (m) lies the cap of the neck cut, whose ring is split on purpose (a crease). */
const NECK_CAP_Y = -0.16;

function read(prim: Primitive, attribute: 'POSITION' | 'NORMAL', target: number | null): Float64Array {
  const acc =
    target === null ? prim.getAttribute(attribute) : prim.listTargets()[target]!.getAttribute(attribute);
  if (!acc) throw new Error(`no ${attribute}${target === null ? '' : ` on target ${target}`}`);
  const out = new Float64Array(3 * acc.getCount());
  const e: number[] = [];
  for (let v = 0; v < acc.getCount(); v++) out.set(acc.getElement(v, e), 3 * v);
  return out;
}

/** The welded skin (outer skin + mouth interior) with its base and target attributes, per welded vertex. */
interface Skin {
  positions: Float64Array;
  indices: Uint32Array;
  normals: Float64Array;
  /** Per basis target (BASIS_TARGETS order): position and normal deltas. */
  dp: Float64Array[];
  dn: Float64Array[];
}

async function loadSkin(
  name: string,
): Promise<{ skin: Skin; prims: Primitive[]; names: string[]; seam: { vertices: number; worst: number } }> {
  const doc = await new NodeIO().registerExtensions([KHRMeshQuantization]).read(`public/heads/${name}.glb`);
  const face = doc
    .getRoot()
    .listMeshes()
    .find((m) => m.getName() === 'Face')!;
  const names = (face.getExtras() as { targetNames: string[] }).targetNames;
  const prims = face.listPrimitives();
  const parts = [prims[PRIMS.indexOf('skin')]!, prims[PRIMS.indexOf('cavity')]!];
  const weld = weldPrimitives(
    parts.map((p) => ({ positions: read(p, 'POSITION', null), indices: p.getIndices()!.getArray()! })),
    1e-6,
    0,
  );
  const n = weld.positions.length;
  const gather = (get: (p: Primitive) => Float64Array) => {
    const out = new Float64Array(n);
    parts.forEach((p, i) => {
      const a = get(p);
      weld.maps[i]!.forEach((w, v) => out.set(a.subarray(3 * v, 3 * v + 3), 3 * w));
    });
    return out;
  };
  const t = (name: string) => names.indexOf(name);
  // Where the skin and mouth-interior primitives meet (one welded vertex in both): the largest
  // difference of their basis NORMAL deltas.
  const owner = new Int32Array(n / 3).fill(-1);
  weld.maps[0]!.forEach((w, v) => (owner[w] = v));
  const shared = [...weld.maps[1]!.entries()].filter(([, w]) => owner[w]! >= 0);
  let seam = 0;
  for (const b of BASIS_TARGETS) {
    const [a, c] = parts.map((p) => read(p, 'NORMAL', t(b)));
    for (const [v, w] of shared)
      for (let k = 0; k < 3; k++) seam = Math.max(seam, Math.abs(a![3 * owner[w]! + k]! - c![3 * v + k]!));
  }
  return {
    seam: { vertices: shared.length, worst: seam },
    skin: {
      positions: weld.positions,
      indices: weld.indices,
      normals: gather((p) => read(p, 'NORMAL', null)),
      dp: BASIS_TARGETS.map((b) => gather((p) => read(p, 'POSITION', t(b)))),
      dn: BASIS_TARGETS.map((b) => gather((p) => read(p, 'NORMAL', t(b)))),
    },
    prims,
    names,
  };
}

/** Angle (°) between the vectors at vertex v of a and b (stored normals are int8, not exactly unit). */
function angle(a: Float64Array, b: Float64Array, v: number): number {
  const [ax, ay, az] = [a[3 * v]!, a[3 * v + 1]!, a[3 * v + 2]!];
  const [bx, by, bz] = [b[3 * v]!, b[3 * v + 1]!, b[3 * v + 2]!];
  const c = (ax * bx + ay * by + az * bz) / (Math.hypot(ax, ay, az) * Math.hypot(bx, by, bz) || 1);
  return (Math.acos(Math.min(1, Math.max(-1, c))) * 180) / Math.PI;
}

/** Angle statistics (°) of one expression: over the skin vertices whose normal turns. */
export interface NormalError {
  /** Vertices whose recomputed normal turns by more than 0.5° from the neutral one. */
  count: number;
  median: number;
  p99: number;
  /** The same over the vertices of no folded-over triangle (whose recomputed normal is not a surface's). */
  unfolded: { count: number; median: number; p99: number };
}

function quantile(a: number[], q: number): number {
  const s = [...a].sort((x, y) => x - y);
  return s[Math.min(s.length - 1, Math.floor(q * s.length))] ?? 0;
}

/** The 54 basis weights (m) of an expression at a gain. */
function expressionWeights(id: string, gain: number): number[] {
  const vec = expressionVectors(id, gain);
  return FEATURES.flatMap((f) => [...toRendererFrame(vec[f])]);
}

/**
 * Seeded random blends of two or three basic expressions with the engine's blender, at total gains in
 * [0.3, 2.4]: label and basis weights.
 */
function randomBlends(seed: number, count: number): { id: string; w: number[] }[] {
  const rng = createRng(seed);
  return Array.from({ length: count }, () => {
    const pool: string[] = [...BASIC_EXPRESSIONS];
    const ids = Array.from(
      { length: rng() < 0.5 ? 2 : 3 },
      () => pool.splice(Math.floor(rng() * pool.length), 1)[0]!,
    );
    const p = ids.map(() => 0.2 + rng());
    const gain = 0.3 + 2.1 * rng();
    const sum = p.reduce((a, x) => a + x, 0);
    const intensities = Object.fromEntries(ids.map((id, i) => [id, (gain * p[i]!) / sum]));
    const field = blend(intensities);
    const w = FEATURES.flatMap((_f, i) => {
      const v: Vec3 = [field[3 * i]!, field[3 * i + 1]!, field[3 * i + 2]!];
      return [...toRendererFrame(v)];
    });
    const id = ids.map((e) => `${e} ${intensities[e]!.toFixed(2)}`).join(' + ');
    return { id, w };
  });
}

function fieldError(skin: Skin, w: readonly number[]): NormalError {
  const moved = Float64Array.from(skin.positions);
  skin.dp.forEach((d, j) => {
    if (w[j] !== 0) for (let i = 0; i < moved.length; i++) moved[i]! += w[j]! * d[i]!;
  });
  const truth = areaNormals(moved, skin.indices);
  const neutral = areaNormals(skin.positions, skin.indices);
  const shaded = blendNormals(skin.normals, skin.dn, w);
  const folded = new Uint8Array(moved.length / 3);
  const I = skin.indices;
  const cross = (P: Float64Array, t: number) => {
    const [a, b, c] = [3 * I[t]!, 3 * I[t + 1]!, 3 * I[t + 2]!];
    const u = [P[b]! - P[a]!, P[b + 1]! - P[a + 1]!, P[b + 2]! - P[a + 2]!];
    const v = [P[c]! - P[a]!, P[c + 1]! - P[a + 1]!, P[c + 2]! - P[a + 2]!];
    return [u[1]! * v[2]! - u[2]! * v[1]!, u[2]! * v[0]! - u[0]! * v[2]!, u[0]! * v[1]! - u[1]! * v[0]!];
  };
  for (let t = 0; t < I.length; t += 3) {
    const a = cross(skin.positions, t),
      b = cross(moved, t);
    if (a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]! <= 0) for (let k = 0; k < 3; k++) folded[I[t + k]!] = 1;
  }
  const all: number[] = [],
    unfolded: number[] = [];
  for (let v = 0; v < folded.length; v++) {
    // The cap of the neck cut is a crease on purpose: its stored normals are not the welded ones.
    if (angle(neutral, truth, v) <= 0.5 || skin.positions[3 * v + 1]! < NECK_CAP_Y) continue;
    const e = angle(shaded, truth, v);
    all.push(e);
    if (!folded[v]) unfolded.push(e);
  }
  return {
    count: all.length,
    median: quantile(all, 0.5),
    p99: quantile(all, 0.99),
    unfolded: { count: unfolded.length, median: quantile(unfolded, 0.5), p99: quantile(unfolded, 0.99) },
  };
}

describe.each(HEADS)('%s head: NORMAL deltas', (name) => {
  let loaded: Awaited<ReturnType<typeof loadSkin>>;
  beforeAll(async () => {
    loaded = await loadSkin(name);
  });

  it('every target of every Face primitive carries NORMAL', () => {
    expect(loaded.names).toEqual([...REQUIRED_TARGETS]);
    for (const p of loaded.prims) {
      expect(p.listTargets()).toHaveLength(REQUIRED_TARGETS.length);
      for (const t of p.listTargets())
        expect(t.getAttribute('NORMAL'), REQUIRED_TARGETS.join()).not.toBeNull();
    }
  });

  it('the skin and the mouth interior carry the same basis NORMAL deltas where they meet (no seam)', () => {
    expect(loaded.seam.vertices).toBeGreaterThan(50);
    expect(loaded.seam.worst).toBe(0);
  });

  it('the base normals are the area-weighted normals of the welded skin (no seam at the mouth interior)', () => {
    const n = areaNormals(loaded.skin.positions, loaded.skin.indices);
    let worst = 0;
    for (let v = 0; v < n.length / 3; v++) {
      if (loaded.skin.positions[3 * v + 1]! < NECK_CAP_Y) continue; // the neck cut is a crease on purpose
      worst = Math.max(worst, angle(n, loaded.skin.normals, v));
    }
    expect(worst).toBeLessThan(1.5); // int8 storage
  });

  const report = (title: string, rows: ({ id: string } & NormalError)[]) =>
    console.log(
      `${name}, ${title}: vertices turning > 0.5°, median °, p99 °; without folded-over triangles: vertices, median, p99\n` +
        rows
          .map(
            (r) =>
              `  ${r.id.padEnd(13)} ${r.count} ${r.median.toFixed(2)} ${r.p99.toFixed(2)}; ${r.unfolded.count} ${r.unfolded.median.toFixed(2)} ${r.unfolded.p99.toFixed(2)}`,
          )
          .join('\n'),
    );
  // Issue 14's goal: median ≤ 2°, p99 ≤ 10° — over the vertices of no folded-over triangle, whose
  // recomputed normal is not a surface's (fold-overs at 2.4 are issue 14 item 5; with them, joy's p99 is
  // 12° on the male head and 24° on the female).
  const expectGoal = (rows: ({ id: string } & NormalError)[]) => {
    for (const r of rows) expect(r.median, r.id).toBeLessThanOrEqual(2);
    for (const r of rows) expect(r.unfolded.p99, r.id).toBeLessThanOrEqual(10);
  };

  for (const gain of [GAIN, GAIN / 2])
    it(`the ten expressions at ${gain}: shaded normals against recomputed ones`, () => {
      const rows = EXPRESSION_IDS.map((id) => ({
        id,
        ...fieldError(loaded.skin, expressionWeights(id, gain)),
      }));
      report(`the ten expressions at ${gain}`, rows);
      expectGoal(rows);
    });

  it('each feature of each basic expression alone at 2.4: shaded normals against recomputed ones', () => {
    const rows = BASIC_EXPRESSIONS.flatMap((id) => {
      const all = expressionWeights(id, GAIN);
      return FEATURES.flatMap((f, i) => {
        if (all.slice(3 * i, 3 * i + 3).every((x) => x === 0)) return [];
        const w = all.map((x, j) => (Math.floor(j / 3) === i ? x : 0));
        return [{ id: `${id} ${f}`, ...fieldError(loaded.skin, w) }];
      });
    });
    report('single features', rows);
    expectGoal(rows);
  });

  it('seeded random blends of basic expressions at gains 0.3–2.4: shaded normals against recomputed ones', () => {
    const rows = randomBlends(20261215, 12).map(({ id, w }) => ({ id, ...fieldError(loaded.skin, w) }));
    report('random blends', rows);
    expectGoal(rows);
  });
});
