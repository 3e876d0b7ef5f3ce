/**
 * The rig's parameters, for the bundled heads' build and the rig editor alike: the one region parameter
 * type, the bundled heads' regions, the editor's defaults, how left and right pair up, the order the
 * editor asks for the anchors. Pure data; no three.js, no DOM.
 */
import { FEATURES, TABLE1, TABLE1_PROTOTYPES, type FeatureName } from '../engine/index.js';

/** Which side of a split line a region may reach (the mouth line; for the lids, the eye line). */
export type RegionSide = 'upper' | 'lower' | 'both';

/**
 * How a region's weights are made: `geodesic` from the parameters below (falloff.ts); the bundled heads
 * take the jaw and the lids from the CC0 skin weights of the jaw hierarchy (`jaw-bones`) and of the
 * orbicularis bones (`lid-bones`), where only `peak` applies.
 */
export type RegionKind = 'geodesic' | 'jaw-bones' | 'lid-bones';

/**
 * One region's parameters (the one type for the bundled heads and the editor). Weight at surface
 * distance d from the anchor (metres, along mesh edges): `peak` for d ≤ falloff·R, then
 * peak·(1 − t²)² with t = (d − falloff·R) / (R − falloff·R), 0 past R; × the lid fade (`avoidLids`) ×
 * the midline fade (`midlineFade`). With `falloff` 0 this is the bundled heads' peak·(1 − (d/R)²)².
 */
export interface RegionSettings {
  /** How the weights are made; absent = `geodesic` (the editor computes only geodesic regions). */
  readonly kind?: RegionKind;
  /** Region radius R along the surface (m). */
  readonly radius: number;
  /** Weight at the anchor, (0, 1]. */
  readonly peak: number;
  /** Plateau fraction of the radius with full weight, [0, 0.95]. 0 = the smooth bundled falloff. */
  readonly falloff: number;
  /** Which side of the split line the surface walk may use. */
  readonly side: RegionSide;
  /** Fade to 0 over the eyelid regions (not for the lids themselves). */
  readonly avoidLids: boolean;
  /**
   * Fade the weight to 0 at the midline, smoothly over this distance from it (m), so left and right
   * regions do not push the midline skin across each other (inner brows in anger). Absent = no fade.
   */
  readonly midlineFade?: number;
  /**
   * Centre the midline fade on the midline (½ there, 0 from `midlineFade`/2 past it), so the region and
   * its mirror partner share the midline skin and sum to 1 across it (falloff.ts `midlineFactor`).
   * Absent = false: 0 at the midline.
   */
  readonly midlineShare?: boolean;
  /**
   * Rounds of Laplacian smoothing of the weights with the anchor pinned (src/rig/smooth.ts, step
   * {@link SMOOTH_STEP}), so the skin between a strongly moved anchor and the region's edge stretches
   * evenly instead of folding where the falloff or a fade is steep. Absent = none.
   */
  readonly smoothRounds?: number;
  /**
   * Ramp the weight linearly from the anchor to the lids (× d_lid / (d_anchor + d_lid) where smaller than
   * the falloff; d_lid the surface distance to the skin the lid fade zeroes), so a region that moves far
   * towards the lids (the cheeks in joy) compresses the skin between them evenly. Absent = false.
   */
  readonly lidRamp?: boolean;
  /** The share of the lid weight the lid fade uses, (0, 1] (the cheeks yield less to the lower lid). Absent = 1. */
  readonly lidFadeScale?: number;
  /**
   * Reach further outward, away from the midline: the falloff sees d ÷ (1 + k · smoothstep(0, 1, cos θ)),
   * θ the angle between the anchor-to-vertex line and the feature's outward x axis, so the region reaches
   * R·(1 + k) straight outward and R towards the midline, up and down (weights.ts `lateralDistance`; the
   * bundled lip corners' rise, scripts/heads/rig.ts `LIP_COUPLING.riseStretch`). Absent = 0.
   */
  readonly lateralStretch?: number;
  /**
   * The column ramp (src/rig/cheek.ts): the weight is capped so that, on every vertical line, the skin
   * between the anchor and the lower-lid margin of its eye is compressed evenly when the anchor rises and
   * the lower lid rises `lidShare` times as much (the cheeks: Table 1 joy's 1.7 / 11 mm); it replaces the
   * lid fade and `lidRamp`. In [0, 1). Absent = no column ramp.
   */
  readonly lidShare?: number;
  /**
   * Design moves of the anchor (vertical, m, + up) the region is fitted to take without a triangle of the
   * skin turning over (src/rig/cheek.ts `fitRegion`; a region with `lidShare` with its lower lid rising
   * too): where a triangle would keep less than 5 % of its area, its weights are moved the least that
   * keeps it. The bundled cheeks and lids: Table 1's largest moves up and down at gain 2.4. Absent = none.
   */
  readonly fitMoves?: number[];
  /**
   * Fitted to Table 1's columns at {@link FIT_GAIN} that move the feature, with the other regions moving
   * too (src/rig/cheek.ts `fitTogether`): in each such column the anchor moves its Table 1 vector and every
   * other feature's region its own; where a triangle would keep less than 5 % of its area, this region's
   * weights are moved the least that keeps it. After all other regions. The bundled nostrils. Absent = false.
   */
  readonly fitTogether?: boolean;
}

/** Step towards the neighbours' mean per smoothing round ({@link RegionSettings.smoothRounds}). */
export const SMOOTH_STEP = 0.5;

/** A geodesic region of the bundled heads (by default falloff 0: peak·(1 − (d/R)²)²). */
const bundled = (
  radius: number,
  peak: number,
  side: RegionSide,
  midlineFade?: number,
  falloff = 0,
): RegionSettings => ({
  kind: 'geodesic',
  radius,
  peak,
  falloff,
  side,
  avoidLids: true,
  ...(midlineFade !== undefined ? { midlineFade } : {}),
});

/**
 * The jaw and lids' geodesic stand-ins, for heads without the CC0 bone weights (the editor): jaw 9 cm,
 * flat to 60 %, lower face; lids 2 cm, flat to 50 %, on their side of the eye line. Their `peak` is the
 * bundled one (1); the editor's defaults lower the lids' to 0.65 ({@link DEFAULT_REGIONS}).
 */
const jaw: RegionSettings = {
  kind: 'jaw-bones',
  radius: 0.09,
  peak: 1,
  falloff: 0.6,
  side: 'lower',
  avoidLids: false,
};
const lid = (side: 'upper' | 'lower'): RegionSettings => ({
  kind: 'lid-bones',
  radius: 0.02,
  peak: 1,
  falloff: 0.5,
  side,
  avoidLids: false,
});

/**
 * Smoothing of the bundled regions ({@link RegionSettings.smoothRounds}; rounds count mesh edges, hm08's
 * ≈ 2–4 mm on the face): 60 for the jaw, lips and outer brows; 10 for the cheeks (below) and the upper
 * lids; 60 for the inner brows. None for the lip corners (their anchor is the region's sharpest point;
 * smoothing pinches the skin around it), the nostrils (their plateau carries the upper lip up with the
 * nose) and the lower lids (smoothed, they fold less but sadness reads less well to the machine
 * observer). See docs/heads.md.
 */
const smoothed = (r: RegionSettings, smoothRounds: number, lidFadeScale?: number): RegionSettings => ({
  ...r,
  smoothRounds,
  ...(lidFadeScale !== undefined ? { lidFadeScale } : {}),
});

/**
 * The inner brows: 3 cm, peak 1 (the anchor moves exactly its Table 1 vector), sharing the midline with
 * their mirror partner over 24 mm (`midlineShare`: ½ each on the midline, so both brows lowered carry
 * the glabella down with them and both drawn in cancel there), smoothed 60 rounds. At high gains Table 1
 * carries the two anchors past each other (angry, disgusted: 31 mm inwards from 16 mm off the midline at
 * 2.4); the small radius and the smoothing keep the skin that crosses to a tight knot between the brows
 * (src/rig/folds.ts `glabellaZone` counts that forced fold apart). See docs/heads.md.
 */
const innerBrow: RegionSettings = { ...bundled(0.03, 1, 'upper', 0.024), midlineShare: true };

/** The highest intensity gain the regions are fitted for (the paper's stimuli go up to 2.4). */
export const FIT_GAIN = 2.4;

/** A feature's vertical Table 1 moves at {@link FIT_GAIN} (m, + up): the largest up and the largest down. */
export function table1Moves(feature: FeatureName): number[] {
  // Table 1's y is +down.
  const ups = TABLE1_PROTOTYPES.map((p) => -TABLE1[p][feature][2] * FIT_GAIN);
  const up = Math.max(0, ...ups),
    down = Math.min(0, ...ups);
  return [up, down].filter((m) => m !== 0);
}

/**
 * The lower lid's rise per unit of the cheek's in the Table 1 column that raises the cheek most (joy:
 * 1.7 / 11 mm), the cheeks' `lidShare`.
 */
export function cheekLidShare(): number {
  let best = 0,
    share = 0;
  for (const p of TABLE1_PROTOTYPES) {
    const up = -TABLE1[p].CheekLeft[2];
    if (up > best) {
      best = up;
      share = -TABLE1[p].LidLowerLeft[2] / up;
    }
  }
  return share;
}

/**
 * The cheeks: 45 mm, peak 1, smoothed 10 rounds; instead of the lid fade, the column ramp (`lidShare`,
 * src/rig/cheek.ts): on every vertical line the skin between the anchor and the lower-lid margin is
 * squeezed evenly when the cheek rises with the lid as in joy; then fitted (`fitMoves`) so that Table 1's
 * largest cheek moves at 2.4 (26.4 mm up with the lid, 9.6 mm down) turn no triangle over.
 */
const cheek = (side: 'Left' | 'Right'): RegionSettings => ({
  ...bundled(0.045, 1, 'upper'),
  smoothRounds: 10,
  lidShare: cheekLidShare(),
  fitMoves: table1Moves(`Cheek${side}`),
});

/**
 * The lids, fitted (`fitMoves`) so that Table 1's largest lid moves at 2.4 (lower: 6 mm up, 4.8 mm down;
 * upper: 7.2 mm up, 4.8 mm down) turn no triangle over: the rim behind the margin moves with it.
 */
const fittedLid = (r: RegionSettings, feature: FeatureName): RegionSettings => ({
  ...r,
  fitMoves: table1Moves(feature),
});

/** The region parameters of the bundled heads (the same "vertex weights" for every morphology). */
export const BUNDLED_REGIONS: Readonly<Record<FeatureName, RegionSettings>> = Object.freeze({
  Jaw: smoothed(jaw, 60),
  Nostrils: {
    ...bundled(0.05, 1, 'upper', undefined, 0.4),
    fitMoves: table1Moves('Nostrils'),
    fitTogether: true,
  },
  LipLowerLeft: smoothed(bundled(0.02, 1, 'lower'), 60),
  LipLowerRight: smoothed(bundled(0.02, 1, 'lower'), 60),
  LipUpperLeft: smoothed(bundled(0.02, 1, 'upper'), 60),
  LipUpperRight: smoothed(bundled(0.02, 1, 'upper'), 60),
  LipCornerLeft: bundled(0.042, 1, 'both'),
  LipCornerRight: bundled(0.042, 1, 'both'),
  CheekLeft: cheek('Left'),
  CheekRight: cheek('Right'),
  LidLowerLeft: fittedLid(lid('lower'), 'LidLowerLeft'),
  LidLowerRight: fittedLid(lid('lower'), 'LidLowerRight'),
  LidUpperLeft: fittedLid(smoothed(lid('upper'), 10), 'LidUpperLeft'),
  LidUpperRight: fittedLid(smoothed(lid('upper'), 10), 'LidUpperRight'),
  BrowInnerLeft: smoothed(innerBrow, 60),
  BrowInnerRight: smoothed(innerBrow, 60),
  BrowOuterLeft: smoothed(bundled(0.045, 1, 'upper'), 60),
  BrowOuterRight: smoothed(bundled(0.045, 1, 'upper'), 60),
});

/** The mirror partner of each feature (midline features map to themselves). */
export function mirrorFeature(f: FeatureName): FeatureName {
  if (f.endsWith('Left')) return f.replace(/Left$/, 'Right') as FeatureName;
  if (f.endsWith('Right')) return f.replace(/Right$/, 'Left') as FeatureName;
  return f;
}

/** True for the four eyelid features. */
export const isLid = (f: FeatureName): boolean => f.startsWith('Lid');

/**
 * The order the editor asks for the anchors: the character's left side of each pair first (the right is
 * mirrored), midline features once: 10 clicks place all 18. Without mirroring, each right feature follows
 * its left one ({@link guidedOrder}).
 */
export const GUIDED_ORDER: readonly FeatureName[] = Object.freeze([
  'Nostrils',
  'Jaw',
  'LipCornerLeft',
  'LipUpperLeft',
  'LipLowerLeft',
  'CheekLeft',
  'LidUpperLeft',
  'LidLowerLeft',
  'BrowInnerLeft',
  'BrowOuterLeft',
] satisfies FeatureName[]);

/** The guided order with or without mirroring (without: 18 clicks, each right feature after its left). */
export function guidedOrder(mirror: boolean): readonly FeatureName[] {
  return mirror
    ? GUIDED_ORDER
    : GUIDED_ORDER.flatMap((f) => (mirrorFeature(f) === f ? [f] : [f, mirrorFeature(f)]));
}

/** Where each anchor goes, in words (shown next to the diagram). */
export const ANCHOR_HINTS: Readonly<Record<FeatureName, string>> = {
  Jaw: 'chin: the most forward point of the chin, on the midline',
  Nostrils: 'subnasale: where the nose meets the upper lip, on the midline',
  LipLowerLeft: 'lower lip, half way from the middle to the corner, on the red of the lip',
  LipLowerRight: 'lower lip, half way from the middle to the corner',
  LipUpperLeft: 'upper lip, half way from the middle to the corner, on the red of the lip',
  LipUpperRight: 'upper lip, half way from the middle to the corner',
  LipCornerLeft: 'mouth corner (the character’s left, your right in the front view)',
  LipCornerRight: 'mouth corner (the character’s right)',
  CheekLeft: 'cheek: about 3 cm below the eye centre',
  CheekRight: 'cheek: about 3 cm below the eye centre',
  LidLowerLeft: 'lower lid margin, below the pupil',
  LidLowerRight: 'lower lid margin, below the pupil',
  LidUpperLeft: 'upper lid margin, above the pupil',
  LidUpperRight: 'upper lid margin, above the pupil',
  BrowInnerLeft: 'inner end of the eyebrow',
  BrowInnerRight: 'inner end of the eyebrow',
  BrowOuterLeft: 'outer end of the eyebrow',
  BrowOuterRight: 'outer end of the eyebrow',
};

/** A region as the editor computes it: geodesic, without `kind`. */
export function asGeodesic(r: RegionSettings): RegionSettings & { readonly kind?: 'geodesic' } {
  return {
    radius: r.radius,
    peak: r.peak,
    falloff: r.falloff,
    side: r.side,
    avoidLids: r.avoidLids,
    ...(r.midlineFade !== undefined ? { midlineFade: r.midlineFade } : {}),
    ...(r.midlineShare ? { midlineShare: true } : {}),
    ...(r.lidRamp ? { lidRamp: true } : {}),
    ...(r.smoothRounds ? { smoothRounds: r.smoothRounds } : {}),
    ...(r.lidFadeScale !== undefined ? { lidFadeScale: r.lidFadeScale } : {}),
    ...(r.lateralStretch ? { lateralStretch: r.lateralStretch } : {}),
    ...(r.lidShare !== undefined ? { lidShare: r.lidShare } : {}),
    ...(r.fitMoves?.length ? { fitMoves: [...r.fitMoves] } : {}),
    ...(r.fitTogether ? { fitTogether: true } : {}),
  };
}

/**
 * Default regions for a head about 0.25 m tall: {@link BUNDLED_REGIONS}, all geodesic (no `kind`; the
 * jaw and lids by their geodesic stand-ins), with the lids' peak at 0.65: Table 1's lid vectors at 2.4
 * then narrow the bundled male head's eyes by about 5 mm, as its own rig does, instead of closing them.
 */
export const DEFAULT_REGIONS: Readonly<Record<FeatureName, RegionSettings>> = Object.freeze(
  Object.fromEntries(
    FEATURES.map((f): [FeatureName, RegionSettings] => {
      const r = asGeodesic(BUNDLED_REGIONS[f]);
      return [f, isLid(f) ? { ...r, peak: 0.65 } : r];
    }),
  ) as Record<FeatureName, RegionSettings>,
);

/**
 * Anchor template (m, head frame with the origin midway between the eyeball centres): the bundled male
 * head's anchors (public/heads/male.rig.json), used by the automatic first guess after scaling.
 */
export const ANCHOR_TEMPLATE: Readonly<Record<FeatureName, readonly [number, number, number]>> = {
  Jaw: [0, -0.09986, 0.024565],
  Nostrils: [0, -0.05942, 0.030615],
  LipLowerLeft: [0.01216, -0.07327, 0.024645],
  LipLowerRight: [-0.01216, -0.07327, 0.024645],
  LipUpperLeft: [0.01105, -0.06554, 0.030095],
  LipUpperRight: [-0.01105, -0.06554, 0.030095],
  LipCornerLeft: [0.02456, -0.07184, 0.010455],
  LipCornerRight: [-0.02456, -0.07184, 0.010455],
  CheekLeft: [0.03269, -0.03125, 0.013805],
  CheekRight: [-0.03269, -0.03125, 0.013805],
  LidLowerLeft: [0.03019, -0.00659, 0.016525],
  LidLowerRight: [-0.03019, -0.00659, 0.016525],
  LidUpperLeft: [0.02985, 0.00312, 0.017535],
  LidUpperRight: [-0.02985, 0.00312, 0.017535],
  BrowInnerLeft: [0.01597, 0.02201, 0.026335],
  BrowInnerRight: [-0.01597, 0.02201, 0.026335],
  BrowOuterLeft: [0.05018, 0.02122, 0.009795],
  BrowOuterRight: [-0.05018, 0.02122, 0.009795],
};
