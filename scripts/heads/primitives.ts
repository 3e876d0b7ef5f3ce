/**
 * The four primitives of the `Face` mesh: the outer skin, the brow hairs and lashes, the mouth (upper
 * teeth, lower teeth, tongue) and the mouth interior, each with its morph targets.
 */
import { smoothstep } from '../../src/rig/falloff.js';
import { vertexNormals } from '../../src/rig/geometry.js';
import type { HeadBase } from './base.js';
import { srgbToLinear, type Rgb } from './eyes.js';
import type { FacePrimitive, MaterialSpec } from './gltf.js';
import type { HairPart } from './hair.js';
import { skinUvs } from './skin-uv.js';
import { mouthParts, type TargetSet } from './targets.js';

const f32 = (a: Float64Array) => Float32Array.from(a);

/** A subset of the skin's vertices (those its triangles use), renumbered from 0. */
export interface SkinSubset {
  /** Skin vertex per subset vertex, ascending. */
  readonly verts: readonly number[];
  /** Subset index per skin vertex. */
  readonly local: ReadonlyMap<number, number>;
  /** Copies xyz per skin vertex into xyz per subset vertex. */
  gather(src: ArrayLike<number>): Float32Array;
  readonly indices: Uint16Array;
}

/** Each primitive keeps only the vertices its triangles use (vertices on the lip rim are in both). */
export function skinSubset(tris: readonly number[]): SkinSubset {
  const verts = [...new Set(tris)].sort((a, b) => a - b);
  const local = new Map(verts.map((v, i) => [v, i]));
  const gather = (src: ArrayLike<number>) => {
    const out = new Float32Array(3 * verts.length);
    verts.forEach((v, i) => {
      for (let d = 0; d < 3; d++) out[3 * i + d] = src[3 * v + d]!;
    });
    return out;
  };
  return { verts, local, gather, indices: Uint16Array.from(tris, (v) => local.get(v)!) };
}

/**
 * Splits the skin into the outer skin and the mouth interior (triangles whose three vertices are
 * interior > 0.5). The interior gets its own primitive with a matt material: without shadows, the skin's
 * sheen would light it up. Its vertices are copies of skin vertices (same targets), so the skin keeps its
 * vertex numbering (the rig's skinVertex indices).
 */
export function splitSkin(
  head: HeadBase,
  interior: (v: number) => number,
): { outer: SkinSubset; cavity: SkinSubset } {
  const skinIdx: number[] = [],
    cavityTris: number[] = [];
  for (let t = 0; t < head.skin.indices.length; t += 3) {
    const tri = [0, 1, 2].map((k) => head.skin.indices[t + k]!);
    (tri.every((v) => interior(v) > 0.5) ? cavityTris : skinIdx).push(...tri);
  }
  return { outer: skinSubset(skinIdx), cavity: skinSubset(cavityTris) };
}

/**
 * The mouth primitive's geometry: teeth with ivory crowns within 9 mm of the biting edge, gum pink
 * beyond, both darkening towards the back (to 40 % at 2.5 cm behind the front teeth: the occlusion the
 * lips and cheeks leave there, as the renderer draws no shadows inside the mouth); the tongue red (a
 * darker tongue shows the material's grazing-angle sheen as a grey film).
 */
function mouthGeometry(head: HeadBase) {
  const parts = mouthParts(head);
  const mouthCount = parts.reduce((s, p) => s + p.source.length, 0);
  const positions = new Float32Array(3 * mouthCount),
    normals = new Float32Array(3 * mouthCount),
    colors = new Float32Array(3 * mouthCount);
  const indices: number[] = [];
  let offset = 0;
  parts.forEach((p, i) => {
    positions.set(p.positions, 3 * offset);
    normals.set(vertexNormals(p.positions, p.indices), 3 * offset);
    const ivory = srgbToLinear([0.9, 0.87, 0.8]),
      gum = srgbToLinear([0.62, 0.3, 0.3]),
      tongue = srgbToLinear([0.55, 0.22, 0.24]);
    const ys = Array.from({ length: p.source.length }, (_, v) => p.positions[3 * v + 1]!);
    const zs = Array.from({ length: p.source.length }, (_, v) => p.positions[3 * v + 2]!);
    const edge = i === 0 ? Math.min(...ys) : Math.max(...ys);
    const front = Math.max(...zs);
    for (let v = 0; v < p.source.length; v++) {
      const crown = Math.abs(ys[v]! - edge) < 0.009;
      const c = i === 2 ? tongue : crown ? ivory : gum;
      const shade = i === 2 ? 1 : 1 - 0.6 * smoothstep(0.004, 0.025, front - zs[v]!);
      colors.set([c[0] * shade, c[1] * shade, c[2] * shade], 3 * (offset + v));
    }
    p.indices.forEach((k) => indices.push(k + offset));
    offset += p.source.length;
  });
  return { positions, normals, colors, indices: Uint16Array.from(indices) };
}

/** Inputs of {@link facePrimitives}. */
export interface FaceInput {
  readonly head: HeadBase;
  readonly hair: HairPart;
  /** sRGB brow colour (the brow hairs). */
  readonly brow: Rgb;
  /** Linear RGB per skin vertex. */
  readonly skinColors: Float32Array;
  readonly outer: SkinSubset;
  readonly cavity: SkinSubset;
  /** All targets, in file order. */
  readonly targets: TargetSet;
  /** Their normal deltas (scripts/heads/normals.ts), same names. */
  readonly normalTargets: TargetSet;
}

/** The four Face primitives in file order: skin, hair, mouth, cavity. */
export function facePrimitives(o: FaceInput): FacePrimitive[] {
  const { head, hair, outer, cavity } = o;
  const pick = (part: 'skin' | 'hair' | 'mouth', set = o.targets) =>
    new Map([...set].map(([k, v]) => [k, v[part]]));
  const skinMat: MaterialSpec = { name: 'Skin', baseColor: [1, 1, 1, 1], roughness: 0.55 };
  const hairLin = srgbToLinear(o.brow);
  const lashLin = srgbToLinear([0.05, 0.04, 0.035]);
  const skinNormals = f32(vertexNormals(head.skin.positions, head.skin.indices));
  const skinTargets = pick('skin');
  const skinNormalTargets = pick('skin', o.normalTargets);
  const mouth = mouthGeometry(head);
  return [
    {
      name: 'skin',
      positions: outer.gather(head.skin.positions),
      normals: outer.gather(skinNormals),
      colors: outer.gather(o.skinColors),
      uvs: skinUvs(outer.gather(head.skin.positions)),
      indices: outer.indices,
      material: skinMat,
      targets: new Map([...skinTargets].map(([k, d]) => [k, outer.gather(d)])),
      normalTargets: new Map([...skinNormalTargets].map(([k, d]) => [k, outer.gather(d)])),
    },
    {
      name: 'hair',
      positions: f32(hair.positions),
      normals: f32(hair.normals),
      colors: Float32Array.from({ length: hair.positions.length }, (_, i) =>
        hair.kind[Math.floor(i / 3)] === 1 ? lashLin[i % 3]! : hairLin[i % 3]!,
      ),
      indices: Uint16Array.from(hair.indices),
      material: { name: 'Hair', baseColor: [1, 1, 1, 1], roughness: 0.8, doubleSided: true },
      targets: pick('hair'),
      normalTargets: pick('hair', o.normalTargets),
    },
    {
      name: 'mouth',
      ...mouth,
      material: { name: 'Mouth', baseColor: [1, 1, 1, 1], roughness: 0.75 },
      targets: pick('mouth'),
      normalTargets: pick('mouth', o.normalTargets),
    },
    {
      name: 'cavity',
      positions: cavity.gather(head.skin.positions),
      normals: cavity.gather(skinNormals),
      colors: cavity.gather(o.skinColors),
      indices: cavity.indices,
      material: { name: 'MouthInterior', baseColor: [1, 1, 1, 1], roughness: 1 },
      targets: new Map([...skinTargets].map(([k, d]) => [k, cavity.gather(d)])),
      normalTargets: new Map([...skinNormalTargets].map(([k, d]) => [k, cavity.gather(d)])),
    },
  ];
}
