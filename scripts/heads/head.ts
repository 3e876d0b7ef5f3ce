/**
 * Builds one head (glb bytes and rig JSON) from the CC0 data and a head specification, in named steps:
 * the neutral mesh with opened eyes (base.ts, rig.ts), the rig (rig.ts), the brow hairs and lashes
 * (hair.ts), the skin colours (colors.ts), the morph targets (targets.ts), the Face primitives
 * (primitives.ts), the eyes (eyes.ts), the glb (gltf.ts) and the rig JSON (rig-json.ts).
 */
import { REQUIRED_TARGETS } from '../../src/render/names.js';
import { buildHeadBase, type HeadBase, type MacroTarget } from './base.js';
import { mouthInterior, skinColors, type MouthInterior } from './colors.js';
import { buildEye, srgbToLinear, type Rgb } from './eyes.js';
import { writeHeadGlb } from './gltf.js';
import { buildHair, type HairOptions, type HairPart } from './hair.js';
import { normalTargets } from './normals.js';
import type { LidOpening } from '../../src/rig/lids.js';
import { facePrimitives, splitSkin } from './primitives.js';
import { buildRig, openEyes, type Rig } from './rig.js';
import { BUNDLED_REGIONS, type RegionSettings } from '../../src/rig/params.js';
import type { FeatureName } from '../../src/engine/index.js';
import { skinTextures, type SkinAge } from './skin-maps.js';
import { fitEyeOpening, lidMargins, type LidMargins } from './aperture.js';
import { headPivots, rigJson } from './rig-json.js';
import type { SculptParts } from './sculpted.js';
import type { SourceFiles } from './source.js';
import {
  basisTargets,
  blinkTargets,
  expressionTargets,
  type ExpressionSource,
  type TargetSet,
} from './targets.js';

/** What distinguishes one head from another. */
export interface HeadSpec {
  readonly name: string;
  readonly description: string;
  readonly macroTargets: readonly MacroTarget[];
  /** sRGB colours. */
  readonly skin: Rgb;
  readonly lips: Rgb;
  readonly brow: Rgb;
  readonly iris: Rgb;
  readonly irisInner: Rgb;
  /**
   * Lid rotation applied to the hm08 neutral (rad at lid weight 1; scripts/heads/rig.ts `openEyes`),
   * chosen so the resting aperture is an adult's: measured on a 1 m frontal render at the pupil, the
   * upper lid margin 4 mm above the pupil centre (MRD1; over the top 2 mm of the iris) and the lower
   * one 5.5 mm below it (MRD2; at the bottom of the iris).
   */
  readonly eyeOpening: LidOpening | 'fit';
  readonly hairSeed: number;
  readonly browHairs: number;
  readonly browLength: number;
  /** Who the head is (scripts/heads/set.ts); the catalogue's id, sex, age and ancestry. */
  readonly identity?: {
    readonly id: string;
    readonly sex: 'female' | 'male';
    readonly age: 'young' | 'old';
    readonly ancestry: 'african' | 'asian' | 'caucasian';
  };
  /** Shipped in the npm package and a plain checkout (today's two). */
  readonly bundled?: boolean;
  /** A few words on the skin tone and eye colour (the catalogue's `skin`). */
  readonly skinWords?: string;
  /** Sclera colour (sRGB); default a light grey-white. */
  readonly sclera?: Rgb;
  /** Age spots and mottling of the skin detail map (default a young adult's). */
  readonly skinAge?: SkinAge;
  /** Wrinkle weights at rest (12: region-major, left then right; src/render/skin.ts); default none. */
  readonly wrinkleRest?: readonly number[];
}

/** The default sclera (sRGB). */
const SCLERA: Rgb = [0.74, 0.71, 0.68];

/** The heads `npm run heads` builds. */
export const HEADS: readonly HeadSpec[] = [
  {
    name: 'male',
    description: 'MakeHuman hm08, caucasian-male-young macro target at weight 1',
    macroTargets: [{ file: 'targets/macrodetails/caucasian-male-young.target.gz', weight: 1 }],
    skin: [0.8, 0.64, 0.56],
    lips: [0.7, 0.44, 0.42],
    brow: [0.27, 0.19, 0.13],
    iris: [0.33, 0.42, 0.5],
    irisInner: [0.42, 0.38, 0.24],
    eyeOpening: { upper: 0.125, lower: -0.02 },
    hairSeed: 1,
    browHairs: 170,
    browLength: 1.1,
  },
  {
    name: 'female',
    description: 'MakeHuman hm08, caucasian-female-young macro target at weight 1',
    macroTargets: [{ file: 'targets/macrodetails/caucasian-female-young.target.gz', weight: 1 }],
    skin: [0.88, 0.73, 0.66],
    lips: [0.76, 0.42, 0.44],
    brow: [0.33, 0.22, 0.15],
    iris: [0.36, 0.24, 0.13],
    irisInner: [0.45, 0.32, 0.15],
    eyeOpening: { upper: 0.018, lower: -0.01 },
    hairSeed: 2,
    browHairs: 150,
    browLength: 0.9,
  },
];

/** The eyeball mesh of a head (both eyes share it). */
function eyeMesh(head: HeadBase, spec: HeadSpec) {
  return buildEye({
    radius: head.eyeRadius,
    corneaRadius: head.corneaRadius,
    irisRadius: 0.0058,
    pupilRadius: 0.0018,
    iris: srgbToLinear(spec.iris),
    irisInner: srgbToLinear(spec.irisInner),
    // A real sclera in ordinary light is a light grey-white (L* ≈ 74), not paper white; it darkens and
    // reddens towards the corners and under the upper lid (scleraShade).
    sclera: srgbToLinear(spec.sclera ?? SCLERA),
    scleraShade: 1,
  });
}

/** A built head: the glb bytes, the rig JSON object, the lid opening it used, and the parts the sculpted companion is built on. */
export interface BuiltHead {
  readonly glb: Uint8Array;
  readonly rig: object;
  readonly eyeOpening: LidOpening;
  /** The neutral head, its rig and hairs and the Face's skin split (scripts/heads/sculpted.ts). */
  readonly parts: SculptParts;
}

/**
 * The lid margins of a bundled head (scripts/heads/aperture.ts): what a head of the same sex whose
 * `eyeOpening` is `'fit'` is fitted to.
 */
export function bundledMargins(files: SourceFiles, sex: 'female' | 'male'): LidMargins {
  const spec = HEADS.find((h) => h.name === sex)!;
  const head = buildHeadBase(files, spec.macroTargets);
  openEyes(head, spec.eyeOpening as LidOpening);
  return lidMargins(head, buildRig(head));
}

/** The lid opening of a spec: its own, or fitted to the bundled head of the same sex. */
export function eyeOpeningOf(files: SourceFiles, spec: HeadSpec): LidOpening {
  if (spec.eyeOpening !== 'fit') return spec.eyeOpening;
  if (!spec.identity) throw new Error(`${spec.name}: eyeOpening 'fit' needs an identity (its sex)`);
  return fitEyeOpening(files, spec.macroTargets, bundledMargins(files, spec.identity.sex));
}

/** A head built in memory up to its rig: what {@link buildHead} and the fold tools start from. */
export interface RiggedHead {
  readonly eyeOpening: LidOpening;
  readonly head: HeadBase;
  readonly rig: Rig;
  readonly hair: HairPart;
  readonly mouth: MouthInterior;
}

/**
 * The neutral head of `spec` with its eyes opened, its rig, hair and mouth interior, as the build makes
 * them.
 * @param regions the region parameters (default the bundled heads'; the fold probe tries others)
 * @param hair overrides of the hair counts (the fold probe uses few hairs: the skin does not depend on them)
 */
export function rigHead(
  files: SourceFiles,
  spec: HeadSpec,
  regions: Readonly<Record<FeatureName, RegionSettings>> = BUNDLED_REGIONS,
  hair: Partial<HairOptions> = {},
): RiggedHead {
  const eyeOpening = eyeOpeningOf(files, spec);
  const head = buildHeadBase(files, spec.macroTargets);
  openEyes(head, eyeOpening);
  const rig = buildRig(head, regions);
  const hairs = buildHair(head.skin, head.eyeCentres, head.corneaRadius, {
    browHairs: spec.browHairs,
    lashes: 70,
    lowerLashes: 22,
    seed: spec.hairSeed,
    browLength: spec.browLength,
    ...hair,
  });
  return { eyeOpening, head, rig, hair: hairs, mouth: mouthInterior(head, rig) };
}

/** Builds the glb bytes and the rig JSON object of one head. */
export async function buildHead(
  files: SourceFiles,
  spec: HeadSpec,
  expressions: ExpressionSource,
): Promise<BuiltHead> {
  const { eyeOpening, head, rig, hair, mouth } = rigHead(files, spec);
  const colors = skinColors(head, rig, hair, spec, mouth);

  const basis = basisTargets(head, rig, hair);
  const expr = expressionTargets(basis, expressions);
  const blink = blinkTargets(head, rig, hair);
  const targets: TargetSet = new Map([...basis, ...expr, ...blink.set]);
  const targetNames = [...targets.keys()];
  if (targetNames.join() !== REQUIRED_TARGETS.join())
    throw new Error(
      `${spec.name}: targets ${targetNames.join()} are not src/render/names.ts REQUIRED_TARGETS`,
    );

  const { outer, cavity } = splitSkin(head, mouth.interior);
  const primitives = facePrimitives({
    head,
    hair,
    brow: spec.brow,
    skinColors: colors,
    outer,
    cavity,
    targets,
    normalTargets: normalTargets(head, hair, targets, expressions),
  });
  const eye = eyeMesh(head, spec);
  const skin = await skinTextures(head, rig, spec.hairSeed, spec.skinAge, spec.wrinkleRest);
  const glb = await writeHeadGlb({
    primitives,
    targetNames,
    eyes: head.eyeCentres,
    eyeMeshes: { left: eye, right: eye },
    eyeMaterial: { name: 'Eye', baseColor: [1, 1, 1, 1], roughness: 0.08 },
    extras: {
      units: 'm',
      frame: 'renderer: +z front, +y up, +x character left',
      pivots: headPivots(head),
      eyeRadius: Number(head.corneaRadius.toFixed(6)),
      skin: skin.extras,
    },
    images: skin.images,
    // The baked expressions are played at gains up to 2.4: float32, not int16 (gltf.ts FLOAT_TARGET_BITS).
    floatTargets: expressions.ids,
    generator: 'emoface scripts/build-heads.ts',
  });
  const rigObject = rigJson({
    name: spec.name,
    description: spec.description,
    macroTargets: spec.macroTargets,
    eyeOpening,
    head,
    rig,
    outerIndex: outer.local,
    expressionIds: expressions.ids,
    blink: blink.info,
    targetNames,
  });
  return { glb, rig: rigObject, eyeOpening, parts: { head, rig, hair, outer, cavity } };
}
