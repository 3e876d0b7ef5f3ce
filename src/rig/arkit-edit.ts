/**
 * The rig editor's ARKit path: the avatar's fitted map, refitted after anchors are corrected. A
 * corrected anchor is one the user moved more than {@link CORRECTED_MM} from where the avatar's shapes
 * put it; it is snapped to the nearest vertex of the ARKit face. The fit itself is the engine's
 * `fitArkitFace` (one implementation with `npm run retarget` and the browser loader). Pure: no DOM.
 */
import type { Document } from '@gltf-transform/core';
import {
  FEATURES,
  fitArkitFace,
  type ArkitFit,
  type FeatureName,
  type LocatedAnchor,
} from '../engine/index.js';
import { arkitMapJson, type ArkitMapFile } from '../render/arkit.js';
import { applyPoint, type Affine } from './affine.js';
import { readArkitFace, type ArkitGltfFace } from './arkit-gltf.js';
import type { Vec3 } from './weights.js';

/** A placed anchor this far (mm) from the located one counts as a correction. */
export const CORRECTED_MM = 0.5;

/** An ARKit avatar in the editor: its face, its fit and the map file. */
export interface EditorArkit {
  readonly face: ArkitGltfFace;
  readonly fit: ArkitFit;
  /** The anchors taken from the user rather than located from the shapes. */
  readonly corrected: readonly FeatureName[];
  readonly json: ArkitMapFile;
}

/** The document's ARKit face, or null when no mesh has ARKit-named morph targets. */
export function arkitFaceOf(doc: Document): ArkitGltfFace | null {
  try {
    return readArkitFace(doc);
  } catch {
    return null;
  }
}

/** The fit's anchors in the editor's working frame (`transform` after the file's own, m). */
export function arkitAnchorPositions(fit: ArkitFit, transform: Affine): Record<FeatureName, Vec3> {
  const out = {} as Record<FeatureName, Vec3>;
  for (const f of FEATURES) {
    const p = fit.anchors[f].position;
    const w = [0, 0, 0];
    applyPoint(transform, p[0], p[1], p[2], w);
    out[f] = [w[0]!, w[1]!, w[2]!];
  }
  return out;
}

/**
 * Fits the avatar: on the anchors located from its shapes, except those of `placed` (working frame,
 * m) that are more than {@link CORRECTED_MM} away from them.
 * @param name the file name, stored as the map's `source.file`
 * @throws ArkitAnchorError naming the shapes an anchor needs, when one cannot be located
 */
export function fitEditorArkit(
  face: ArkitGltfFace,
  name: string,
  transform: Affine,
  placed: Partial<Record<FeatureName, Vec3>> = {},
): EditorArkit {
  const located = fitArkitFace(face);
  const where = arkitAnchorPositions(located, transform);
  const n = face.positions.length / 3;
  const working = new Float64Array(3 * n);
  for (let v = 0; v < n; v++)
    applyPoint(
      transform,
      face.positions[3 * v]!,
      face.positions[3 * v + 1]!,
      face.positions[3 * v + 2]!,
      working,
      3 * v,
    );
  const overrides: Partial<Record<FeatureName, LocatedAnchor>> = {};
  for (const f of FEATURES) {
    const p = placed[f];
    if (!p) continue;
    const w = where[f];
    if (Math.hypot(p[0] - w[0], p[1] - w[1], p[2] - w[2]) * 1000 <= CORRECTED_MM) continue;
    let best = 0,
      bd = Infinity;
    for (let v = 0; v < n; v++) {
      const d =
        (working[3 * v]! - p[0]) ** 2 + (working[3 * v + 1]! - p[1]) ** 2 + (working[3 * v + 2]! - p[2]) ** 2;
      if (d < bd) {
        bd = d;
        best = v;
      }
    }
    const P = face.positions;
    overrides[f] = {
      vertex: best,
      position: [P[3 * best]!, P[3 * best + 1]!, P[3 * best + 2]!],
      from: 'rig editor',
    };
  }
  const corrected = FEATURES.filter((f) => overrides[f]);
  const fit = corrected.length ? fitArkitFace(face, { anchors: overrides }) : located;
  const json = arkitMapJson(fit, { file: name, mesh: face.mesh, vertices: face.vertexCount });
  return { face, fit, corrected, json };
}
