/**
 * The neutral head: hm08 with a macro target applied, converted to metres in the renderer frame
 * (face along +z, +y up, +x the character's left) with the origin midway between the eyeball centres,
 * cut at the neck, and split into the parts the glb carries.
 */
import jpeg from 'jpeg-js';
import { applyTarget, compactFaces, parseObj, parseTarget, type ObjMesh } from './obj.js';
import { sourceText, type SourceFiles } from './source.js';

/** hm08 decimetres → metres. */
const DM_TO_M = 0.1;
/** The skin is clipped by the plane y = NECK_CUT_Y (m, relative to the eyes) and the hole capped. */
export const NECK_CUT_Y = -0.165;
/** How far the teeth are moved back (m) so they do not show between the closed lips. */
export const TEETH_SETBACK = 0.003;
/** hm08 has 13380 body vertices (0…13379); helpers and joint cubes follow. */
const BODY_VERTEX_COUNT = 13380;

/** One macro target applied to the base mesh. */
export interface MacroTarget {
  /** Path inside the wheel, relative to `anny/data/mpfb2/`. */
  readonly file: string;
  /** Weight (1 = the full target). */
  readonly weight: number;
}

/** A triangle mesh part with a map back to hm08 vertex indices. */
export interface Part {
  /** xyz per vertex, metres, renderer frame, head origin. */
  positions: Float64Array;
  /** Triangles. */
  indices: Uint32Array;
  /** hm08 vertex index per vertex, or -1 for generated vertices. */
  source: Int32Array;
  /** hm08 vertex whose CC0 data (weights, masks) a vertex takes: `source`, or the nearest original for generated ones. */
  dataSource: Int32Array;
}

/** Per-skin-vertex data taken from the CC0 rig and masks. */
export interface SkinData {
  /** Weight of the jaw bone and all its descendants in `weights.default.json` (how much moves with the jaw). */
  readonly jawInfluence: Float64Array;
  /** orbicularis03.L/.R weight (upper eyelid bones). */
  readonly upperLid: Float64Array;
  /** orbicularis04.L/.R weight (lower eyelid bones). */
  readonly lowerLid: Float64Array;
  /** mpfb_lips.jpg mask at the vertex's uv, 0…1. */
  readonly lips: Float64Array;
  /** mpfb_inside-mouth.jpg mask at the vertex's uv, 0…1. */
  readonly insideMouth: Float64Array;
}

/** The neutral head before rigging. */
export interface HeadBase {
  readonly skin: Part;
  readonly skinData: SkinData;
  readonly upperTeeth: Part;
  readonly lowerTeeth: Part;
  readonly tongue: Part;
  /** Eyeball centres (m, head frame): character's left (+x) and right. */
  readonly eyeCentres: {
    readonly left: readonly [number, number, number];
    readonly right: readonly [number, number, number];
  };
  /** Sclera radius (m), the median distance of the helper-eye vertices from the eye joint. */
  readonly eyeRadius: number;
  /** Cornea apex distance from the eye centre (m). */
  readonly corneaRadius: number;
  /** Head pivot at the top of the neck (the hm08 `joint-head` cube), head frame, m. */
  readonly neckPivot: readonly [number, number, number];
  /** Where the hm08 origin ended up (m, head frame); the build's provenance records it. */
  readonly hm08OriginOffset: readonly [number, number, number];
}

interface Cc0 {
  readonly obj: ObjMesh;
  readonly groups: Record<string, [number, number][]>;
  readonly weights: Record<string, [number, number][]>;
  readonly rig: Record<string, { parent?: string }>;
  readonly lipsMask: { width: number; height: number; data: Uint8Array };
  readonly mouthMask: { width: number; height: number; data: Uint8Array };
}

let cached: { files: SourceFiles; cc0: Cc0 } | null = null;

function readCc0(files: SourceFiles): Cc0 {
  if (cached?.files === files) return cached.cc0;
  const decodeMask = (path: string) => {
    const img = jpeg.decode(files.get(path)!, { useTArray: true, formatAsRGBA: false });
    return { width: img.width, height: img.height, data: img.data };
  };
  const cc0: Cc0 = {
    obj: parseObj(sourceText(files, '3dobjs/base.obj')),
    groups: JSON.parse(sourceText(files, 'mesh_metadata/basemesh_vertex_groups.json')) as Cc0['groups'],
    weights: (
      JSON.parse(sourceText(files, 'rigs/standard/weights.default.json')) as { weights: Cc0['weights'] }
    ).weights,
    rig: JSON.parse(sourceText(files, 'rigs/standard/rig.default.json')) as Cc0['rig'],
    lipsMask: decodeMask('textures/mpfb_lips.jpg'),
    mouthMask: decodeMask('textures/mpfb_inside-mouth.jpg'),
  };
  cached = { files, cc0 };
  return cc0;
}

function groupVertices(groups: Cc0['groups'], name: string): number[] {
  const ranges = groups[name];
  if (!ranges) throw new Error(`basemesh_vertex_groups.json has no group "${name}"`);
  const out: number[] = [];
  for (const [a, b] of ranges) for (let i = a; i <= b; i++) out.push(i);
  return out;
}

function mean(p: Float64Array, ids: readonly number[]): [number, number, number] {
  const m: [number, number, number] = [0, 0, 0];
  for (const i of ids) for (let d = 0; d < 3; d++) m[d]! += p[3 * i + d]!;
  return [m[0] / ids.length, m[1] / ids.length, m[2] / ids.length];
}

/** Builds a part from the OBJ faces of the given groups that pass `keepFace`, compacting vertices. */
function extractPart(
  obj: ObjMesh,
  p: Float64Array,
  groups: ReadonlySet<string>,
  keepFace: (f: readonly number[]) => boolean,
): Part {
  const { source, indices: tris } = compactFaces(
    obj,
    (i, f) => groups.has(obj.faceGroups[i]!) && keepFace(f),
  );
  const positions = new Float64Array(3 * source.length);
  source.forEach((v, k) => positions.set(p.subarray(3 * v, 3 * v + 3), 3 * k));
  return {
    positions,
    indices: Uint32Array.from(tris),
    source: Int32Array.from(source),
    dataSource: Int32Array.from(source),
  };
}

/**
 * Clips the faces of `groups` by the half-space y > cutY (new vertices where edges cross the plane)
 * and closes the opening with a flat cap facing down (own vertices, so its normals stay flat).
 */
function extractClipped(obj: ObjMesh, p: Float64Array, groups: ReadonlySet<string>, cutY: number): Part {
  const remap = new Map<string, number>();
  const pos: number[] = [];
  const source: number[] = [];
  const dataSource: number[] = [];
  const tris: number[] = [];
  const capEdges: [number, number][] = [];
  const y = (v: number) => p[3 * v + 1]!;
  const original = (v: number) => {
    const key = `v${v}`;
    let k = remap.get(key);
    if (k === undefined) {
      k = source.length;
      remap.set(key, k);
      pos.push(p[3 * v]!, p[3 * v + 1]!, p[3 * v + 2]!);
      source.push(v);
      dataSource.push(v);
    }
    return k;
  };
  const crossing = (a: number, b: number) => {
    const key = a < b ? `e${a}_${b}` : `e${b}_${a}`;
    let k = remap.get(key);
    if (k === undefined) {
      const t = (cutY - y(a)) / (y(b) - y(a));
      k = source.length;
      remap.set(key, k);
      for (let d = 0; d < 3; d++) pos.push(p[3 * a + d]! + t * (p[3 * b + d]! - p[3 * a + d]!));
      source.push(-1);
      dataSource.push(y(a) > cutY ? a : b);
    }
    return k;
  };
  obj.faces.forEach((f, i) => {
    if (!groups.has(obj.faceGroups[i]!)) return;
    const inside = f.map((v) => y(v) > cutY);
    if (!inside.some(Boolean)) return;
    const poly: number[] = [];
    const onPlane: number[] = [];
    f.forEach((a, j) => {
      const b = f[(j + 1) % f.length]!;
      if (inside[j]) poly.push(original(a));
      if (inside[j] !== inside[(j + 1) % f.length]) {
        const c = crossing(a, b);
        poly.push(c);
        onPlane.push(c);
      }
    });
    for (let t = 1; t + 1 < poly.length; t++) tris.push(poly[0]!, poly[t]!, poly[t + 1]!);
    if (onPlane.length === 2) capEdges.push([onPlane[0]!, onPlane[1]!]);
  });
  // Cap: a fan from the centroid of the cut outline, on its own copies of the outline vertices.
  if (capEdges.length > 0) {
    const outline = [...new Set(capEdges.flat())].sort((a, b) => a - b);
    const copy = new Map<number, number>();
    const c = [0, 0, 0];
    for (const v of outline) {
      copy.set(v, source.length);
      for (let d = 0; d < 3; d++) {
        pos.push(pos[3 * v + d]!);
        c[d]! += pos[3 * v + d]! / outline.length;
      }
      source.push(-1);
      dataSource.push(dataSource[v]!);
    }
    const centre = source.length;
    pos.push(c[0]!, c[1]!, c[2]!);
    source.push(-1);
    dataSource.push(dataSource[outline[0]!]!);
    for (const [a, b] of capEdges) {
      const ca = copy.get(a)!,
        cb = copy.get(b)!;
      // Face down (−y): (a − c) × (b − c) must have a negative y.
      const ax = pos[3 * ca]! - c[0]!,
        az = pos[3 * ca + 2]! - c[2]!,
        bx = pos[3 * cb]! - c[0]!,
        bz = pos[3 * cb + 2]! - c[2]!;
      const ny = az * bx - ax * bz;
      if (ny < 0) tris.push(ca, cb, centre);
      else tris.push(cb, ca, centre);
    }
  }
  return {
    positions: Float64Array.from(pos),
    indices: Uint32Array.from(tris),
    source: Int32Array.from(source),
    dataSource: Int32Array.from(dataSource),
  };
}

function sampleMask(mask: Cc0['lipsMask'], u: number, v: number): number {
  const x = Math.min(mask.width - 1, Math.max(0, Math.round(u * (mask.width - 1))));
  const y = Math.min(mask.height - 1, Math.max(0, Math.round((1 - v) * (mask.height - 1))));
  const channels = mask.data.length / (mask.width * mask.height);
  return mask.data[(y * mask.width + x) * channels]! / 255;
}

/** Builds the neutral head for one set of macro targets. */
export function buildHeadBase(files: SourceFiles, targets: readonly MacroTarget[]): HeadBase {
  const cc0 = readCc0(files);
  const { obj } = cc0;
  const p = Float64Array.from(obj.positions);
  for (const t of targets) applyTarget(p, parseTarget(sourceText(files, t.file)), t.weight);
  for (let i = 0; i < p.length; i++) p[i]! *= DM_TO_M;

  const left = mean(p, groupVertices(cc0.groups, 'joint-l-eye'));
  const right = mean(p, groupVertices(cc0.groups, 'joint-r-eye'));
  const headJoint = mean(p, groupVertices(cc0.groups, 'joint-head'));
  const origin: [number, number, number] = [
    (left[0] + right[0]) / 2,
    (left[1] + right[1]) / 2,
    (left[2] + right[2]) / 2,
  ];
  for (let i = 0; i < p.length; i++) p[i]! -= origin[i % 3]!;
  const rel = (q: readonly number[]): [number, number, number] => [
    q[0]! - origin[0],
    q[1]! - origin[1],
    q[2]! - origin[2],
  ];
  const neckPivot = rel(headJoint);

  const eyeL = rel(left);
  const helper = groupVertices(cc0.groups, 'helper-l-eye').map((i) =>
    Math.hypot(p[3 * i]! - eyeL[0], p[3 * i + 1]! - eyeL[1], p[3 * i + 2]! - eyeL[2]),
  );
  helper.sort((a, b) => a - b);
  const eyeRadius = helper[Math.floor(helper.length / 2)]!;
  const corneaRadius = helper[helper.length - 1]!;

  const skin = extractClipped(obj, p, new Set(['body']), NECK_CUT_Y);
  const all = () => true;
  const upperTeeth = extractPart(obj, p, new Set(['helper-upper-teeth']), all);
  const lowerTeeth = extractPart(obj, p, new Set(['helper-lower-teeth']), all);
  // The hm08 teeth touch the inside of the closed lips and show through as a white line; set them back.
  for (const t of [upperTeeth, lowerTeeth])
    for (let i = 2; i < t.positions.length; i += 3) t.positions[i]! -= TEETH_SETBACK;
  const tongue = extractPart(obj, p, new Set(['helper-tongue']), all);

  // Per-vertex CC0 data for the skin.
  const jawBones = new Set<string>(['jaw']);
  for (let grew = true; grew;) {
    grew = false;
    for (const [bone, def] of Object.entries(cc0.rig)) {
      if (!jawBones.has(bone) && def.parent !== undefined && jawBones.has(def.parent)) {
        jawBones.add(bone);
        grew = true;
      }
    }
  }
  const perSource = (bones: readonly string[]) => {
    const out = new Float64Array(BODY_VERTEX_COUNT);
    for (const b of bones) for (const [v, w] of cc0.weights[b] ?? []) if (v < BODY_VERTEX_COUNT) out[v]! += w;
    return out;
  };
  const jawAll = perSource([...jawBones].sort());
  const upAll = perSource(['orbicularis03.L', 'orbicularis03.R']);
  const loAll = perSource(['orbicularis04.L', 'orbicularis04.R']);
  const uvOf = new Float64Array(2 * BODY_VERTEX_COUNT).fill(-1);
  obj.faces.forEach((f, i) => {
    const fu = obj.faceUvs[i]!;
    f.forEach((v, k) => {
      const t = fu[k]!;
      if (v < BODY_VERTEX_COUNT && t >= 0 && uvOf[2 * v]! < 0) {
        uvOf[2 * v] = obj.uvs[2 * t]!;
        uvOf[2 * v + 1] = obj.uvs[2 * t + 1]!;
      }
    });
  });
  const n = skin.source.length;
  const skinData: SkinData = {
    jawInfluence: new Float64Array(n),
    upperLid: new Float64Array(n),
    lowerLid: new Float64Array(n),
    lips: new Float64Array(n),
    insideMouth: new Float64Array(n),
  };
  for (let k = 0; k < n; k++) {
    const v = skin.dataSource[k]!;
    skinData.jawInfluence[k] = Math.min(1, jawAll[v]!);
    skinData.upperLid[k] = upAll[v]!;
    skinData.lowerLid[k] = loAll[v]!;
    skinData.lips[k] = sampleMask(cc0.lipsMask, uvOf[2 * v]!, uvOf[2 * v + 1]!);
    skinData.insideMouth[k] = sampleMask(cc0.mouthMask, uvOf[2 * v]!, uvOf[2 * v + 1]!);
  }
  return {
    skin,
    skinData,
    upperTeeth,
    lowerTeeth,
    tongue,
    eyeCentres: { left: eyeL, right: rel(right) },
    eyeRadius,
    corneaRadius,
    neckPivot,
    hm08OriginOffset: [-origin[0], -origin[1], -origin[2]],
  };
}
