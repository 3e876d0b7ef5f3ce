/**
 * A feature's per-vertex linear response beyond weight × axis: couplings that let a unit move of the
 * anchor along one renderer axis also move the skin around it along another (or the same) axis, with a
 * per-vertex field. The basis target `<Feature>.<axis>` is then weight × axis + Σ couplings from that
 * axis, in effect a 3×3 matrix per vertex. Each field is 0 at the anchor vertex, so the anchor's own
 * response stays exactly the weight there (1: the Table 1 displacement). Linear in the feature field:
 * any blend, intensity or mood works, and nothing knows the expressions' names. Pure: no three.js, no DOM.
 */
import { cleanWeight, smoothstep } from './falloff.js';
import { surfaceDistance, type Adjacency } from './geometry.js';

/** Renderer axes: 0 x (character's left), 1 y (up), 2 z (front). */
export type Axis = 0 | 1 | 2;

/** Per unit anchor move along `from`, each vertex v moves `coefficient × field[v]` along `to`. */
export interface Coupling {
  readonly from: Axis;
  readonly to: Axis;
  readonly coefficient: number;
  /** One value per skin vertex, 0 at the anchor vertex. */
  readonly field: Float32Array;
}

/**
 * Adds the couplings from `axis` to a basis target (xyz per vertex, m per m of anchor move), in place.
 * @param target the weight × axis displacement field of one basis target
 */
export function addCouplings(target: Float32Array, couplings: readonly Coupling[], axis: Axis): void {
  for (const c of couplings) {
    if (c.from !== axis) continue;
    const f = c.field;
    for (let v = 0; v < f.length; v++) if (f[v]) target[3 * v + c.to]! += c.coefficient * f[v]!;
  }
}

/** Inputs of {@link broadField}. */
export interface BroadField {
  readonly positions: Float64Array;
  readonly adjacency: Adjacency;
  /** The anchor vertex (the walk's seed). */
  readonly anchor: number;
  /** The feature's own weights: the field is × (1 − weight), so it is 0 at the anchor. */
  readonly weights: Float32Array;
  /** Vertices the walk may use. */
  readonly allowed: (v: number) => boolean;
  /** Radius of the walk (m); falloff (1 − (d/R)²)². */
  readonly radius: number;
  /** A per-vertex factor in [0, 1] (vertical fades, lid fade); default 1. */
  readonly mask?: (v: number) => number;
}

/**
 * A broad, smooth coupling field around an anchor: (1 − (d/R)²)² along the surface, × (1 − the feature's
 * own weight) (0 at the anchor vertex), × `mask`, cleaned (falloff.ts `cleanWeight`).
 */
export function broadField(input: BroadField): Float32Array {
  const { positions, adjacency, anchor, weights, allowed, radius, mask } = input;
  const d = surfaceDistance(positions, adjacency, [anchor], allowed, radius);
  return Float32Array.from(d, (dist, v) => {
    if (!(dist < radius) || v === anchor) return 0;
    const t = dist / radius;
    const w = (1 - t * t) ** 2 * (1 - weights[v]!) * (mask ? mask(v) : 1);
    return cleanWeight(w);
  });
}

/** 1 up to `inner` (m) from a level, 0 from `outer` on (smoothstep between), on distance |y − level|. */
export function bandFade(y: number, level: number, inner: number, outer: number): number {
  return 1 - smoothstep(inner, outer, Math.abs(y - level));
}
