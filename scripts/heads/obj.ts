/** Minimal readers for the MakeHuman formats we use: Wavefront OBJ (hm08) and `.target` files. */

/** A polygon mesh as read from an OBJ: positions and faces tagged with their group. */
export interface ObjMesh {
  /** xyz per vertex, in the file's units (hm08: decimetres). */
  readonly positions: Float64Array;
  /** Faces (triangles or quads) as vertex indices, 0-based. */
  readonly faces: readonly (readonly number[])[];
  /** The `g` group of each face. */
  readonly faceGroups: readonly string[];
  /** uv per texture vertex (`vt`), OBJ convention (v up). */
  readonly uvs: Float64Array;
  /** Texture-vertex indices of each face, parallel to {@link faces}; -1 where absent. */
  readonly faceUvs: readonly (readonly number[])[];
}

/** Parses the vertices and faces of an OBJ file; texture and normal indices are ignored. */
export function parseObj(text: string): ObjMesh {
  const pos: number[] = [];
  const faces: number[][] = [];
  const faceGroups: string[] = [];
  const uvs: number[] = [];
  const faceUvs: number[][] = [];
  let group = '';
  for (const line of text.split('\n')) {
    if (line.startsWith('v ')) {
      const p = line.trim().split(/\s+/);
      pos.push(Number(p[1]), Number(p[2]), Number(p[3]));
    } else if (line.startsWith('vt ')) {
      const p = line.trim().split(/\s+/);
      uvs.push(Number(p[1]), Number(p[2]));
    } else if (line.startsWith('g ')) {
      group = line.slice(2).trim();
    } else if (line.startsWith('f ')) {
      const corners = line.slice(2).trim().split(/\s+/);
      faces.push(corners.map((c) => Number.parseInt(c, 10) - 1));
      faceUvs.push(
        corners.map((c) => (c.includes('/') ? Number.parseInt(c.split('/')[1] ?? '0', 10) - 1 : -1)),
      );
      faceGroups.push(group);
    }
  }
  return { positions: Float64Array.from(pos), faces, faceGroups, uvs: Float64Array.from(uvs), faceUvs };
}

/**
 * The faces of `obj` that `keep` accepts (by face index and its OBJ vertex ids), triangulated as fans,
 * with their vertices compacted in first-use order: `source[k]` is the OBJ vertex of local vertex `k`.
 */
export function compactFaces(
  obj: ObjMesh,
  keep: (face: number, verts: readonly number[]) => boolean,
): { source: number[]; indices: number[] } {
  const remap = new Map<number, number>();
  const source: number[] = [];
  const indices: number[] = [];
  obj.faces.forEach((f, i) => {
    if (!keep(i, f)) return;
    const local = f.map((v) => {
      let k = remap.get(v);
      if (k === undefined) {
        k = source.length;
        remap.set(v, k);
        source.push(v);
      }
      return k;
    });
    for (let t = 1; t + 1 < local.length; t++) indices.push(local[0]!, local[t]!, local[t + 1]!);
  });
  return { source, indices };
}

/** Sparse vertex offsets of a MakeHuman target: `index dx dy dz` per line. */
export interface Target {
  readonly indices: Uint32Array;
  readonly offsets: Float64Array;
}

/** Parses a MakeHuman `.target` file (already gunzipped). Lines starting with `#` are comments. */
export function parseTarget(text: string): Target {
  const idx: number[] = [];
  const off: number[] = [];
  for (const line of text.split('\n')) {
    const t = line.trim();
    if (t === '' || t.startsWith('#')) continue;
    const p = t.split(/\s+/);
    if (p.length !== 4) throw new Error(`bad target line "${t}": expected "index dx dy dz"`);
    idx.push(Number(p[0]));
    off.push(Number(p[1]), Number(p[2]), Number(p[3]));
  }
  return { indices: Uint32Array.from(idx), offsets: Float64Array.from(off) };
}

/** Adds `weight` × target to `positions` in place. */
export function applyTarget(positions: Float64Array, target: Target, weight: number): void {
  for (let k = 0; k < target.indices.length; k++) {
    const v = target.indices[k]!;
    for (let d = 0; d < 3; d++) positions[3 * v + d]! += weight * target.offsets[3 * k + d]!;
  }
}
