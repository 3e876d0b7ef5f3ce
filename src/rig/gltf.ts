/**
 * Reading a glTF head into the editor's terms and writing the rigged head, with @gltf-transform/core
 * Documents (the caller does the I/O: WebIO in the browser, NodeIO in tests). No three.js, no DOM.
 *
 * Which primitives are rigged: every triangle primitive of the default scene, except meshes on nodes
 * whose name contains "eye" (case-insensitive; they become the eyeballs: `EyeLeft` for x > 0, `EyeRight`
 * otherwise). A head that is already rigged (a `Face` node with the 54 basis targets) keeps its
 * per-vertex weights and blink targets as read from the file until a region is edited.
 */
import { Document, Mesh, type Node, type Primitive } from '@gltf-transform/core';
import { FEATURES } from '../engine/index.js';
import { BASIS_TARGETS, BLINK_TARGETS, REQUIRED_TARGETS } from '../render/names.js';
import {
  applyDirection,
  applyPoint,
  compose,
  fromMat4,
  IDENTITY,
  translation,
  type Affine,
} from './affine.js';
import { compactNormals, weldedNormals, type NormalDeltaKind } from './normals.js';
import { engineOperatingFields } from './secant.js';
import { primitiveTargets } from './targets.js';
import type { Vec3 } from './weights.js';

/** One rigged primitive as read. */
export interface SourcePrimitive {
  readonly primitive: Primitive;
  readonly node: Node;
  /** Positions in the working frame (the node's world transform, then the editor's correction), m. */
  readonly positions: Float32Array;
  readonly indices: Uint32Array | null;
  /** RGBA base colour factor of its material (linear; for the preview). */
  readonly color: readonly [number, number, number, number];
  /** COLOR_0 as linear RGB per vertex, or null (for the preview). */
  readonly vertexColors: Float32Array | null;
  /** Basis weights read from the file (18 arrays), or null when the file has no basis targets. */
  readonly fileWeights: Float32Array[] | null;
  /**
   * The file's 54 basis targets (xyz per vertex, m per m; Table 1 order, x y z per feature), or null:
   * kept as they are for features whose region is not edited, so a response beyond weight × axis (the
   * bundled heads' lip-corner couplings, src/rig/response.ts) survives a re-export.
   */
  readonly fileBasis: Float32Array[] | null;
  /** Blink.Left / Blink.Right deltas read from the file, or null. */
  readonly fileBlink: { readonly left: Float32Array; readonly right: Float32Array } | null;
}

/** A head read for rigging. */
export interface HeadSource {
  readonly doc: Document;
  readonly primitives: readonly SourcePrimitive[];
  /** Eyeball primitives, by side, in the working frame. */
  readonly eyes: { readonly left: SourcePrimitive[]; readonly right: SourcePrimitive[] };
  /** `Head` node pivots from the file (working frame), when present. */
  readonly pivots: { readonly neck: Vec3; readonly eyeLeft: Vec3; readonly eyeRight: Vec3 } | null;
  /** The correction applied after the node transforms. */
  readonly transform: Affine;
}

const isEyeNode = (n: Node) => /eye/i.test(n.getName());

function meshNodes(doc: Document): Node[] {
  const root = doc.getRoot();
  const scene = root.getDefaultScene() ?? root.listScenes()[0];
  const out: Node[] = [];
  const walk = (n: Node) => {
    if (n.getMesh()) out.push(n);
    n.listChildren().forEach(walk);
  };
  scene?.listChildren().forEach(walk);
  return out;
}

function eyeAncestor(n: Node): boolean {
  for (let p: Node | null = n; p; p = p.getParentNode()) if (isEyeNode(p)) return true;
  return false;
}

/**
 * Reads a head document. `transform` (default identity) is applied after each node's world matrix.
 * @throws Error when the scene has no triangle mesh
 */
export function readHead(doc: Document, transform: Affine = IDENTITY): HeadSource {
  const primitives: SourcePrimitive[] = [];
  const eyes = { left: [] as SourcePrimitive[], right: [] as SourcePrimitive[] };
  for (const node of meshNodes(doc)) {
    const mesh = node.getMesh() as Mesh;
    const m = compose(transform, fromMat4(node.getWorldMatrix()));
    const names = (mesh.getExtras() as { targetNames?: string[] }).targetNames ?? [];
    for (const prim of mesh.listPrimitives()) {
      if (prim.getMode() !== 4) continue; // TRIANGLES only
      const pos = prim.getAttribute('POSITION');
      if (!pos) continue;
      const n = pos.getCount();
      const positions = new Float32Array(3 * n);
      const e = [0, 0, 0];
      for (let v = 0; v < n; v++) {
        pos.getElement(v, e);
        applyPoint(m, e[0]!, e[1]!, e[2]!, positions, 3 * v);
      }
      const idx = prim.getIndices();
      const indices = idx ? Uint32Array.from(idx.getArray() as ArrayLike<number>) : null;
      const f = prim.getMaterial()?.getBaseColorFactor() ?? [0.8, 0.8, 0.8, 1];
      const col = prim.getAttribute('COLOR_0');
      let vertexColors: Float32Array | null = null;
      if (col) {
        vertexColors = new Float32Array(3 * n);
        const c = [0, 0, 0, 1];
        for (let v = 0; v < n; v++) {
          col.getElement(v, c);
          vertexColors.set([c[0]!, c[1]!, c[2]!], 3 * v);
        }
      }
      const targets = prim.listTargets();
      const target = (name: string) => {
        const i = names.indexOf(name);
        return i >= 0 ? (targets[i]?.getAttribute('POSITION') ?? null) : null;
      };
      let fileWeights: Float32Array[] | null = null;
      if (FEATURES.every((feat) => target(`${feat}.x`))) {
        fileWeights = FEATURES.map((feat) => {
          const t = target(`${feat}.x`)!;
          return Float32Array.from({ length: n }, (_, v) => t.getElement(v, e)[0]!);
        });
      }
      let fileBasis: Float32Array[] | null = null;
      if (fileWeights && BASIS_TARGETS.every((name) => target(name))) {
        fileBasis = BASIS_TARGETS.map((name) => {
          const t = target(name)!;
          const out = new Float32Array(3 * n);
          for (let v = 0; v < n; v++) out.set(t.getElement(v, e).slice(0, 3), 3 * v);
          return out;
        });
      }
      let fileBlink: SourcePrimitive['fileBlink'] = null;
      const bl = target(BLINK_TARGETS.left),
        br = target(BLINK_TARGETS.right);
      if (bl && br) {
        const read = (t: typeof bl) => {
          const out = new Float32Array(3 * n);
          for (let v = 0; v < n; v++) {
            t.getElement(v, e);
            applyDirectionRaw(m, e, out, 3 * v);
          }
          return out;
        };
        fileBlink = { left: read(bl), right: read(br) };
      }
      const sp: SourcePrimitive = {
        primitive: prim,
        node,
        positions,
        indices,
        color: [f[0]!, f[1]!, f[2]!, f[3]!],
        vertexColors,
        fileWeights,
        fileBasis,
        fileBlink,
      };
      if (eyeAncestor(node)) {
        let cx = 0;
        for (let v = 0; v < n; v++) cx += positions[3 * v]!;
        (cx / n > 0 ? eyes.left : eyes.right).push(sp);
      } else primitives.push(sp);
    }
  }
  if (primitives.length === 0)
    throw new Error('the file has no triangle mesh to rig (outside nodes named "eye")');
  let pivots: HeadSource['pivots'] = null;
  const headNode = doc
    .getRoot()
    .listNodes()
    .find((n) => n.getName() === 'Head');
  const p = (headNode?.getExtras() as { emoface?: { pivots?: Record<string, number[]> } } | undefined)
    ?.emoface?.pivots;
  if (headNode && p?.neck && p.eyeLeft && p.eyeRight) {
    const m = compose(transform, fromMat4(headNode.getWorldMatrix()));
    const tp = (q: number[]): Vec3 => {
      const o = [0, 0, 0];
      applyPoint(m, q[0]!, q[1]!, q[2]!, o);
      return [o[0]!, o[1]!, o[2]!];
    };
    pivots = { neck: tp(p.neck), eyeLeft: tp(p.eyeLeft), eyeRight: tp(p.eyeRight) };
  }
  return { doc, primitives, eyes, pivots, transform };
}

/** Linear part of `m` applied to a delta, without normalising. */
function applyDirectionRaw(m: Affine, e: number[], out: Float32Array, o: number): void {
  out[o] = m[0]! * e[0]! + m[1]! * e[1]! + m[2]! * e[2]!;
  out[o + 1] = m[4]! * e[0]! + m[5]! * e[1]! + m[6]! * e[2]!;
  out[o + 2] = m[8]! * e[0]! + m[9]! * e[1]! + m[10]! * e[2]!;
}

/** What {@link writeRiggedHead} needs besides the source. */
export interface RigOutput {
  /** Per rigged primitive (same order as `source.primitives`): 18 weight arrays. */
  readonly weights: readonly (readonly Float32Array[])[];
  /**
   * Per rigged primitive, per feature: the file's three basis targets (x, y, z) to write as they are, or
   * null to write weight × axis (a feature whose region was computed). Absent = all weight × axis.
   */
  readonly basis?: readonly (readonly (readonly Float32Array[] | null)[])[];
  /** Per rigged primitive: the blink deltas (working frame, m). */
  readonly blink: readonly { readonly left: Float32Array; readonly right: Float32Array }[];
  /** Pivots in the working frame (m). */
  readonly pivots: { readonly neck: Vec3; readonly eyeLeft: Vec3; readonly eyeRight: Vec3 };
  readonly eyeRadius: number;
}

/**
 * Rewrites `source.doc` in place as a rigged emoface head: scene → `Head` (extras.emoface: units, frame,
 * pivots, eyeRadius) → `Face` (every rigged primitive, positions and normals baked into the head frame —
 * normals computed over the welded surface where the file has none — and 66 sparse float targets named
 * in mesh.extras.targetNames, each with POSITION and NORMAL deltas: first order per metre for the basis
 * targets, exact at weight 1 for the expressions and blinks, src/rig/normals.ts), `EyeLeft`, `EyeRight`
 * (eyeball meshes re-centred on the eye pivots, or empty nodes). The head frame is the working frame moved so that the
 * origin is midway between the eye pivots. Skins, animations and other scenes are removed.
 * @returns the affine from the working frame to the head frame
 */
export function writeRiggedHead(source: HeadSource, rig: RigOutput): Affine {
  const doc = source.doc;
  const root = doc.getRoot();
  const o = rig.pivots;
  const mid: Vec3 = [
    (o.eyeLeft[0] + o.eyeRight[0]) / 2,
    (o.eyeLeft[1] + o.eyeRight[1]) / 2,
    (o.eyeLeft[2] + o.eyeRight[2]) / 2,
  ];
  const toHead = translation(-mid[0], -mid[1], -mid[2]);
  const rel = (p: Vec3): number[] => [p[0] - mid[0], p[1] - mid[1], p[2] - mid[2]];
  const buffer = root.listBuffers()[0] ?? doc.createBuffer();

  const bake = (sp: SourcePrimitive, offset: Vec3) => {
    const prim = sp.primitive;
    const n = sp.positions.length / 3;
    const m = compose(source.transform, fromMat4(sp.node.getWorldMatrix()));
    const pos = new Float32Array(3 * n);
    for (let v = 0; v < n; v++)
      for (let k = 0; k < 3; k++) pos[3 * v + k] = sp.positions[3 * v + k]! - mid[k]! - offset[k]!;
    prim.setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(pos).setBuffer(buffer));
    const nor = prim.getAttribute('NORMAL');
    if (nor) {
      const out = new Float32Array(3 * n);
      const e = [0, 0, 0];
      for (let v = 0; v < n; v++) {
        nor.getElement(v, e);
        applyDirection(m, e[0]!, e[1]!, e[2]!, out, 3 * v);
      }
      prim.setAttribute('NORMAL', doc.createAccessor().setType('VEC3').setArray(out).setBuffer(buffer));
    }
    for (const t of prim.listTargets()) {
      prim.removeTarget(t);
      t.dispose();
    }
    for (const parent of prim.listParents()) if (parent instanceof Mesh) parent.removePrimitive(prim);
    for (const name of ['TANGENT', 'JOINTS_0', 'WEIGHTS_0', 'JOINTS_1', 'WEIGHTS_1'])
      prim.setAttribute(name, null);
    return prim;
  };

  // A head from the heads build keeps its generated skin textures and uvs (src/render/skin.ts).
  const skin = (
    root
      .listNodes()
      .find((n) => n.getName() === 'Head')
      ?.getExtras() as { emoface?: { skin?: unknown } } | undefined
  )?.emoface?.skin;
  const faceMesh = doc.createMesh('Face');
  const deltas = source.primitives.map((_sp, i) =>
    primitiveTargets(rig.weights[i]!, rig.blink[i]!, rig.basis?.[i]),
  );
  // NORMAL deltas over the welded rigged surface (src/rig/normals.ts): no seam where primitives meet;
  // the basis targets' fitted over the engine's operating range (src/rig/secant.ts), as `npm run heads`.
  const kinds: NormalDeltaKind[] = REQUIRED_TARGETS.map((_n, k) =>
    k < BASIS_TARGETS.length ? 'secant' : 'exact',
  );
  const normals = weldedNormals(
    source.primitives.map((sp) => ({ positions: sp.positions, indices: sp.indices })),
    deltas,
    kinds,
    undefined,
    engineOperatingFields(),
  );
  const sparse = (a: Float32Array) =>
    doc.createAccessor().setType('VEC3').setArray(a).setSparse(true).setBuffer(buffer);
  source.primitives.forEach((sp, i) => {
    const prim = bake(sp, [0, 0, 0]);
    if (!prim.getAttribute('NORMAL'))
      prim.setAttribute(
        'NORMAL',
        doc.createAccessor().setType('VEC3').setArray(normals[i]!.normals).setBuffer(buffer),
      );
    deltas[i]!.forEach((d, k) => {
      const t = doc.createPrimitiveTarget(REQUIRED_TARGETS[k]!);
      t.setAttribute('POSITION', sparse(d));
      t.setAttribute('NORMAL', sparse(compactNormals(normals[i]!.deltas[k]!)));
      prim.addTarget(t);
    });
    faceMesh.addPrimitive(prim);
  });
  faceMesh.setExtras({ targetNames: [...REQUIRED_TARGETS] });
  faceMesh.setWeights(new Array(REQUIRED_TARGETS.length).fill(0));

  const eyeNode = (name: 'EyeLeft' | 'EyeRight', prims: readonly SourcePrimitive[], centre: Vec3) => {
    const node = doc.createNode(name).setTranslation(rel(centre) as [number, number, number]);
    if (prims.length > 0) {
      const mesh = doc.createMesh(`${name}Mesh`);
      for (const sp of prims) mesh.addPrimitive(bake(sp, rel(centre) as unknown as Vec3));
      node.setMesh(mesh);
    }
    return node;
  };
  const head = doc
    .createNode('Head')
    .setExtras({
      emoface: {
        units: 'm',
        frame:
          'renderer: head looking along +z, +y up, +x the character\u2019s left; origin midway between the eye pivots',
        pivots: { neck: rel(o.neck), eyeLeft: rel(o.eyeLeft), eyeRight: rel(o.eyeRight) },
        eyeRadius: rig.eyeRadius,
        rig: 'emoface rig editor',
        ...(skin === undefined ? {} : { skin }),
      },
    })
    .addChild(doc.createNode('Face').setMesh(faceMesh))
    .addChild(eyeNode('EyeLeft', source.eyes.left, o.eyeLeft))
    .addChild(eyeNode('EyeRight', source.eyes.right, o.eyeRight));

  // Drop everything else: old nodes, meshes, skins, animations, scenes.
  for (const a of root.listAnimations()) a.dispose();
  for (const s of root.listSkins()) s.dispose();
  const keep = new Set<Node>([head, ...head.listChildren()]);
  for (const n of root.listNodes()) if (!keep.has(n)) n.dispose();
  for (const m of root.listMeshes()) if (m.listPrimitives().length === 0) m.dispose();
  for (const s of root.listScenes()) s.dispose();
  root.setDefaultScene(doc.createScene('HeadScene').addChild(head));
  for (const a of root.listAccessors()) if (a.listParents().length <= 1) a.dispose(); // only the root holds it
  return compose(toHead, IDENTITY);
}
