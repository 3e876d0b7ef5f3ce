/**
 * The rig editor's data: which features exist, how left and right pair up, the order the editor asks
 * for them, and the default region of each. Pure data; no three.js, no DOM.
 */
import { FEATURES, type FeatureName } from '../engine/index.js';
import { REGION_PARAMS } from '../../scripts/heads/rig.js';

/** Which side of a split line a region may reach (the mouth line; for the lids, the eye line). */
export type RegionSide = 'upper' | 'lower' | 'both';

/**
 * One region's settings. Weight at surface distance d from the anchor (metres, along mesh edges):
 * `peak` for d ≤ falloff·R, then peak·(1 − t²)² with t = (d − falloff·R) / (R − falloff·R), 0 past R.
 * With `falloff` 0 this is the bundled heads' peak·(1 − (d/R)²)².
 */
export interface RegionSettings {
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
}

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

const fromBundled = (f: FeatureName): RegionSettings => {
  const p = REGION_PARAMS[f];
  return {
    radius: p.radius ?? 0.02,
    peak: p.peak,
    falloff: 0,
    side: p.side ?? 'both',
    avoidLids: p.avoidLids ?? false,
  };
};

/**
 * Default regions for a head about 0.25 m tall: the bundled heads' geodesic parameters
 * (scripts/heads/rig.ts `REGION_PARAMS`) where they are geodesic; the jaw and lids, which the bundled
 * heads take from CC0 bone weights, get geodesic stand-ins (jaw: 9 cm, flat to 60 %, lower face; lids:
 * 2 cm, flat to 50 %, on their side of the eye line, peak 0.65: Table 1's lid vectors at 2.4 then narrow
 * the bundled male head's eyes by about 5 mm, as its own rig does, instead of closing them).
 */
export const DEFAULT_REGIONS: Readonly<Record<FeatureName, RegionSettings>> = Object.freeze(
  Object.fromEntries(
    FEATURES.map((f): [FeatureName, RegionSettings] => {
      if (f === 'Jaw') return [f, { radius: 0.09, peak: 1, falloff: 0.6, side: 'lower', avoidLids: false }];
      if (isLid(f))
        return [
          f,
          {
            radius: 0.02,
            peak: 0.65,
            falloff: 0.5,
            side: f.startsWith('LidUpper') ? 'upper' : 'lower',
            avoidLids: false,
          },
        ];
      return [f, fromBundled(f)];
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

/** Weights below this are stored as 0 (as the bundled heads: < 0.2 mm at intensity 2.4). */
export const WEIGHT_EPSILON = 0.005;
