/**
 * Reading an ARKit avatar's face out of a loaded three.js scene, for solving its map in the browser:
 * the mesh with the most ARKit morph targets (ties: the most vertices), its neutral positions and ARKit
 * deltas in world space (metres), as `npm run retarget` reads them from the glTF document
 * (src/rig/arkit-gltf.ts). A glTF mesh of several primitives is several three.js meshes here; the
 * largest of them is the face.
 */
import { Mesh, Object3D, Vector3, type BufferAttribute, type InterleavedBufferAttribute } from 'three';
import { arkitName, type ArkitFace } from '../engine/index.js';

/** The face found in a scene. */
export interface SceneArkitFace extends ArkitFace {
  /** The three.js mesh the face was read from (its name is the map's `source.mesh`). */
  readonly mesh: Mesh;
  readonly vertexCount: number;
}

const _v = new Vector3();

function arkitCount(m: Mesh): number {
  return Object.keys(m.morphTargetDictionary ?? {}).filter((n) => arkitName(n)).length;
}

/** Finds and reads the face, or returns undefined when no mesh has ARKit-named morph targets. */
export function sceneArkitFace(scene: Object3D): SceneArkitFace | undefined {
  scene.updateMatrixWorld(true);
  let best: Mesh | undefined;
  let bestCount = 0;
  scene.traverse((o) => {
    const m = o as Mesh;
    if (!m.isMesh || !m.morphTargetDictionary) return;
    const count = arkitCount(m);
    const verts = m.geometry.getAttribute('position')?.count ?? 0;
    const bv = best?.geometry.getAttribute('position')?.count ?? 0;
    if (count > 0 && (count > bestCount || (count === bestCount && verts > bv))) {
      best = m;
      bestCount = count;
    }
  });
  if (!best) return undefined;
  const mesh: Mesh = best;
  const geo = mesh.geometry;
  const pos = geo.getAttribute('position') as BufferAttribute | InterleavedBufferAttribute;
  const n = pos.count;
  const world = mesh.matrixWorld;
  const positions = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) {
    _v.fromBufferAttribute(pos, i).applyMatrix4(world);
    positions[3 * i] = _v.x;
    positions[3 * i + 1] = _v.y;
    positions[3 * i + 2] = _v.z;
  }
  // Deltas: the linear part of the world matrix only (a delta is a difference of points).
  const e = world.elements; // column-major
  const targets = geo.morphAttributes.position ?? [];
  const relative = geo.morphTargetsRelative;
  const byIndex = new Map<number, string>();
  for (const [name, i] of Object.entries(mesh.morphTargetDictionary!)) {
    const a = arkitName(name);
    if (a && !byIndex.has(i)) byIndex.set(i, a);
  }
  const shapes = new Map<string, Float64Array>();
  targets.forEach((t, k) => {
    const a = byIndex.get(k);
    if (!a || shapes.has(a)) return;
    const d = new Float64Array(3 * n);
    for (let i = 0; i < n; i++) {
      _v.fromBufferAttribute(t, i);
      if (!relative) {
        const bx = pos.getX(i),
          by = pos.getY(i),
          bz = pos.getZ(i);
        _v.set(_v.x - bx, _v.y - by, _v.z - bz);
      }
      d[3 * i] = e[0]! * _v.x + e[4]! * _v.y + e[8]! * _v.z;
      d[3 * i + 1] = e[1]! * _v.x + e[5]! * _v.y + e[9]! * _v.z;
      d[3 * i + 2] = e[2]! * _v.x + e[6]! * _v.y + e[10]! * _v.z;
    }
    shapes.set(a, d);
  });
  return { positions, shapes, mesh, vertexCount: n };
}
