/**
 * The state of one head being rigged: the welded surface, the anchors and regions, and the weights per
 * primitive (computed, or kept from the file for a head that was already rigged and whose region was
 * not edited). Pure: no three.js, no DOM.
 */
import { FEATURES, type FeatureName } from '../engine/index.js';
import { bounds, weldPrimitives, type WeldedMesh } from './mesh.js';
import { DEFAULT_REGIONS, isLid, type RegionSettings } from './params.js';
import { blinkAngles, blinkDeltas, type Eyeball, type LidAngles } from './blink.js';
import { estimateEyes } from './targets.js';
import type { HeadSource, RigOutput } from './gltf.js';
import { computeWeights, toPrimitive, type AnchorPositions, type RegionMap, type Vec3 } from './weights.js';

/** Eye pivots and radius used for the blink and the exported `EyeLeft`/`EyeRight` nodes. */
export interface EyePivots {
  readonly left: Vec3;
  readonly right: Vec3;
  readonly radius: number;
  /** Where they came from. */
  readonly from: 'file' | 'eye meshes' | 'lid anchors';
}

const centreOf = (arrays: readonly Float32Array[]): Vec3 | null => {
  if (arrays.length === 0) return null;
  const all = new Float32Array(arrays.reduce((n, a) => n + a.length, 0));
  let o = 0;
  for (const a of arrays) {
    all.set(a, o);
    o += a.length;
  }
  const { min, max } = bounds(all);
  return [(min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2];
};

/**
 * The eyeball centres of a head read for rigging: the file's eye pivots, else the centres of its eye
 * meshes; null with neither.
 */
export function sourceEyes(source: Pick<HeadSource, 'pivots' | 'eyes'>): { left: Vec3; right: Vec3 } | null {
  const p = source.pivots;
  if (p) return { left: p.eyeLeft, right: p.eyeRight };
  const l = centreOf(source.eyes.left.map((s) => s.positions)),
    r = centreOf(source.eyes.right.map((s) => s.positions));
  return l && r ? { left: l, right: r } : null;
}

/** A head being rigged. */
export class HeadRigging {
  readonly mesh: WeldedMesh;
  anchors: AnchorPositions;
  regions: Record<FeatureName, RegionSettings>;
  /** Features whose weights are the file's (not yet edited). */
  readonly fromFile = new Set<FeatureName>();
  /** Welded weights per feature (for the heat map; file weights are spread onto the welded vertices). */
  readonly welded: Record<FeatureName, Float32Array>;
  /** Per primitive, per feature (Table 1 order) weights. */
  readonly perPrimitive: Float32Array[][];

  constructor(
    readonly source: HeadSource,
    anchors: AnchorPositions,
    regions: RegionMap = DEFAULT_REGIONS,
    options: { keepFileWeights?: boolean } = {},
  ) {
    this.mesh = weldPrimitives(source.primitives);
    this.anchors = { ...anchors };
    this.regions = { ...regions };
    this.welded = {} as Record<FeatureName, Float32Array>;
    this.perPrimitive = source.primitives.map(() => FEATURES.map(() => new Float32Array(0)));
    const keep = (options.keepFileWeights ?? true) && source.primitives.every((p) => p.fileWeights);
    if (keep) {
      FEATURES.forEach((f, i) => {
        const w = new Float32Array(this.mesh.positions.length / 3);
        source.primitives.forEach((p, pi) => {
          const fw = p.fileWeights![i]!;
          this.perPrimitive[pi]![i] = fw;
          const map = this.mesh.maps[pi]!;
          for (let v = 0; v < map.length; v++) w[map[v]!] = Math.max(w[map[v]!]!, fw[v]!);
        });
        this.welded[f] = w;
        this.fromFile.add(f);
      });
    } else this.recompute(FEATURES);
  }

  /** Recomputes the given features' weights from the anchors and regions (they stop being the file's). */
  recompute(features: readonly FeatureName[]): void {
    // Lid edits change the fading of every avoidLids region computed here, so recompute those too.
    const touched = new Set(features);
    if (features.some(isLid))
      for (const f of FEATURES) if (this.regions[f].avoidLids && !this.fromFile.has(f)) touched.add(f);
    const list = [...touched];
    const w = computeWeights({ mesh: this.mesh, anchors: this.anchors, regions: this.regions }, list);
    for (const f of list) {
      this.welded[f] = w[f]!;
      this.fromFile.delete(f);
      const i = FEATURES.indexOf(f);
      this.source.primitives.forEach((_, pi) => {
        this.perPrimitive[pi]![i] = toPrimitive(w[f]!, this.mesh.maps[pi]!);
      });
    }
  }

  /** Eye pivots: the file's, else the centres of the eye meshes, else estimated from the lid anchors. */
  eyes(): EyePivots {
    const est = estimateEyes(this.anchors);
    const found = sourceEyes(this.source);
    if (found) return { ...found, radius: est.radius, from: this.source.pivots ? 'file' : 'eye meshes' };
    return { left: est.left, right: est.right, radius: est.radius, from: 'lid anchors' };
  }

  /**
   * Blink angles per eye (blink.ts `blinkAngles`, the bundled heads' maths), for lid weights ÷ peak, so the
   * lid weight at each anchor is 1.
   */
  lidAngles(): { left: LidAngles; right: LidAngles } {
    const e = this.eyes();
    const a = this.anchors;
    return {
      left: blinkAngles(a.LidUpperLeft, a.LidLowerLeft, e.left),
      right: blinkAngles(a.LidUpperRight, a.LidLowerRight, e.right),
    };
  }

  /** Blink deltas per primitive: the file's while all four lids are the file's, else computed. */
  blink(): { left: Float32Array; right: Float32Array }[] {
    const lidsFromFile = FEATURES.filter(isLid).every((f) => this.fromFile.has(f));
    const e = this.eyes();
    const ang = this.lidAngles();
    const iu = { left: FEATURES.indexOf('LidUpperLeft'), right: FEATURES.indexOf('LidUpperRight') };
    const il = { left: FEATURES.indexOf('LidLowerLeft'), right: FEATURES.indexOf('LidLowerRight') };
    // The editor has one eye radius: the eyeball's and the cornea's (as the glb's `eyeRadius`).
    const eye = (centre: Vec3): Eyeball => ({ centre, radius: e.radius, corneaRadius: e.radius });
    return this.source.primitives.map((sp, pi) => {
      if (lidsFromFile && sp.fileBlink) return sp.fileBlink;
      // The blink closes the margins fully whatever the lid peak: weights ÷ peak, clamped to 1.
      const w = (i: number, f: FeatureName) => {
        const peak = this.regions[f].peak || 1;
        return Float32Array.from(this.perPrimitive[pi]![i]!, (x) => Math.min(1, x / peak));
      };
      return {
        left: blinkDeltas(
          sp.positions,
          w(iu.left, 'LidUpperLeft'),
          w(il.left, 'LidLowerLeft'),
          eye(e.left),
          ang.left,
        ),
        right: blinkDeltas(
          sp.positions,
          w(iu.right, 'LidUpperRight'),
          w(il.right, 'LidLowerRight'),
          eye(e.right),
          ang.right,
        ),
      };
    });
  }

  /** Neck pivot: the file's, else 3.9 cm below and 8.3 cm behind the eye midpoint (bundled male), scaled. */
  neck(): Vec3 {
    if (this.source.pivots) return this.source.pivots.neck;
    const e = this.eyes();
    const s = (e.left[0] - e.right[0]) / 0.058625;
    return [
      (e.left[0] + e.right[0]) / 2,
      (e.left[1] + e.right[1]) / 2 - 0.03887 * s,
      (e.left[2] + e.right[2]) / 2 - 0.083435 * s,
    ];
  }

  /** Everything {@link writeRiggedHead} needs. */
  output(): RigOutput {
    const e = this.eyes();
    return {
      weights: this.perPrimitive,
      basis: this.source.primitives.map((sp) =>
        FEATURES.map((f, i) =>
          this.fromFile.has(f) && sp.fileBasis ? sp.fileBasis.slice(3 * i, 3 * i + 3) : null,
        ),
      ),
      blink: this.blink(),
      pivots: { neck: this.neck(), eyeLeft: e.left, eyeRight: e.right },
      eyeRadius: e.radius,
    };
  }
}
