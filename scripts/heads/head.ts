/** Builds one head (glb bytes and rig JSON) from the CC0 data and a head specification. */
import { buildHeadBase, NECK_CUT_Y, type MacroTarget } from './base.js';
import { buildEye, srgbToLinear, type Rgb } from './eyes.js';
import { vertexNormals } from './geometry.js';
import { writeHeadGlb, type FacePrimitive, type MaterialSpec } from './gltf.js';
import { buildHair } from './hair.js';
import { EYE_OPENING, REGION_PARAMS, WEIGHT_EPSILON, buildRig, openEyes } from './rig.js';
import { FILES_USED, WHEEL, type SourceFiles } from './source.js';
import {
  AXES,
  basisTargets,
  blinkTargets,
  expressionTargets,
  mouthParts,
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
  readonly hairSeed: number;
  readonly browHairs: number;
  readonly browLength: number;
}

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
    hairSeed: 2,
    browHairs: 150,
    browLength: 0.9,
  },
];

const f32 = (a: Float64Array) => Float32Array.from(a);
const lerp = (a: Rgb, b: Rgb, t: number): Rgb => [
  a[0] + (b[0] - a[0]) * t,
  a[1] + (b[1] - a[1]) * t,
  a[2] + (b[2] - a[2]) * t,
];
const smoothstep = (a: number, b: number, x: number) => {
  const t = Math.min(1, Math.max(0, (x - a) / (b - a)));
  return t * t * (3 - 2 * t);
};
const round = (v: readonly number[], digits = 6) => v.map((x) => Number(x.toFixed(digits)));

/** Builds the glb bytes and the rig JSON object of one head. */
export async function buildHead(
  files: SourceFiles,
  spec: HeadSpec,
  expressions: ExpressionSource,
): Promise<{ glb: Uint8Array; rig: object }> {
  const head = buildHeadBase(files, spec.macroTargets);
  openEyes(head);
  const rig = buildRig(head);
  const hair = buildHair(head.skin, head.eyeCentres, head.corneaRadius, {
    browHairs: spec.browHairs,
    lashes: 48,
    seed: spec.hairSeed,
    browLength: spec.browLength,
  });

  // Skin colour: base tone, lips and mouth interior from the CC0 masks, brow shadow under the hairs.
  const nSkin = head.skin.source.length;
  // Hair roots darken the skin under them: brows a little per hair, lash roots into a lash line.
  const browShade = new Float64Array(nSkin);
  for (let v = 0; v < hair.bindVertices.length / 3; v++) {
    const lash = hair.kind[v] === 1;
    for (let k = 0; k < 3; k++)
      browShade[hair.bindVertices[3 * v + k]!]! += (lash ? 0.03 : 0.015) * hair.bindWeights[3 * v + k]!;
  }
  const skinLin = srgbToLinear(spec.skin),
    lipsLin = srgbToLinear(spec.lips),
    browLin = srgbToLinear(spec.brow);
  const mouthLin = srgbToLinear([0.3, 0.1, 0.1]);
  const throatLin = srgbToLinear([0.08, 0.025, 0.025]);
  // The mouth interior: the CC0 mask, plus any non-lip vertex behind the mouth corners and between
  // them (the mask misses parts of the mouth bag); darker the deeper it is.
  const corners = [
    rig.anchors.find((a) => a.feature === 'LipCornerLeft')!,
    rig.anchors.find((a) => a.feature === 'LipCornerRight')!,
  ];
  const mouthY = (corners[0]!.position[1] + corners[1]!.position[1]) / 2;
  const cornerZ = (corners[0]!.position[2] + corners[1]!.position[2]) / 2;
  const cornerX = corners[0]!.position[0];
  const P = head.skin.positions;
  const interior = (v: number) => {
    const x = P[3 * v]!,
      y = P[3 * v + 1]!,
      z = P[3 * v + 2]!;
    const inside =
      Math.abs(x) < cornerX &&
      Math.abs(y - mouthY) < 0.03 &&
      z < cornerZ - 0.003 &&
      head.skinData.lips[v]! < 0.3;
    return Math.max(head.skinData.insideMouth[v]!, inside ? 1 : 0);
  };
  // Subtle variation so the skin does not read as plastic: flushed cheeks and nose (their anchor
  // regions), slightly darker eye sockets (the CC0 lid weights).
  const region = (f: string) => {
    const a = rig.anchors.find((x) => x.feature === f)!;
    return (v: number) => a.skinWeights[v]! / a.params.peak;
  };
  const cheekL = region('CheekLeft'),
    cheekR = region('CheekRight'),
    nose = region('Nostrils');
  const flushLin = srgbToLinear([spec.skin[0] * 0.97, spec.skin[1] * 0.8, spec.skin[2] * 0.78]);
  const socketLin = srgbToLinear([spec.skin[0] * 0.8, spec.skin[1] * 0.72, spec.skin[2] * 0.7]);
  const skinColors = new Float32Array(3 * nSkin);
  for (let v = 0; v < nSkin; v++) {
    let c = lerp(skinLin, flushLin, 0.35 * Math.max(cheekL(v), cheekR(v)) + 0.25 * nose(v));
    c = lerp(c, socketLin, 0.5 * Math.min(1, head.skinData.upperLid[v]! + head.skinData.lowerLid[v]!));
    c = lerp(c, lipsLin, smoothstep(0.15, 0.85, head.skinData.lips[v]!));
    const depth = smoothstep(0, 0.04, cornerZ - P[3 * v + 2]!);
    c = lerp(c, lerp(mouthLin, throatLin, depth), smoothstep(0.2, 0.8, interior(v)));
    c = lerp(c, browLin, Math.min(0.45, browShade[v]!));
    skinColors.set(c, 3 * v);
  }

  // Mouth primitive: upper teeth, lower teeth, tongue.
  const parts = mouthParts(head);
  const mouthCount = parts.reduce((s, p) => s + p.source.length, 0);
  const mouthPos = new Float32Array(3 * mouthCount),
    mouthNrm = new Float32Array(3 * mouthCount),
    mouthCol = new Float32Array(3 * mouthCount);
  const mouthIdx: number[] = [];
  let offset = 0;
  parts.forEach((p, i) => {
    mouthPos.set(p.positions, 3 * offset);
    mouthNrm.set(vertexNormals(p.positions, p.indices), 3 * offset);
    // Teeth: ivory crowns within 9 mm of the biting edge, gum pink beyond; tongue red.
    const ivory = srgbToLinear([0.86, 0.83, 0.76]),
      gum = srgbToLinear([0.62, 0.3, 0.3]),
      tongue = srgbToLinear([0.55, 0.22, 0.24]);
    const ys = Array.from({ length: p.source.length }, (_, v) => p.positions[3 * v + 1]!);
    const edge = i === 0 ? Math.min(...ys) : Math.max(...ys);
    for (let v = 0; v < p.source.length; v++) {
      const crown = Math.abs(ys[v]! - edge) < 0.009;
      mouthCol.set(i === 2 ? tongue : crown ? ivory : gum, 3 * (offset + v));
    }
    p.indices.forEach((k) => mouthIdx.push(k + offset));
    offset += p.source.length;
  });

  const basis = basisTargets(head, rig, hair);
  const expr = expressionTargets(basis, expressions);
  const blink = blinkTargets(head, rig, hair);
  const all: TargetSet = new Map([...basis, ...expr, ...blink.set]);
  const targetNames = [...all.keys()];
  const pick = (part: 'skin' | 'hair' | 'mouth') => new Map([...all].map(([k, v]) => [k, v[part]]));

  const skinMat: MaterialSpec = { name: 'Skin', baseColor: [1, 1, 1, 1], roughness: 0.55 };
  const hairLin = srgbToLinear(spec.brow);
  const lashLin = srgbToLinear([0.05, 0.04, 0.035]);
  // The mouth interior gets its own primitive with a matt material: without shadows, the skin's sheen
  // would light it up. Its vertices are copies of skin vertices (same targets), so the skin keeps its
  // vertex numbering (the rig's skinVertex indices).
  const skinIdx: number[] = [],
    cavityTris: number[] = [];
  for (let t = 0; t < head.skin.indices.length; t += 3) {
    const tri = [0, 1, 2].map((k) => head.skin.indices[t + k]!);
    (tri.every((v) => interior(v) > 0.5) ? cavityTris : skinIdx).push(...tri);
  }
  // Each primitive keeps only the vertices its triangles use (vertices on the lip rim are in both).
  const subset = (tris: number[]) => {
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
  };
  const outer = subset(skinIdx),
    cavity = subset(cavityTris);
  const skinNormals = f32(vertexNormals(head.skin.positions, head.skin.indices));
  const skinTargets = pick('skin');
  const primitives: FacePrimitive[] = [
    {
      name: 'skin',
      positions: outer.gather(head.skin.positions),
      normals: outer.gather(skinNormals),
      colors: outer.gather(skinColors),
      indices: outer.indices,
      material: skinMat,
      targets: new Map([...skinTargets].map(([k, d]) => [k, outer.gather(d)])),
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
    },
    {
      name: 'mouth',
      positions: mouthPos,
      normals: mouthNrm,
      colors: mouthCol,
      indices: Uint16Array.from(mouthIdx),
      material: { name: 'Mouth', baseColor: [1, 1, 1, 1], roughness: 0.75 },
      targets: pick('mouth'),
    },
    {
      name: 'cavity',
      positions: cavity.gather(head.skin.positions),
      normals: cavity.gather(skinNormals),
      colors: cavity.gather(skinColors),
      indices: cavity.indices,
      material: { name: 'MouthInterior', baseColor: [1, 1, 1, 1], roughness: 1 },
      targets: new Map([...skinTargets].map(([k, d]) => [k, cavity.gather(d)])),
    },
  ];
  const eyeStyle = {
    radius: head.eyeRadius,
    corneaRadius: head.corneaRadius,
    irisRadius: 0.0058,
    pupilRadius: 0.0018,
    iris: srgbToLinear(spec.iris),
    irisInner: srgbToLinear(spec.irisInner),
    sclera: srgbToLinear([0.9, 0.87, 0.85]),
  };
  const eyeMesh = buildEye(eyeStyle);
  const pivots = {
    origin: 'midpoint between the two eyeball centres',
    neck: round(head.neckPivot),
    eyeLeft: round(head.eyeCentres.left),
    eyeRight: round(head.eyeCentres.right),
  };
  const glb = await writeHeadGlb({
    primitives,
    targetNames,
    eyes: head.eyeCentres,
    eyeMeshes: { left: eyeMesh, right: eyeMesh },
    eyeMaterial: { name: 'Eye', baseColor: [1, 1, 1, 1], roughness: 0.08 },
    extras: {
      units: 'm',
      frame: 'renderer: +z front, +y up, +x character left',
      pivots,
      eyeRadius: Number(head.corneaRadius.toFixed(6)),
    },
    generator: 'emoface scripts/build-heads.ts',
  });

  const anchorVertex = (v: number) => {
    const k = outer.local.get(v);
    if (k === undefined) throw new Error(`${spec.name}: anchor vertex ${v} is not on the outer skin`);
    return k;
  };
  const rigJson = {
    $schema: '../../schemas/rig.schema.json',
    head: spec.name,
    description: spec.description,
    units: 'm',
    frame:
      "renderer: head looking along +z, +y up, +x the character's left; origin midway between the eyeball centres",
    glb: `${spec.name}.glb`,
    pivots,
    eyeRadius: Number(head.eyeRadius.toFixed(6)),
    corneaRadius: Number(head.corneaRadius.toFixed(6)),
    neckCutY: NECK_CUT_Y,
    eyeOpening: { ...EYE_OPENING },
    source: {
      wheel: WHEEL.name,
      version: WHEEL.version,
      sha256: WHEEL.sha256,
      licence: 'CC0-1.0',
      files: [...FILES_USED],
      macroTargets: spec.macroTargets.map((t) => ({ file: t.file, weight: t.weight })),
    },
    method:
      'Geodesic falloff regions (weight = peak·(1−(d/R)²)², d = distance along the skin) confined to the upper or lower face by the CC0 jaw-hierarchy skin weights; eyelids from the CC0 orbicularis03/04 weights made disjoint; jaw from the CC0 jaw-hierarchy weights. See docs/heads.md.',
    weightEpsilon: WEIGHT_EPSILON,
    anchors: rig.anchors.map((a) => {
      let moved = 0,
        maxDist = 0;
      const P = head.skin.positions;
      a.skinWeights.forEach((w, v) => {
        if (w === 0 || !outer.local.has(v)) return;
        moved++;
        maxDist = Math.max(
          maxDist,
          Math.hypot(P[3 * v]! - a.position[0], P[3 * v + 1]! - a.position[1], P[3 * v + 2]! - a.position[2]),
        );
      });
      const p = REGION_PARAMS[a.feature];
      return {
        feature: a.feature,
        position: round(a.position),
        skinVertex: anchorVertex(a.skinVertex),
        hm08Vertex: a.hm08Vertex,
        region: {
          kind: p.kind,
          peak: p.peak,
          ...(p.radius !== undefined ? { radius: p.radius } : {}),
          ...(p.side !== undefined ? { side: p.side } : {}),
          ...(p.avoidLids !== undefined ? { avoidLids: p.avoidLids } : {}),
          ...(p.midlineFade !== undefined ? { midlineFade: p.midlineFade } : {}),
          skinVertexCount: moved,
          extent: Number(maxDist.toFixed(6)),
        },
        targets: AXES.map((x) => `${a.feature}.${x}`),
      };
    }),
    expressions: [...expressions.ids],
    blink: {
      targets: ['Blink.Left', 'Blink.Right'],
      left: {
        upperAngle: Number(blink.info.left.upperAngle.toFixed(6)),
        lowerAngle: Number(blink.info.left.lowerAngle.toFixed(6)),
      },
      right: {
        upperAngle: Number(blink.info.right.upperAngle.toFixed(6)),
        lowerAngle: Number(blink.info.right.lowerAngle.toFixed(6)),
      },
    },
    targetNames,
  };
  return { glb, rig: rigJson };
}
