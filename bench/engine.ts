/**
 * §3 Engine: per-frame CPU cost of `EmotionModel.update` + `field()` (the blend) for 1, 100 and 1000
 * faces, against the naive path a direct port of the 3D-tool approach takes: every frame, every vertex
 * of the mesh is moved on the CPU by Σ over the 18 anchors of weight × displacement.
 *
 * The naive path uses the real male head: its Face vertex count and each anchor's per-vertex weight,
 * read from the basis morph targets of public/heads/male.glb (a basis target is a 1 m move of its
 * anchor, so the target's delta is the weight).
 */
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { join } from 'node:path';
import {
  EXPRESSION_IDS,
  EmotionModel,
  FEATURES,
  createField,
  type FeatureField,
} from '../src/engine/index.js';
import type { Figure } from './lib/figures.js';
import { ROOT, type BenchOptions } from './lib/context.js';
import { median, repeat, spread } from './lib/stats.js';

const DT = 1 / 60;

/** The male head's anchor weights: `weights[a * vertices + v]`, plus rest positions. */
export interface HeadWeights {
  readonly vertices: number;
  readonly weights: Float32Array;
  readonly rest: Float32Array;
}

/** Reads the Face mesh's vertex count and per-anchor weights from a head glb. */
export async function readHeadWeights(file = join(ROOT, 'public/heads/male.glb')): Promise<HeadWeights> {
  const doc = await new NodeIO().registerExtensions(ALL_EXTENSIONS).read(file);
  const face = doc
    .getRoot()
    .listMeshes()
    .find((m) => m.getName() === 'Face');
  if (!face) throw new Error(`${file}: no Face mesh`);
  const names = (face.getExtras() as { targetNames?: string[] }).targetNames ?? [];
  const prims = face.listPrimitives();
  const vertices = prims.reduce((s, p) => s + p.getAttribute('POSITION')!.getCount(), 0);
  const weights = new Float32Array(FEATURES.length * vertices);
  const rest = new Float32Array(3 * vertices);
  const e = [0, 0, 0];
  let base = 0;
  for (const p of prims) {
    const pos = p.getAttribute('POSITION')!;
    const n = pos.getCount();
    for (let v = 0; v < n; v++) {
      pos.getElement(v, e);
      rest.set(e, 3 * (base + v));
    }
    const targets = p.listTargets();
    FEATURES.forEach((f, a) => {
      const t = names.indexOf(`${f}.x`);
      const acc = targets[t]?.getAttribute('POSITION');
      if (t < 0 || !acc) throw new Error(`${file}: no basis target ${f}.x`);
      for (let v = 0; v < n; v++) weights[a * vertices + base + v] = acc.getElement(v, e)[0]!;
    });
    base += n;
  }
  return { vertices, weights, rest };
}

/** A face of the benchmark: its model and output field, retriggered now and then like an agent. */
interface Face {
  readonly model: EmotionModel;
  readonly out: FeatureField;
  readonly offset: number;
}

function makeFaces(n: number): Face[] {
  return Array.from({ length: n }, (_, i) => {
    const model = new EmotionModel();
    model.setMood('joy', 0.2);
    return { model, out: createField(), offset: (i * 7) % 90 };
  });
}

/** One frame of the engine path for every face: occasional triggers, update, field. */
function engineFrame(faces: readonly Face[], frame: number): void {
  for (let i = 0; i < faces.length; i++) {
    const f = faces[i]!;
    if ((frame + f.offset) % 90 === 0)
      f.model.trigger(EXPRESSION_IDS[(frame + i) % EXPRESSION_IDS.length]!, 1.2);
    f.model.update(DT);
    f.model.field(f.out);
  }
}

/** The naive path's vertex loop: positions = rest + Σ_a w_a(v) · d_a, dense over every vertex and anchor. */
function moveVertices(h: HeadWeights, field: FeatureField, out: Float32Array, d: Float64Array): void {
  const V = h.vertices;
  const w = h.weights;
  const A = FEATURES.length;
  for (let a = 0; a < A; a++) {
    // Table 1 frame [z, x, y] → renderer (x, −y, z), as applyFeatureDisplacements does.
    d[3 * a] = field[3 * a + 1]!;
    d[3 * a + 1] = -field[3 * a + 2]!;
    d[3 * a + 2] = field[3 * a]!;
  }
  for (let v = 0; v < V; v++) {
    let x = h.rest[3 * v]!,
      y = h.rest[3 * v + 1]!,
      z = h.rest[3 * v + 2]!;
    for (let a = 0; a < A; a++) {
      const k = w[a * V + v]!;
      x += k * d[3 * a]!;
      y += k * d[3 * a + 1]!;
      z += k * d[3 * a + 2]!;
    }
    out[3 * v] = x;
    out[3 * v + 1] = y;
    out[3 * v + 2] = z;
  }
}

/**
 * CPU microseconds (user + system of this process, so time the scheduler gave to other processes on
 * this shared machine does not count) per face per frame over `frames` frames of `faces`. The wall-clock
 * figure goes to `wall`.
 */
function timeFrames(
  faces: readonly Face[],
  frames: number,
  wall: number[],
  perFace?: (f: Face, i: number) => void,
): number {
  const c0 = process.cpuUsage();
  const t0 = performance.now();
  for (let k = 0; k < frames; k++) {
    engineFrame(faces, k);
    if (perFace) for (let i = 0; i < faces.length; i++) perFace(faces[i]!, i);
  }
  const c = process.cpuUsage(c0);
  wall.push(((performance.now() - t0) * 1000) / (frames * faces.length));
  return (c.user + c.system) / (frames * faces.length);
}

export async function benchEngine(o: BenchOptions): Promise<Figure[]> {
  const head = await readHeadWeights();
  const nonZero = head.weights.reduce((s, w) => s + (w !== 0 ? 1 : 0), 0);
  const reps = o.quick ? 3 : 7;
  const figures: Figure[] = [];
  const engine = new Map<number, number>();
  for (const n of [1, 100, 1000]) {
    const faces = makeFaces(n);
    const frames = Math.max(60, Math.round(120_000 / n)); // ≥ 120 000 face-frames per repetition
    const wall: number[] = [];
    const us = await repeat(() => timeFrames(faces, frames, wall), { warmup: 2, reps });
    wall.splice(0, 2);
    engine.set(n, median(us));
    figures.push({
      id: `engine.perFace.${n}`,
      section: '3 engine',
      label: `update + field, ${n} face${n > 1 ? 's' : ''} (per face per frame)`,
      value: median(us),
      unit: 'µs',
      goal: { op: '<=', value: 2 },
      detail: `CPU time ${spread(us, 3)}; wall ${spread(wall, 3)}; ${frames} frames of 1/60 s per repetition, a trigger every 1.5 s per face, mood on`,
      digits: 3,
    });
  }
  // The naive path at 1000 faces: each face's own vertex buffer, moved every frame.
  const n = 1000;
  const faces = makeFaces(n);
  const buffers = faces.map(() => new Float32Array(3 * head.vertices));
  const d = new Float64Array(3 * FEATURES.length);
  const frames = o.quick ? 1 : 2;
  const naiveWall: number[] = [];
  const naive = await repeat(
    () => timeFrames(faces, frames, naiveWall, (f, i) => moveVertices(head, f.out, buffers[i]!, d)),
    { warmup: 1, reps: o.quick ? 2 : 3 },
  );
  const ratio = median(naive) / engine.get(n)!;
  figures.push(
    {
      id: 'engine.naivePerFace.1000',
      section: '3 engine',
      label: `naive CPU vertex path, 1000 faces (per face per frame)`,
      value: median(naive),
      unit: 'µs',
      better: 'lower',
      detail: `CPU time ${spread(naive, 0)}; wall ${spread(naiveWall.slice(1), 0)}; ${head.vertices} vertices × ${FEATURES.length} anchors dense (${((100 * nonZero) / head.weights.length).toFixed(1)}% of the weights are non-zero), ${frames} frame(s) per repetition`,
      digits: 0,
    },
    {
      id: 'engine.speedup.1000',
      section: '3 engine',
      label: 'engine vs naive at 1000 faces',
      value: ratio,
      unit: '×',
      goal: { op: '>=', value: 50 },
      detail: 'median naive ÷ median engine CPU time per face per frame',
      digits: 0,
    },
  );
  return figures;
}
