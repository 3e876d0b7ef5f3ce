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

/**
 * {@link compactFaces} with texture coordinates, as exporters write them: a vertex whose faces give it
 * different `vt`s (a uv seam) is split. The first `compactFaces(obj, keep).source.length` vertices are
 * exactly those of {@link compactFaces} (same order, each with the uv of its first use); the seam copies
 * follow them, so `source` names an OBJ vertex more than once.
 * @returns `uvs`: two per vertex, glTF convention (v down: 1 − OBJ v)
 */
export function compactFacesUv(
  obj: ObjMesh,
  keep: (face: number, verts: readonly number[]) => boolean,
): { source: number[]; indices: number[]; uvs: Float32Array; welded: number } {
  const base = compactFaces(obj, keep);
  const local = new Map<number, number>();
  base.source.forEach((v, k) => local.set(v, k));
  const source = [...base.source];
  const uvOf: number[] = new Array<number>(source.length).fill(-1);
  const copies = new Map<string, number>();
  const indices: number[] = [];
  const sameUv = (a: number, b: number) =>
    a === b || (obj.uvs[2 * a] === obj.uvs[2 * b] && obj.uvs[2 * a + 1] === obj.uvs[2 * b + 1]);
  obj.faces.forEach((f, i) => {
    if (!keep(i, f)) return;
    const corners = f.map((v, c) => {
      const k = local.get(v)!;
      const vt = obj.faceUvs[i]![c]!;
      if (vt < 0) throw new Error(`OBJ face ${i} has no texture coordinate at corner ${c}`);
      if (uvOf[k] === -1) uvOf[k] = vt;
      if (sameUv(uvOf[k]!, vt)) return k;
      const key = `${v}/${vt}`;
      let copy = copies.get(key);
      if (copy === undefined) {
        copy = source.length;
        copies.set(key, copy);
        source.push(v);
        uvOf.push(vt);
      }
      return copy;
    });
    for (let t = 1; t + 1 < corners.length; t++) indices.push(corners[0]!, corners[t]!, corners[t + 1]!);
  });
  const uvs = new Float32Array(2 * source.length);
  uvOf.forEach((vt, k) => {
    uvs[2 * k] = obj.uvs[2 * vt]!;
    uvs[2 * k + 1] = 1 - obj.uvs[2 * vt + 1]!;
  });
  return { source, indices, uvs, welded: base.source.length };
}
