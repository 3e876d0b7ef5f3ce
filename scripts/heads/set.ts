/**
 * The head set `npm run heads` builds: female / male × young / old × african / asian / caucasian, from
 * the wheel's `targets/macrodetails/<ancestry>-<sex>-<age>.target.gz` at weight 1 (MakeHuman's macro
 * targets: "young" is MakeHuman age 0.5 = 25 years, "old" age 1 = 90 years). The two bundled heads are
 * today's `male` and `female` specs ({@link HEADS}) unchanged, so their files stay byte-identical.
 *
 * Colours are ours (no CC0 skin or iris colours exist in the wheel; nothing is fetched): sRGB values
 * chosen per ancestry to sit in the ranges colorimetric surveys of facial skin report (CIE L* about 60–70
 * for European and East-Asian adults, East-Asian skin yellower (higher b*), about 35–45 for West-African
 * adults), and darker lips, black brows and dark-brown irises where those are the rule. Old heads get grey
 * brows, a paler, less saturated and more mottled skin, a yellower sclera, paler lips and resting
 * wrinkles (see docs/heads.md "The head set").
 */
import type { Rgb } from './eyes.js';
import { HEADS, type HeadSpec } from './head.js';

/** The identity axes of the set. */
export const SEXES = ['female', 'male'] as const;
export const AGES = ['young', 'old'] as const;
export const ANCESTRIES = ['african', 'asian', 'caucasian'] as const;
export type Sex = (typeof SEXES)[number];
export type Age = (typeof AGES)[number];
export type Ancestry = (typeof ANCESTRIES)[number];

/** The macro target of an identity (path inside the wheel, relative to `anny/data/mpfb2/`). */
export const macroTargetFile = (ancestry: Ancestry, sex: Sex, age: Age) =>
  `targets/macrodetails/${ancestry}-${sex}-${age}.target.gz`;

/** Colours of a young adult per ancestry and sex (sRGB), and the words the catalogue records. */
interface Palette {
  readonly skin: Rgb;
  readonly lips: Rgb;
  readonly brow: Rgb;
  readonly iris: Rgb;
  readonly irisInner: Rgb;
  readonly words: string;
}

const PALETTES: Readonly<Record<Ancestry, Readonly<Record<Sex, Palette>>>> = {
  caucasian: {
    // Today's two heads.
    male: {
      skin: HEADS[0]!.skin,
      lips: HEADS[0]!.lips,
      brow: HEADS[0]!.brow,
      iris: HEADS[0]!.iris,
      irisInner: HEADS[0]!.irisInner,
      words: 'light skin, brown brows, blue-grey iris',
    },
    female: {
      skin: HEADS[1]!.skin,
      lips: HEADS[1]!.lips,
      brow: HEADS[1]!.brow,
      iris: HEADS[1]!.iris,
      irisInner: HEADS[1]!.irisInner,
      words: 'light skin, brown brows, brown iris',
    },
  },
  asian: {
    male: {
      skin: [0.8, 0.64, 0.5],
      lips: [0.7, 0.43, 0.4],
      brow: [0.09, 0.075, 0.065],
      iris: [0.22, 0.13, 0.07],
      irisInner: [0.3, 0.19, 0.09],
      words: 'light-medium, yellow-toned skin, black brows, dark-brown iris',
    },
    female: {
      skin: [0.87, 0.72, 0.59],
      lips: [0.75, 0.43, 0.43],
      brow: [0.1, 0.08, 0.07],
      iris: [0.22, 0.13, 0.07],
      irisInner: [0.3, 0.19, 0.09],
      words: 'light, yellow-toned skin, black brows, dark-brown iris',
    },
  },
  african: {
    male: {
      skin: [0.42, 0.28, 0.2],
      lips: [0.33, 0.19, 0.17],
      brow: [0.06, 0.045, 0.04],
      iris: [0.16, 0.09, 0.05],
      irisInner: [0.22, 0.13, 0.06],
      words: 'dark-brown skin, darker lips, black brows, very dark-brown iris',
    },
    female: {
      skin: [0.47, 0.32, 0.23],
      lips: [0.37, 0.21, 0.19],
      brow: [0.065, 0.05, 0.045],
      iris: [0.16, 0.09, 0.05],
      irisInner: [0.22, 0.13, 0.06],
      words: 'dark-brown skin, darker lips, black brows, very dark-brown iris',
    },
  },
};

const lerp = (a: Rgb, b: Rgb, t: number): Rgb => [
  a[0] + (b[0] - a[0]) * t,
  a[1] + (b[1] - a[1]) * t,
  a[2] + (b[2] - a[2]) * t,
];
const round3 = (c: Rgb): Rgb => [Number(c[0].toFixed(3)), Number(c[1].toFixed(3)), Number(c[2].toFixed(3))];
/** Moves a colour `t` of the way to its own grey (Rec. 709 luma). */
const desaturate = (c: Rgb, t: number): Rgb => {
  const y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
  return lerp(c, [y, y, y], t);
};

/**
 * What an old head changes: grey brows (60 % of the way to a warm grey), skin 12 % desaturated and 3 %
 * paler, lips a third of the way to the skin, a yellower sclera, more age spots and mottling, and the
 * expression wrinkles showing at rest (src/render/skin.ts `wrinkleRest`: per region, left then right).
 */
export const OLD = Object.freeze({
  browGrey: [0.66, 0.64, 0.61] as Rgb,
  brow: 0.6,
  skinDesaturate: 0.12,
  skinPale: 0.03,
  lipsToSkin: 0.33,
  sclera: [0.73, 0.69, 0.6] as Rgb,
  skinAge: { spotRate: 0.04, mottle: 0.34 },
  /** forehead, glabella, noseRoot, nasolabial, eyeCreases, chin (each L, R). */
  wrinkleRest: [0.45, 0.45, 0.25, 0.25, 0, 0, 0.55, 0.55, 0.6, 0.6, 0.2, 0.2],
});

/** Lash and brow counts and hair seeds per sex (today's heads' values). */
const HAIR: Readonly<Record<Sex, Pick<HeadSpec, 'browHairs' | 'browLength'>>> = {
  male: { browHairs: HEADS[0]!.browHairs, browLength: HEADS[0]!.browLength },
  female: { browHairs: HEADS[1]!.browHairs, browLength: HEADS[1]!.browLength },
};

/** The catalogue id of an identity. */
export const headId = (sex: Sex, age: Age, ancestry: Ancestry) => `${sex}-${age}-${ancestry}`;

/** Aliases of the catalogue: today's names for today's two heads. */
export const ALIASES: Readonly<Record<string, string>> = Object.freeze({
  male: headId('male', 'young', 'caucasian'),
  female: headId('female', 'young', 'caucasian'),
});

function specOf(sex: Sex, age: Age, ancestry: Ancestry, index: number): HeadSpec {
  const id = headId(sex, age, ancestry);
  const identity = { id, sex, age, ancestry } as const;
  if (age === 'young' && ancestry === 'caucasian') {
    const bundled = HEADS.find((h) => h.name === sex)!;
    return { ...bundled, identity, bundled: true, skinWords: PALETTES.caucasian[sex].words };
  }
  const p = PALETTES[ancestry][sex];
  const old = age === 'old';
  const skin = old ? lerp(desaturate(p.skin, OLD.skinDesaturate), [1, 1, 1], OLD.skinPale) : p.skin;
  return {
    name: id,
    description: `MakeHuman hm08, ${ancestry}-${sex}-${age} macro target at weight 1`,
    macroTargets: [{ file: macroTargetFile(ancestry, sex, age), weight: 1 }],
    skin: round3(skin),
    lips: round3(old ? lerp(p.lips, skin, OLD.lipsToSkin) : p.lips),
    brow: round3(old ? lerp(p.brow, OLD.browGrey, OLD.brow) : p.brow),
    iris: p.iris,
    irisInner: p.irisInner,
    eyeOpening: 'fit',
    hairSeed: 10 + index,
    ...HAIR[sex],
    identity,
    bundled: false,
    skinWords: old ? `${p.words}; grey brows, age spots, resting wrinkles` : p.words,
    ...(old ? { sclera: OLD.sclera, skinAge: OLD.skinAge, wrinkleRest: OLD.wrinkleRest } : {}),
  };
}

/** The whole set, in catalogue order (sex, then age, then ancestry). */
export const HEAD_SET: readonly HeadSpec[] = SEXES.flatMap((sex) =>
  AGES.flatMap((age) => ANCESTRIES.map((ancestry) => ({ sex, age, ancestry }))),
).map((h, i) => specOf(h.sex, h.age, h.ancestry, i));

/** Every macro target file the set reads. */
export const SET_TARGET_FILES: readonly string[] = [
  ...new Set(HEAD_SET.flatMap((h) => h.macroTargets.map((t) => t.file))),
];
