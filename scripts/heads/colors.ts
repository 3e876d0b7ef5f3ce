/** Vertex colours of the skin: base tone, flush, eye sockets, lips, mouth interior, brow and lash shade. */
import { smoothstep } from '../../src/rig/falloff.js';
import { castFromFront } from '../../src/rig/geometry.js';
import type { HeadBase } from './base.js';
import { srgbToLinear, type Rgb } from './eyes.js';
import type { HairPart } from './hair.js';
import type { Rig } from './rig.js';

/** The colours of one head (sRGB). */
export interface SkinPalette {
  readonly skin: Rgb;
  readonly lips: Rgb;
  readonly brow: Rgb;
}

const lerp = (a: Rgb, b: Rgb, t: number): Rgb => [
  a[0] + (b[0] - a[0]) * t,
  a[1] + (b[1] - a[1]) * t,
  a[2] + (b[2] - a[2]) * t,
];

const anchorOf = (rig: Rig, feature: string) => rig.anchors.find((a) => a.feature === feature)!;

/** The mouth interior per skin vertex, 0…1, and the mouth corners' mean depth (m). */
export interface MouthInterior {
  readonly interior: (v: number) => number;
  readonly cornerZ: number;
}

/**
 * The mouth interior: the CC0 mask, plus any non-lip vertex behind the mouth corners and between them
 * (the mask misses parts of the mouth bag).
 */
export function mouthInterior(head: HeadBase, rig: Rig): MouthInterior {
  const corners = [anchorOf(rig, 'LipCornerLeft'), anchorOf(rig, 'LipCornerRight')];
  const mouthY = (corners[0]!.position[1] + corners[1]!.position[1]) / 2;
  const cornerZ = (corners[0]!.position[2] + corners[1]!.position[2]) / 2;
  const cornerX = corners[0]!.position[0];
  const P = head.skin.positions;
  // Skin seen from the front is never the mouth's inside (the chin of a flatter profile, e.g. the asian
  // targets', lies behind the corners' depth too).
  const onFront = (x: number, y: number, z: number) => {
    const hit = castFromFront(P, head.skin.indices, x, y);
    return hit !== null && hit.point[2] - z < 0.001;
  };
  const cache = new Float64Array(head.skin.source.length).fill(-1);
  const interior = (v: number) => {
    if (cache[v]! < 0) cache[v] = interiorAt(v);
    return cache[v]!;
  };
  const interiorAt = (v: number) => {
    const x = P[3 * v]!,
      y = P[3 * v + 1]!,
      z = P[3 * v + 2]!;
    const inside =
      Math.abs(x) < cornerX &&
      Math.abs(y - mouthY) < 0.03 &&
      z < cornerZ - 0.003 &&
      head.skinData.lips[v]! < 0.3 &&
      !onFront(x, y, z);
    return Math.max(head.skinData.insideMouth[v]!, inside ? 1 : 0);
  };
  return { interior, cornerZ };
}

/**
 * The lip mask softened over the skin's edges (`rounds` of neighbour averaging, each vertex keeping
 * half its own value), so the vermilion border fades into the skin over a few mm instead of one edge.
 */
function softLips(head: HeadBase, rig: Rig, rounds: number): Float64Array {
  let cur = Float64Array.from(head.skinData.lips, (x) => smoothstep(0.15, 0.85, x));
  const { start, list } = rig.adjacency;
  for (let r = 0; r < rounds; r++) {
    const next = new Float64Array(cur.length);
    for (let v = 0; v < cur.length; v++) {
      let sum = 0;
      for (let k = start[v]!; k < start[v + 1]!; k++) sum += cur[list[k]!]!;
      const n = start[v + 1]! - start[v]!;
      next[v] = n > 0 ? 0.5 * cur[v]! + (0.5 * sum) / n : cur[v]!;
    }
    cur = next;
  }
  return cur;
}

/**
 * The wet, pink tissue where the lids touch the eyeball, 0…1 per skin vertex: the lid margins (skin
 * within 2 mm of the cornea sphere, in front of the eye centre) and, strongest, the caruncle at the
 * inner corner (towards the nose).
 */
export function wetMargin(head: HeadBase): (v: number) => number {
  const P = head.skin.positions;
  const r = head.corneaRadius;
  return (v) => {
    let best = 0;
    for (const c of [head.eyeCentres.left, head.eyeCentres.right]) {
      const dx = P[3 * v]! - c[0],
        dy = P[3 * v + 1]! - c[1],
        dz = P[3 * v + 2]! - c[2];
      if (dz <= 0) continue;
      const near = 1 - smoothstep(0.0005, 0.002, Math.hypot(dx, dy, dz) - r);
      const medial = smoothstep(0.004, 0.011, -Math.sign(c[0]) * dx);
      best = Math.max(best, near * (0.35 + 0.55 * medial));
    }
    return best;
  };
}

/** Hair roots darken the skin under them: brows a little per hair, lash roots into a lash line. */
function hairShade(head: HeadBase, hair: HairPart): Float64Array {
  const shade = new Float64Array(head.skin.source.length);
  for (let v = 0; v < hair.bindVertices.length / 3; v++) {
    const lash = hair.kind[v] === 1;
    for (let k = 0; k < 3; k++)
      shade[hair.bindVertices[3 * v + k]!]! += (lash ? 0.03 : 0.015) * hair.bindWeights[3 * v + k]!;
  }
  return shade;
}

/**
 * Linear RGB per skin vertex: the base tone, with subtle variation so the skin does not read as plastic
 * (flushed cheeks and nose, their anchor regions; slightly darker eye sockets, the CC0 lid weights), the
 * lips (their border softened, {@link softLips}) and the mouth interior from the CC0 masks (darker the deeper), and the brow shadow under the hairs.
 */
export function skinColors(
  head: HeadBase,
  rig: Rig,
  hair: HairPart,
  palette: SkinPalette,
  mouth: MouthInterior,
): Float32Array {
  const nSkin = head.skin.source.length;
  const browShade = hairShade(head, hair);
  const skinLin = srgbToLinear(palette.skin),
    lipsLin = srgbToLinear(palette.lips),
    browLin = srgbToLinear(palette.brow);
  const mouthLin = srgbToLinear([0.3, 0.1, 0.1]);
  const throatLin = srgbToLinear([0.08, 0.025, 0.025]);
  const region = (f: string) => {
    const a = anchorOf(rig, f);
    return (v: number) => a.skinWeights[v]! / a.params.peak;
  };
  const cheekL = region('CheekLeft'),
    cheekR = region('CheekRight'),
    nose = region('Nostrils');
  const s = palette.skin;
  const flushLin = srgbToLinear([s[0] * 0.97, s[1] * 0.8, s[2] * 0.78]);
  const socketLin = srgbToLinear([s[0] * 0.8, s[1] * 0.72, s[2] * 0.7]);
  const P = head.skin.positions;
  const lips = softLips(head, rig, 2);
  const caruncleLin = srgbToLinear([0.78, 0.45, 0.45]);
  const lidMargin = wetMargin(head);
  const colors = new Float32Array(3 * nSkin);
  for (let v = 0; v < nSkin; v++) {
    let c = lerp(skinLin, flushLin, 0.35 * Math.max(cheekL(v), cheekR(v)) + 0.25 * nose(v));
    // Socket shade: mostly above the eye (the brow shades it in ordinary light), little below it.
    c = lerp(c, socketLin, Math.min(1, 0.5 * head.skinData.upperLid[v]! + 0.15 * head.skinData.lowerLid[v]!));
    c = lerp(c, caruncleLin, lidMargin(v));
    c = lerp(c, lipsLin, lips[v]!);
    const depth = smoothstep(0, 0.04, mouth.cornerZ - P[3 * v + 2]!);
    c = lerp(c, lerp(mouthLin, throatLin, depth), smoothstep(0.2, 0.8, mouth.interior(v)));
    c = lerp(c, browLin, Math.min(0.45, browShade[v]!));
    colors.set(c, 3 * v);
  }
  return colors;
}
