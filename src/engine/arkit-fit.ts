/**
 * One call from an ARKit avatar's face to its fitted map: locate the anchors, take the avatar's deltas
 * there, solve the map on the six basic expressions and report all ten. The one implementation behind
 * `npm run retarget`, the rig editor and the browser loader (src/render/arkit-solve.ts, which solves at
 * load when a file embeds no map). The map's JSON file is written by `arkitMapJson` (src/render/arkit.ts).
 * Pure: no three.js, no DOM.
 */
import { ARKIT_IDLE_SHAPES } from './arkit.js';
import { anchorDeltas, locateArkitAnchors, type ArkitFace, type LocatedAnchor } from './arkit-anchors.js';
import { BASIC_EXPRESSIONS, EXPRESSION_IDS, defaultExpressions } from './expressions.js';
import type { FeatureName } from './features.js';
import { solveRetarget, type Retarget } from './retarget.js';

/** A fitted avatar. */
export interface ArkitFit {
  readonly anchors: Readonly<Record<FeatureName, LocatedAnchor>>;
  readonly retarget: Retarget;
  /** The deltas at the anchors (54 × shapes), for re-evaluating after an anchor is moved. */
  readonly deltas: Float64Array;
}

/** Options of {@link fitArkitFace}. */
export interface ArkitFitOptions {
  /** Anchors to use instead of the located ones (the rig editor's corrections), by feature. */
  readonly anchors?: Partial<Record<FeatureName, LocatedAnchor>>;
}

/**
 * Fits the map of one avatar face (about 15–90 ms for the CC0 fixture's 4,399 vertices; `npm run bench`).
 * @throws ArkitAnchorError when an anchor cannot be located (names the shapes it needs)
 */
export function fitArkitFace(face: ArkitFace, options: ArkitFitOptions = {}): ArkitFit {
  const anchors = { ...locateArkitAnchors(face), ...options.anchors } as Record<FeatureName, LocatedAnchor>;
  const shapes = [...face.shapes.keys()].filter((s) => !ARKIT_IDLE_SHAPES.includes(s));
  const deltas = anchorDeltas(face, anchors, shapes);
  const retarget = solveRetarget(
    shapes,
    deltas,
    BASIC_EXPRESSIONS.map((id) => ({ id, field: defaultExpressions.field(id) })),
    { report: EXPRESSION_IDS.map((id) => ({ id, field: defaultExpressions.field(id) })) },
  );
  return { anchors, retarget, deltas };
}
