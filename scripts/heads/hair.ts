/**
 * Eyebrows, upper and lower eyelashes and the upper lash line, generated as thin tapered strips (the CC0 data has neither as usable
 * geometry). Every hair is bound to the skin triangle under its root (barycentric weights), so each
 * morph target moves it exactly as it moves the skin there: brows follow the brow anchors, lashes
 * follow the lids, including the blink.
 */
import { castFromFront, vertexNormals } from '../../src/rig/geometry.js';
import type { Part } from './base.js';
import { mulberry32 } from './rng.js';

/** Generated hair geometry plus its binding to skin vertices. */
export interface HairPart extends Part {
  readonly normals: Float64Array;
  /** Per vertex: three skin vertex indices and their barycentric weights. */
  readonly bindVertices: Uint32Array;
  readonly bindWeights: Float32Array;
  /** Per vertex: 0 eyebrow, 1 eyelash. */
  readonly kind: Uint8Array;
}

type V3 = [number, number, number];
const sub = (a: readonly number[], b: readonly number[]): V3 => [a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!];
const cross = (a: V3, b: V3): V3 => [
  a[1] * b[2] - a[2] * b[1],
  a[2] * b[0] - a[0] * b[2],
  a[0] * b[1] - a[1] * b[0],
];
const norm = (a: V3): V3 => {
  const l = Math.hypot(a[0], a[1], a[2]) || 1;
  return [a[0] / l, a[1] / l, a[2] / l];
};
const dot = (a: V3, b: V3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

interface Root {
  readonly tri: readonly [number, number, number];
  readonly bary: readonly [number, number, number];
  readonly point: V3;
  readonly normal: V3;
}

function rootAt(skin: Part, normals: Float64Array, x: number, y: number): Root | null {
  const hit = castFromFront(skin.positions, skin.indices, x, y);
  if (!hit) return null;
  const tri = [0, 1, 2].map((k) => skin.indices[3 * hit.triangle + k]!) as [number, number, number];
  const nrm: V3 = [0, 0, 0];
  tri.forEach((v, k) => {
    for (let d = 0; d < 3; d++) nrm[d]! += hit.bary[k]! * normals[3 * v + d]!;
  });
  return { tri, bary: hit.bary, point: [...hit.point], normal: norm(nrm) };
}

/** Accumulates strips into one part. */
class StripBuilder {
  readonly pos: number[] = [];
  readonly nrm: number[] = [];
  readonly idx: number[] = [];
  readonly bindV: number[] = [];
  readonly bindW: number[] = [];
  readonly kind: number[] = [];
  /** Kind of the hairs added next (0 brow, 1 lash). */
  current = 0;
  /**
   * Adds one hair: a strip along `points` (root first) with half-widths `widths`, facing `normal`.
   */
  add(root: Root, points: readonly V3[], widths: readonly number[]): void {
    // Two vertices per point, except a zero-width tip, which is one.
    const base = this.pos.length / 3;
    const last = points.length - 1;
    const pointed = widths[last] === 0;
    for (let i = 0; i < points.length; i++) {
      const p = points[i]!;
      const along = norm(sub(points[Math.min(i + 1, last)]!, points[Math.max(i - 1, 0)]!));
      const side = norm(cross(root.normal, along));
      const sides = pointed && i === last ? [0] : [-1, 1];
      for (const s of sides) {
        const w = s * widths[i]!;
        this.pos.push(p[0] + side[0] * w, p[1] + side[1] * w, p[2] + side[2] * w);
        this.nrm.push(...root.normal);
        this.bindV.push(...root.tri);
        this.bindW.push(...root.bary);
        this.kind.push(this.current);
      }
      if (i > 0) {
        const a = base + 2 * (i - 1);
        if (pointed && i === last) this.idx.push(a, a + 1, a + 2);
        else this.idx.push(a, a + 1, a + 2, a + 1, a + 3, a + 2);
      }
    }
  }
  build(): HairPart {
    const n = this.pos.length / 3;
    return {
      positions: Float64Array.from(this.pos),
      normals: Float64Array.from(this.nrm),
      indices: Uint32Array.from(this.idx),
      source: new Int32Array(n).fill(-1),
      dataSource: new Int32Array(n).fill(-1),
      bindVertices: Uint32Array.from(this.bindV),
      bindWeights: Float32Array.from(this.bindW),
      kind: Uint8Array.from(this.kind),
    };
  }
}

/** Eye and brow layout for one side, all in metres relative to the eyeball centre. */
interface BrowShape {
  /** Brow centre line y above the eye centre at s ∈ [0, 1] (inner → outer). */
  readonly y: (s: number) => number;
  /** Half-height of the brow at s. */
  readonly half: (s: number) => number;
  /** Inner and outer x offsets (towards the nose is negative, for the character's left side). */
  readonly inner: number;
  readonly outer: number;
}

const BROW: BrowShape = {
  y: (s) =>
    0.0195 +
    0.0055 * Math.sin(Math.PI * Math.min(1, s / 0.75) * 0.5) -
    (0.006 * Math.max(0, s - 0.75)) / 0.25,
  half: (s) => 0.0042 * (1 - 0.65 * s) + 0.0008,
  inner: -0.0125,
  outer: 0.0245,
};

/** Options for the generated hair. */
export interface HairOptions {
  /** Brow hairs per side. */
  readonly browHairs: number;
  /** Upper lashes per eye. */
  readonly lashes: number;
  /** Lower lashes per eye (shorter, finer, pointing down). */
  readonly lowerLashes: number;
  /** Seed of the hair layout (same seed → same hairs). */
  readonly seed: number;
  /** Brow hair length scale (1 = 7 mm at the inner end). */
  readonly browLength: number;
}

/**
 * Generates brows, upper lashes with their lash line, and lower lashes for both eyes.
 * @param eyeCentres eyeball centres (m, head frame)
 * @param eyeRadius cornea radius (m), lashes start on the lid margin just in front of it
 */
export function buildHair(
  skin: Part,
  eyeCentres: { left: readonly number[]; right: readonly number[] },
  eyeRadius: number,
  options: HairOptions,
): HairPart {
  const normals = vertexNormals(skin.positions, skin.indices);
  const rand = mulberry32(options.seed);
  const out = new StripBuilder();
  for (const side of [1, -1] as const) {
    const c = side > 0 ? eyeCentres.left : eyeCentres.right;
    out.current = 0;
    // Eyebrow: roots scattered in the brow shape, hairs lying flat, pointing up at the inner end and
    // sweeping outwards along the brow.
    for (let h = 0; h < options.browHairs; h++) {
      const s = Math.sqrt(rand()) * 0.2 + rand() * 0.8 * (h % 3 === 0 ? 0.6 : 1);
      const sc = Math.min(1, s);
      const v = (rand() * 2 - 1) * BROW.half(sc);
      const xr = c[0]! + side * (BROW.inner + (BROW.outer - BROW.inner) * sc);
      const yr = c[1]! + BROW.y(sc) + v;
      const root = rootAt(skin, normals, xr, yr);
      if (!root) continue;
      const angle =
        (1 - smooth(sc / 0.35)) * 1.25 +
        0.12 -
        0.25 * sc +
        (rand() - 0.5) * 0.35 -
        ((0.6 * v) / BROW.half(sc)) * 0.3;
      const dir2: V3 = [side * Math.cos(angle), Math.sin(angle), 0];
      const t = norm(sub(dir2, root.normal.map((q) => q * dot(dir2, root.normal)) as V3));
      const len = options.browLength * (0.0075 - 0.003 * sc) * (0.75 + 0.5 * rand());
      const lift = 0.00025;
      const pts: V3[] = [0, 1].map((f) => {
        const curl = -0.12 * f * f * len;
        return [
          root.point[0] + root.normal[0] * (lift + 0.0006 * f) + t[0] * f * len + root.normal[0] * curl,
          root.point[1] + root.normal[1] * (lift + 0.0006 * f) + t[1] * f * len + root.normal[1] * curl,
          root.point[2] + root.normal[2] * (lift + 0.0006 * f) + t[2] * f * len + root.normal[2] * curl,
        ];
      });
      out.add(root, pts, [0.00026, 0]);
    }
    // Upper lashes along the lid margin: scan up from the eye centre until the ray meets skin in
    // front of the cornea; that first skin point is the margin.
    out.current = 1;
    const margin = (xr: number, dir: 1 | -1): Root | null => {
      for (let k = 0; k < 90; k++) {
        const yy = c[1]! + dir * (-0.004 + 0.0002 * k);
        const r = rootAt(skin, normals, xr, yy);
        if (!r) continue;
        const dz = r.point[2] - c[2]!;
        const dist = Math.hypot(r.point[0] - c[0]!, r.point[1] - c[1]!, dz);
        // The lower lid lies closer against the eyeball than the upper one.
        const clear = dir > 0 ? eyeRadius + 0.0002 : eyeRadius - 0.0003;
        if (
          dist > clear &&
          dz > 0 &&
          dir * (r.point[1] - c[1]!) > -0.002 &&
          dot(r.normal, [0, -dir, 0]) > -0.2
        )
          return r;
      }
      return null;
    };
    const lashCount = options.lashes;
    for (let h = 0; h < lashCount; h++) {
      const s = (h + 0.5 + (rand() - 0.5) * 0.6) / lashCount;
      const xr = c[0]! + side * (-0.0125 + 0.0265 * s);
      const root = margin(xr, 1);
      if (!root) continue;
      const edge = 1 - Math.abs(2 * s - 1);
      const len = (0.0035 + 0.004 * Math.sqrt(edge)) * (0.85 + 0.3 * rand());
      const out3 = norm(sub(root.point, c));
      const fwd = norm([out3[0] * 0.6 + side * 0.15 * (s - 0.4), 0.1, 1]);
      const pts: V3[] = [0, 0.5, 1].map((f) => {
        const up = (0.1 + 0.9 * f * f) * len * 0.8;
        return [
          root.point[0] + fwd[0] * f * len * 0.8,
          root.point[1] + up - 0.0003 + 0.0003 * (1 - f),
          root.point[2] + 0.0002 + fwd[2] * f * len * 0.65,
        ];
      });
      out.add(root, pts, [0.00022, 0.00015, 0]);
    }
    // The lash line: the roots of a real upper lash row are dense enough to draw a dark line along the
    // margin; short strips lying along it, each bound to the skin under its start.
    const lineCount = 30;
    for (let h = 0; h < lineCount; h++) {
      const s0 = (h + 0.5) / lineCount;
      const at = (s: number) => c[0]! + side * (-0.0115 + 0.0245 * s);
      const a = margin(at(s0), 1),
        b = margin(at(s0 + 1.6 / lineCount), 1);
      if (!a || !b) continue;
      const lift = (p: V3): V3 => [p[0], p[1] + 0.0001, p[2] + 0.00035];
      const edge = 1 - Math.abs(2 * s0 - 1);
      // Facing the front (the margin's own normal faces down, which would show the strip edge-on).
      const facing: Root = { ...a, normal: [0, 0, 1] };
      out.add(facing, [lift(a.point), lift(b.point)], [0.00018 + 0.00022 * Math.sqrt(edge), 0.00018]);
    }
    // Lower lashes: the same scan downwards; fewer, shorter and finer, pointing down and forward.
    for (let h = 0; h < options.lowerLashes; h++) {
      const s = (h + 0.5 + (rand() - 0.5) * 0.6) / options.lowerLashes;
      const xr = c[0]! + side * (-0.008 + 0.021 * s);
      const root = margin(xr, -1);
      if (!root) continue;
      const edge = 1 - Math.abs(2 * s - 1);
      const len = (0.0018 + 0.0018 * Math.sqrt(edge)) * (0.8 + 0.4 * rand());
      const pts: V3[] = [0, 0.5, 1].map((f) => [
        root.point[0] + side * 0.15 * f * len,
        root.point[1] - (0.15 + 0.85 * f * f) * len * 0.8 + 0.0002 * (1 - f),
        root.point[2] + 0.0002 + f * len * 0.55,
      ]);
      out.add(root, pts, [0.00012, 0.00008, 0]);
    }
  }
  return out.build();
}

function smooth(t: number): number {
  const c = Math.min(1, Math.max(0, t));
  return c * c * (3 - 2 * c);
}
