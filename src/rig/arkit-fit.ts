/**
 * One call from an ARKit avatar's face to its fitted map: locate the anchors, take the avatar's deltas
 * there, solve the map on the six basic expressions and report all ten; and the map's JSON file
 * (`emoface-arkit-map/1`, schemas/arkit-map.schema.json), which `npm run retarget` writes and the renderer reads
 * (src/render/arkit.ts `parseArkitMap`). Pure: no three.js, no DOM.
 */
import {
  BASIC_EXPRESSIONS,
  EXPRESSION_IDS,
  FEATURES,
  FIELD_LENGTH,
  defaultExpressions,
  type FeatureName,
} from '../engine/index.js';
import type { ArkitMap as ArkitMapFile } from '../generated/schema-types.js';
import { ARKIT_IDLE_SHAPES, ARKIT_MAP_FORMAT } from '../render/arkit.js';
import { anchorDeltas, locateArkitAnchors, type ArkitFace, type LocatedAnchor } from './arkit-anchors.js';
import { FIT_GAIN, solveRetarget, type Retarget } from './retarget.js';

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
 * Fits the map of one avatar face.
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

const r6 = (x: number) => Number(x.toFixed(6));

/**
 * The map file: format, the shapes and matrix rows (weight per metre of each Table 1 component,
 * 6 decimals), the anchors used and the fit report.
 * @param source what was fitted (file name, mesh name, vertex count), stored as is
 */
export function arkitMapJson(fit: ArkitFit, source: Readonly<Record<string, string | number>>): ArkitMapFile {
  const { retarget } = fit;
  const n = retarget.map.shapes.length;
  return {
    format: ARKIT_MAP_FORMAT,
    source,
    gain: FIT_GAIN,
    frame: 'rows: ARKit shapes; columns: 18 features × [z, x, y] (Table 1 frame), weight per metre',
    anchors: Object.fromEntries(
      FEATURES.map((f) => {
        const a = fit.anchors[f];
        return [f, { vertex: a.vertex, position: a.position.map(r6), from: a.from }];
      }),
    ),
    rank: retarget.rank,
    stillShapes: [...retarget.stillShapes],
    unreachable: [...retarget.unreachable],
    shapes: [...retarget.map.shapes],
    matrix: Array.from({ length: n }, (_, k) =>
      Array.from({ length: FIELD_LENGTH }, (_, j) => r6(retarget.map.matrix[k * FIELD_LENGTH + j]!)),
    ),
    fits: retarget.fits.map((f) => ({ ...f, saturated: [...f.saturated] })),
  };
}
