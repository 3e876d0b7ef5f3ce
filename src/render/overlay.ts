/**
 * An overlay that shows the 18 feature anchors and their current displacement vectors on a head,
 * for the viewer (and the rig editor). Vectors are drawn exaggerated so millimetre moves are visible.
 */
import {
  BufferAttribute,
  BufferGeometry,
  Group,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshBasicMaterial,
  SphereGeometry,
} from 'three';
import type { FeatureField } from '../engine/index.js';
import type { HeadRig } from './head.js';

/** An anchor overlay attached to a head. */
export interface AnchorOverlay {
  readonly group: Group;
  /** Updates the vectors from a field (Table 1 frame [z, x, y], metres). No allocation. */
  update(field: FeatureField | ArrayLike<number>): void;
  /** Shows or hides the overlay. */
  setVisible(visible: boolean): void;
  /** Removes it from the head and frees its GPU resources. */
  dispose(): void;
}

/**
 * Creates the overlay as a child of `head.root`.
 * @param anchors anchor positions in the head frame (metres, renderer frame), in FEATURES order
 * @param exaggeration factor applied to the vectors for display. Default 5.
 */
export function createAnchorOverlay(
  head: HeadRig,
  anchors: readonly (readonly [number, number, number])[],
  exaggeration = 5,
): AnchorOverlay {
  if (anchors.length !== 18)
    throw new Error(`createAnchorOverlay: expected 18 anchors, got ${anchors.length}`);
  const group = new Group();
  group.name = 'AnchorOverlay';
  group.position.set(-head.pivots.neck.x, -head.pivots.neck.y, -head.pivots.neck.z);
  const dotGeometry = new SphereGeometry(0.0015, 8, 6);
  const dotMaterial = new MeshBasicMaterial({ color: 0x00e5ff, depthTest: false });
  for (const [x, y, z] of anchors) {
    const dot = new Mesh(dotGeometry, dotMaterial);
    dot.position.set(x, y, z);
    dot.renderOrder = 10;
    group.add(dot);
  }
  const positions = new Float32Array(18 * 2 * 3);
  const geometry = new BufferGeometry();
  const attr = new BufferAttribute(positions, 3);
  geometry.setAttribute('position', attr);
  const lines = new LineSegments(geometry, new LineBasicMaterial({ color: 0xffea00, depthTest: false }));
  lines.renderOrder = 11;
  lines.frustumCulled = false;
  group.add(lines);
  head.root.add(group);

  const overlay: AnchorOverlay = {
    group,
    update(field) {
      for (let f = 0; f < 18; f++) {
        const a = anchors[f]!;
        const z = field[3 * f] ?? 0,
          x = field[3 * f + 1] ?? 0,
          y = field[3 * f + 2] ?? 0;
        const o = 6 * f;
        positions[o] = a[0];
        positions[o + 1] = a[1];
        positions[o + 2] = a[2];
        positions[o + 3] = a[0] + exaggeration * x;
        positions[o + 4] = a[1] - exaggeration * y;
        positions[o + 5] = a[2] + exaggeration * z;
      }
      attr.needsUpdate = true;
    },
    setVisible(visible) {
      group.visible = visible;
    },
    dispose() {
      head.root.remove(group);
      dotGeometry.dispose();
      dotMaterial.dispose();
      geometry.dispose();
      (lines.material as LineBasicMaterial).dispose();
    },
  };
  overlay.update(new Float64Array(54));
  return overlay;
}
