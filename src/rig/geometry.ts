/**
 * Mesh-geometry helpers shared by the rig library, the heads build (scripts/heads/) and the rig editor:
 * normals, adjacency, geodesic (surface) distance, ray casts from the front. Pure: no three.js, no DOM.
 */

/**
 * The cross product (b − a) × (c − a) of triangle `t` of `indices` over `positions` (twice its area
 * along its normal), written to `out[o..o+2]`.
 */
export function faceCross(
  positions: ArrayLike<number>,
  indices: ArrayLike<number>,
  t: number,
  out: Float64Array,
  o: number,
): void {
  const a = 3 * indices[3 * t]!,
    b = 3 * indices[3 * t + 1]!,
    c = 3 * indices[3 * t + 2]!;
  const ux = positions[b]! - positions[a]!,
    uy = positions[b + 1]! - positions[a + 1]!,
    uz = positions[b + 2]! - positions[a + 2]!;
  const vx = positions[c]! - positions[a]!,
    vy = positions[c + 1]! - positions[a + 1]!,
    vz = positions[c + 2]! - positions[a + 2]!;
  out[o] = uy * vz - uz * vy;
  out[o + 1] = uz * vx - ux * vz;
  out[o + 2] = ux * vy - uy * vx;
}

/** Unnormalised area-weighted vertex normals (Σ (b − a) × (c − a) over the triangles at each vertex). */
export function normalSums(positions: ArrayLike<number>, indices: ArrayLike<number>): Float64Array {
  const m = new Float64Array(positions.length);
  const n = new Float64Array(3);
  for (let t = 0; 3 * t + 2 < indices.length; t++) {
    faceCross(positions, indices, t, n, 0);
    for (let k = 0; k < 3; k++) {
      const i = 3 * indices[3 * t + k]!;
      m[i]! += n[0]!;
      m[i + 1]! += n[1]!;
      m[i + 2]! += n[2]!;
    }
  }
  return m;
}

/** Vertex normals (area-weighted face normals, normalised) for an indexed triangle mesh. */
export function vertexNormals(positions: Float64Array, indices: Uint32Array): Float64Array {
  return normalizeEach(normalSums(positions, indices));
}

/** Scales every xyz triple of `v` to unit length in place (zero stays zero); returns `v`. */
export function normalizeEach(v: Float64Array): Float64Array {
  for (let i = 0; i < v.length; i += 3) {
    const l = Math.hypot(v[i]!, v[i + 1]!, v[i + 2]!) || 1;
    v[i]! /= l;
    v[i + 1]! /= l;
    v[i + 2]! /= l;
  }
  return v;
}

/** Vertex adjacency in compressed form: neighbours of v are `list[start[v] .. start[v+1])`. */
export interface Adjacency {
  readonly start: Uint32Array;
  readonly list: Uint32Array;
}

/** Builds the (undirected, deduplicated, sorted) edge adjacency of a triangle mesh. */
export function adjacency(vertexCount: number, indices: Uint32Array): Adjacency {
  const sets: Set<number>[] = Array.from({ length: vertexCount }, () => new Set<number>());
  for (let t = 0; t < indices.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = indices[t + k]!,
        b = indices[t + ((k + 1) % 3)]!;
      sets[a]!.add(b);
      sets[b]!.add(a);
    }
  }
  const start = new Uint32Array(vertexCount + 1);
  for (let v = 0; v < vertexCount; v++) start[v + 1] = start[v]! + sets[v]!.size;
  const list = new Uint32Array(start[vertexCount]!);
  for (let v = 0; v < vertexCount; v++)
    list.set(
      [...sets[v]!].sort((x, y) => x - y),
      start[v]!,
    );
  return { start, list };
}

/**
 * Distance along the surface (Dijkstra over mesh edges) from the seed vertices, walking only
 * through vertices for which `allowed(v)` is true. Unreached vertices get `Infinity`.
 * @param maxDistance stop expanding past this distance (same units as positions)
 */
export function surfaceDistance(
  positions: Float64Array,
  adj: Adjacency,
  seeds: readonly number[],
  allowed: (v: number) => boolean,
  maxDistance: number,
): Float64Array {
  const n = adj.start.length - 1;
  const dist = new Float64Array(n).fill(Infinity);
  const heap = new MinHeap();
  for (const s of seeds) {
    if (!allowed(s)) continue;
    dist[s] = 0;
    heap.push(0, s);
  }
  while (heap.size > 0) {
    const [d, v] = heap.pop();
    if (d > dist[v]! || d > maxDistance) continue;
    for (let k = adj.start[v]!; k < adj.start[v + 1]!; k++) {
      const u = adj.list[k]!;
      if (!allowed(u)) continue;
      const nd =
        d +
        Math.hypot(
          positions[3 * u]! - positions[3 * v]!,
          positions[3 * u + 1]! - positions[3 * v + 1]!,
          positions[3 * u + 2]! - positions[3 * v + 2]!,
        );
      if (nd < dist[u]!) {
        dist[u] = nd;
        heap.push(nd, u);
      }
    }
  }
  return dist;
}

/** Binary min-heap of (key, value) pairs; ties broken by value so runs are deterministic. */
class MinHeap {
  private readonly keys: number[] = [];
  private readonly values: number[] = [];
  get size(): number {
    return this.keys.length;
  }
  push(key: number, value: number): void {
    this.keys.push(key);
    this.values.push(value);
    let i = this.keys.length - 1;
    while (i > 0) {
      const p = (i - 1) >> 1;
      if (!this.less(i, p)) break;
      this.swap(i, p);
      i = p;
    }
  }
  pop(): [number, number] {
    const top: [number, number] = [this.keys[0]!, this.values[0]!];
    const lastK = this.keys.pop()!,
      lastV = this.values.pop()!;
    if (this.keys.length > 0) {
      this.keys[0] = lastK;
      this.values[0] = lastV;
      let i = 0;
      for (;;) {
        const l = 2 * i + 1,
          r = l + 1;
        let m = i;
        if (l < this.keys.length && this.less(l, m)) m = l;
        if (r < this.keys.length && this.less(r, m)) m = r;
        if (m === i) break;
        this.swap(i, m);
        i = m;
      }
    }
    return top;
  }
  private less(i: number, j: number): boolean {
    return (
      this.keys[i]! < this.keys[j]! || (this.keys[i] === this.keys[j] && this.values[i]! < this.values[j]!)
    );
  }
  private swap(i: number, j: number): void {
    [this.keys[i], this.keys[j]] = [this.keys[j]!, this.keys[i]!];
    [this.values[i], this.values[j]] = [this.values[j]!, this.values[i]!];
  }
}

/** Where a ray met a triangle: triangle index (first index / 3), barycentrics and the hit point. */
export interface SurfaceHit {
  readonly triangle: number;
  readonly bary: readonly [number, number, number];
  readonly point: readonly [number, number, number];
}

/**
 * Casts a ray from (x, y, +∞) towards −z and returns the front-most triangle it meets, or null.
 * Used to drop brow hairs onto the forehead.
 */
export function castFromFront(
  positions: Float64Array,
  indices: Uint32Array,
  x: number,
  y: number,
): SurfaceHit | null {
  let best: SurfaceHit | null = null;
  for (let t = 0; t < indices.length; t += 3) {
    const a = 3 * indices[t]!,
      b = 3 * indices[t + 1]!,
      c = 3 * indices[t + 2]!;
    const ax = positions[a]!,
      ay = positions[a + 1]!,
      bx = positions[b]!,
      by = positions[b + 1]!,
      cx = positions[c]!,
      cy = positions[c + 1]!;
    const det = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy);
    if (Math.abs(det) < 1e-14) continue;
    const l0 = ((by - cy) * (x - cx) + (cx - bx) * (y - cy)) / det;
    const l1 = ((cy - ay) * (x - cx) + (ax - cx) * (y - cy)) / det;
    const l2 = 1 - l0 - l1;
    if (l0 < 0 || l1 < 0 || l2 < 0) continue;
    const z = l0 * positions[a + 2]! + l1 * positions[b + 2]! + l2 * positions[c + 2]!;
    if (best === null || z > best.point[2]) best = { triangle: t / 3, bary: [l0, l1, l2], point: [x, y, z] };
  }
  return best;
}
