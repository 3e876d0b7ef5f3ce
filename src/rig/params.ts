/**
 * The rig's parameters, for the bundled heads' build and the rig editor alike: the one region parameter
 * type, the bundled heads' regions, the editor's defaults, how left and right pair up, the order the
 * editor asks for the anchors. Pure data; no three.js, no DOM.
 */
import { FEATURES, type FeatureName } from '../engine/index.js';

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
 * ≈ 2–4 mm on the face): 60 for the jaw, lips and outer brows; 10 for the cheeks, which also fade over
 * the lower lid by half its weight, so the lid's skin below the margin yields to the cheek raise as a
 * real lower lid does; 60 for the inner brows. None for the lip corners (their anchor is the region's
 * sharpest point; smoothing pinches the skin around it), the nostrils (their plateau carries the upper lip
 * up with the nose) and the lids (smoothed, they fold less but sadness reads less well to the machine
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

/**
 * The cheeks: 45 mm, peak 1, ramped linearly from the anchor to the lower lid (`lidRamp`), so joy's 26 mm
 * raise squeezes the skin between the cheek anchor and the lid margin evenly instead of folding it below
 * the lid; smoothed 10 rounds.
 */
const cheek: RegionSettings = { ...bundled(0.045, 1, 'upper'), lidRamp: true };

/** The region parameters of the bundled heads (the same "vertex weights" for every morphology). */
export const BUNDLED_REGIONS: Readonly<Record<FeatureName, RegionSettings>> = Object.freeze({
  Jaw: smoothed(jaw, 60),
  Nostrils: bundled(0.05, 1, 'upper', undefined, 0.4),
  LipLowerLeft: smoothed(bundled(0.02, 1, 'lower'), 60),
  LipLowerRight: smoothed(bundled(0.02, 1, 'lower'), 60),
  LipUpperLeft: smoothed(bundled(0.02, 1, 'upper'), 60),
  LipUpperRight: smoothed(bundled(0.02, 1, 'upper'), 60),
  LipCornerLeft: bundled(0.042, 1, 'both'),
  LipCornerRight: bundled(0.042, 1, 'both'),
  CheekLeft: smoothed(cheek, 10),
  CheekRight: smoothed(cheek, 10),
  LidLowerLeft: lid('lower'),
  LidLowerRight: lid('lower'),
  LidUpperLeft: smoothed(lid('upper'), 10),
  LidUpperRight: smoothed(lid('upper'), 10),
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
