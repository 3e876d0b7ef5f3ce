/**
 * A head's surface as one welded triangle mesh: glTF files split vertices at UV and normal seams and
 * spread a head over several primitives; the surface walk of the weight computation needs one
 * connected vertex set. Pure: no three.js, no DOM.
 */
import { adjacency, type Adjacency } from './geometry.js';

/** One primitive's geometry (m, head frame). `indices` null = non-indexed triangles. */
export interface PrimitiveGeometry {
  readonly positions: ArrayLike<number>;
  readonly indices: ArrayLike<number> | null;
}

/** The welded surface. */
export interface WeldedMesh {
  /** Welded vertex positions, xyz (m). */
  readonly positions: Float64Array;
  /** Triangles over welded vertices (degenerate ones dropped). */
  readonly indices: Uint32Array;
  /** Per primitive: welded index of each of its vertices. */
  readonly maps: readonly Uint32Array[];
  readonly adjacency: Adjacency;
  /**
   * Per vertex: the vertex of the largest connected part whose weights it copies, or −1. Every vertex of
   * a smaller, unconnected part (brow hairs, lashes, teeth, beards) that comes within `followDistance`
   * of the largest part copies the vertex where it comes closest, so the part moves rigidly with the
   * skin there.
   */
  readonly follow: Int32Array;
}

/** Connected components over the edges: a component id per vertex (0 = the largest). */
export function components(vertexCount: number, adj: Adjacency): Int32Array {
  const comp = new Int32Array(vertexCount).fill(-1);
  const sizes: number[] = [];
  const stack: number[] = [];
  for (let s = 0; s < vertexCount; s++) {
    if (comp[s] !== -1) continue;
    const id = sizes.length;
    let size = 0;
    comp[s] = id;
    stack.push(s);
    while (stack.length) {
      const v = stack.pop()!;
      size++;
      for (let k = adj.start[v]!; k < adj.start[v + 1]!; k++) {
        const u = adj.list[k]!;
        if (comp[u] === -1) {
          comp[u] = id;
          stack.push(u);
        }
      }
    }
    sizes.push(size);
  }
  let largest = 0;
  sizes.forEach((n, i) => {
    if (n > sizes[largest]!) largest = i;
  });
  // Renumber so that the largest is 0.
  for (let v = 0; v < vertexCount; v++) comp[v] = comp[v] === largest ? 0 : comp[v]! + 1;
  return comp;
}

/** Vertices welded by position over several primitives: the welded positions and triangles, and per
 * primitive the welded index of each of its vertices. */
export interface WeldedSurface {
  readonly positions: Float64Array;
  /** Triangles over the welded vertices (those that collapse when welded are dropped). */
  readonly indices: Uint32Array;
  /** Per primitive, welded vertex index per primitive vertex. */
  readonly maps: readonly Uint32Array[];
}

/**
 * Welds vertices closer than `tolerance` (m; default 1e-6) over all primitives (positions rounded to a
 * grid of that step). Used by {@link weldPrimitives} and by the normals (src/rig/normals.ts).
 * @throws Error when a primitive has no vertices or an index is out of range
 */
export function weldByPosition(primitives: readonly PrimitiveGeometry[], tolerance = 1e-6): WeldedSurface {
  const keyOf = new Map<string, number>();
  const pos: number[] = [];
  const maps: Uint32Array[] = [];
  const tris: number[] = [];
  primitives.forEach((p, pi) => {
    const n = Math.floor(p.positions.length / 3);
    if (n === 0) throw new Error(`primitive ${pi} has no vertices`);
    const map = new Uint32Array(n);
    for (let v = 0; v < n; v++) {
      const x = p.positions[3 * v]!,
        y = p.positions[3 * v + 1]!,
        z = p.positions[3 * v + 2]!;
      const key = `${Math.round(x / tolerance)},${Math.round(y / tolerance)},${Math.round(z / tolerance)}`;
      let w = keyOf.get(key);
      if (w === undefined) {
        w = pos.length / 3;
        keyOf.set(key, w);
        pos.push(x, y, z);
      }
      map[v] = w;
    }
    maps.push(map);
    const count = p.indices ? p.indices.length : n;
    for (let t = 0; t + 2 < count; t += 3) {
      const a = p.indices ? p.indices[t]! : t,
        b = p.indices ? p.indices[t + 1]! : t + 1,
        c = p.indices ? p.indices[t + 2]! : t + 2;
      if (a >= n || b >= n || c >= n) throw new Error(`primitive ${pi}: index out of range (${n} vertices)`);
      const wa = map[a]!,
        wb = map[b]!,
        wc = map[c]!;
      if (wa !== wb && wb !== wc && wa !== wc) tris.push(wa, wb, wc);
    }
  });
  return { positions: Float64Array.from(pos), indices: Uint32Array.from(tris), maps };
}

/**
 * Welds vertices closer than `tolerance` (m; default 1e-6) over all primitives.
 * @throws Error when a primitive has no vertices or an index is out of range
 */
export function weldPrimitives(
  primitives: readonly PrimitiveGeometry[],
  tolerance = 1e-6,
  followDistance = 0.004,
): WeldedMesh {
  const { positions, indices, maps } = weldByPosition(primitives, tolerance);
  const n = positions.length / 3;
  const adj = adjacency(n, indices);
  const comp = components(n, adj);
  const follow = new Int32Array(n).fill(-1);
  const main: number[] = [];
  for (let v = 0; v < n; v++) if (comp[v] === 0) main.push(v);
  if (main.length < n) {
    // A part that comes within followDistance of the largest part moves rigidly with the vertex of the
    // largest part where it comes closest (a brow hair with the skin at its root, a tooth row with the gum).
    const partMin = new Map<number, { d: number; u: number }>();
    for (let v = 0; v < n; v++) {
      if (comp[v] === 0) continue;
      let best = -1,
        bestD = Infinity;
      for (const u of main) {
        const d =
          (positions[3 * u]! - positions[3 * v]!) ** 2 +
          (positions[3 * u + 1]! - positions[3 * v + 1]!) ** 2 +
          (positions[3 * u + 2]! - positions[3 * v + 2]!) ** 2;
        if (d < bestD) {
          bestD = d;
          best = u;
        }
      }
      const m = partMin.get(comp[v]!);
      if (!m || bestD < m.d) partMin.set(comp[v]!, { d: bestD, u: best });
    }
    const limit = followDistance * followDistance;
    for (let v = 0; v < n; v++) {
      const m = comp[v] !== 0 ? partMin.get(comp[v]!) : undefined;
      if (m && m.d < limit) follow[v] = m.u;
    }
  }
  return { positions, indices, maps, adjacency: adj, follow };
}

/** Index of the welded vertex nearest to `p` (m), skipping vertices that follow another (see {@link WeldedMesh.follow}). */
export function nearestVertex(
  mesh: Pick<WeldedMesh, 'positions'> & Partial<Pick<WeldedMesh, 'follow'>>,
  p: readonly number[],
): number {
  const P = mesh.positions;
  const follow = mesh.follow;
  let best = 0,
    bestD = Infinity;
  for (let v = 0; v < P.length / 3; v++) {
    if (follow && follow[v]! >= 0) continue;
    const d = (P[3 * v]! - p[0]!) ** 2 + (P[3 * v + 1]! - p[1]!) ** 2 + (P[3 * v + 2]! - p[2]!) ** 2;
    if (d < bestD) {
      bestD = d;
      best = v;
    }
  }
  return best;
}

/** Axis-aligned bounds of a position array (m). */
export function bounds(positions: ArrayLike<number>): {
  min: [number, number, number];
  max: [number, number, number];
} {
  const min: [number, number, number] = [Infinity, Infinity, Infinity];
  const max: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i + 2 < positions.length; i += 3)
    for (let k = 0; k < 3; k++) {
      const v = positions[i + k]!;
      if (v < min[k]!) min[k] = v;
      if (v > max[k]!) max[k] = v;
    }
  return { min, max };
}
