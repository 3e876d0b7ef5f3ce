/**
 * The ARKit map's file format, `emoface-arkit-map/1` (schemas/arkit-map.schema.json): its writer
 * `arkitMapJson` beside its reader `parseArkitMap`. The names, the solver and the per-frame product are
 * pure maths in src/engine/ (arkit.ts, arkit-anchors.ts, retarget.ts, arkit-fit.ts), re-exported here
 * for the existing imports. No three.js here.
 */
import { ARKIT_MAP_FORMAT, FEATURES, FIELD_LENGTH, FIT_GAIN, type ArkitFit } from '../engine/index.js';
import type { ArkitMap as ArkitMapFile } from '../generated/schema-types.js';

export {
  ARKIT_IDLE_SHAPES,
  ARKIT_MAP_FORMAT,
  ARKIT_SHAPES,
  applyArkitMap,
  arkitName,
  parseArkitMap,
  type ArkitMap,
} from '../engine/index.js';
export type { ArkitMapFile };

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
