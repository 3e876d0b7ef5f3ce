/**
 * Reading an ARKit avatar's face out of a glTF document (glTF Transform): the mesh with the most ARKit
 * morph targets (ties: the most vertices), its neutral positions and ARKit deltas in world space
 * (metres). Used by `npm run retarget` and the rig editor. Pure: no three.js, no DOM.
 */
import type { Document, Node as GltfNode } from '@gltf-transform/core';
import { arkitName } from '../render/arkit.js';
import { applyPoint, fromMat4 } from './affine.js';
import type { ArkitFace } from './arkit-anchors.js';

/** The face found in a document. */
export interface ArkitGltfFace extends ArkitFace {
  /** Name of the mesh the face was read from. */
  readonly mesh: string;
  readonly vertexCount: number;
}

/**
 * Finds and reads the face.
 * @throws Error naming what is missing when no mesh has ARKit-named morph targets
 */
export function readArkitFace(doc: Document): ArkitGltfFace {
  let best: { node: GltfNode; count: number; verts: number } | null = null;
  for (const node of doc.getRoot().listNodes()) {
    const mesh = node.getMesh();
    if (!mesh) continue;
    const names = ((mesh.getExtras() as { targetNames?: unknown }).targetNames ?? []) as unknown[];
    const count = names.filter((n) => typeof n === 'string' && arkitName(n)).length;
    const verts = mesh
      .listPrimitives()
      .reduce((s, p) => s + (p.getAttribute('POSITION')?.getCount() ?? 0), 0);
    if (count > 0 && (!best || count > best.count || (count === best.count && verts > best.verts)))
      best = { node, count, verts };
  }
  if (!best)
    throw new Error(
      'no mesh has ARKit-named morph targets (jawOpen, mouthSmileLeft, … in mesh.extras.targetNames): rig it in the rig editor',
    );
  const { node, verts } = best;
  const mesh = node.getMesh()!;
  const names = (mesh.getExtras() as { targetNames: string[] }).targetNames;
  const m = fromMat4(node.getWorldMatrix());
  const positions = new Float64Array(3 * verts);
  const shapes = new Map<string, Float64Array>();
  const el: number[] = [];
  let offset = 0;
  for (const prim of mesh.listPrimitives()) {
    const pos = prim.getAttribute('POSITION');
    if (!pos) continue;
    const n = pos.getCount();
    for (let i = 0; i < n; i++) {
      const [x, y, z] = pos.getElement(i, el) as [number, number, number];
      applyPoint(m, x, y, z, positions, 3 * (offset + i));
    }
    prim.listTargets().forEach((t, k) => {
      const a = arkitName(names[k] ?? '');
      const acc = t.getAttribute('POSITION');
      if (!a || !acc) return;
      let d = shapes.get(a);
      if (!d) shapes.set(a, (d = new Float64Array(3 * verts)));
      for (let i = 0; i < n; i++) {
        const [x, y, z] = acc.getElement(i, el) as [number, number, number];
        // Linear part only: a delta is a difference of points.
        const o = 3 * (offset + i);
        d[o] = m[0]! * x + m[1]! * y + m[2]! * z;
        d[o + 1] = m[4]! * x + m[5]! * y + m[6]! * z;
        d[o + 2] = m[8]! * x + m[9]! * y + m[10]! * z;
      }
    });
    offset += n;
  }
  return { positions, shapes, mesh: mesh.getName(), vertexCount: verts };
}

/**
 * Stores a map in the document (`extras.emoface.arkitMap` of the scene's first node), where the
 * viewer, the study, the render command and `<emoface-head>` find it (`npm run retarget --embed`, the
 * rig editor's download).
 */
export function embedArkitMap(doc: Document, map: unknown): void {
  const root = doc.getRoot().getDefaultScene()?.listChildren()[0] ?? doc.getRoot().listNodes()[0];
  if (!root) throw new Error('the document has no node to hold the map');
  const extras = root.getExtras() as { emoface?: Record<string, unknown> };
  root.setExtras({ ...extras, emoface: { ...extras.emoface, arkitMap: map } });
}
