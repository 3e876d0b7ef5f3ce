/**
 * Anchors found, not hand-placed, on every head of the set (#19 item 2): the build's landmark rules
 * (scripts/heads/rig.ts) put each of the 18 anchors on every head on the same mesh landmark as on the
 * bundled head of the same sex: the hm08 vertex that head uses, or a vertex within ANCHOR_TOLERANCE of
 * where that vertex lies on this head; on the front of the skin (all but the lip corners, in the
 * commissure); mirror images left and right. And the rig editor's automatic placement (src/rig/autoplace.ts
 * `autoPlace`, from the geometry alone, on the committed glb as the editor opens it) lands within
 * AUTO_LANDMARK_TOLERANCE of the same landmarks on every head.
 * Skipped without the wheel in .cache/anny.
 */
import { existsSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import type { FeatureName } from '../src/engine/index.js';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { readFileSync } from 'node:fs';
import { FEATURES } from '../src/engine/index.js';
import { autoPlace, eyeCentres } from '../src/rig/autoplace.js';
import { castFromFront } from '../src/rig/geometry.js';
import { readHead } from '../src/rig/gltf.js';
import { weldPrimitives } from '../src/rig/mesh.js';
import { buildHeadBase, type HeadBase } from '../scripts/heads/base.js';
import { eyeOpeningOf } from '../scripts/heads/head.js';
import { buildRig, openEyes, type Rig } from '../scripts/heads/rig.js';
import { ALIASES, HEAD_SET, SET_TARGET_FILES } from '../scripts/heads/set.js';
import { WHEEL, loadWheel, readSourceFiles, type SourceFiles } from '../scripts/heads/source.js';

const cached = existsSync(`.cache/anny/${WHEEL.name}`);

/**
 * How far (m) an anchor may lie from its landmark: the bundled same-sex head's hm08 vertex, on this head.
 * Lips, corners and lids: 4 mm (about one hm08 edge there; measured worst 3.5 mm); the rest, whose rules
 * follow the shape of the face (the most forward chin point, the deepest point under the nose, ray casts
 * at fixed offsets from the eyes): 10 mm (worst: chin 8.6, cheeks 7.6, subnasale 6.7, outer brows
 * 4.9 mm), the inner brows 15 mm (worst 12.4 mm, female-old-asian: the old asian target moves the brows
 * against the eyes). `EMOFACE_ANCHOR_TABLE=1` prints the worst per feature.
 */
export const ANCHOR_TOLERANCE = (f: FeatureName) =>
  /^(Lip|Lid)/.test(f) ? 0.004 : /^BrowInner/.test(f) ? 0.015 : 0.01;
/**
 * How much skin (m) may lie in front of an anchor, seen along −z: 1 mm; the lids 3 mm (an old head's
 * hooded upper lid hangs over the margin); the lip corners are not checked (they sit in the commissure).
 */
export const FRONT_TOLERANCE = (f: FeatureName) => (/^Lid/.test(f) ? 0.003 : 0.001);
/** How far (m) a right anchor may lie from its left twin's mirror image: exact, but the lip corners 2 mm. */
export const MIRROR_TOLERANCE = (f: FeatureName) => (/^LipCorner/.test(f) ? 0.002 : 1e-6);

/**
 * How far (m) the rig editor's `autoPlace` may land from the landmark (the bundled same-sex head's hm08
 * vertex, on this head). Measured worst over the twelve (2026-12-22): cheeks 9.8 mm (male-old-asian),
 * chin 6.7, subnasale 6.7 (male-young-asian; the build's rule lands on the same vertex), brows 5.7
 * (inner) and 4.9 (outer), upper lids 4.7, upper lips 4.0, lip corners 4.0, lower lids 3.3, lower lips
 * 1.6.
 */
export const AUTO_LANDMARK_TOLERANCE = (f: FeatureName) =>
  /^(Lip|Lid)/.test(f) ? 0.005 : /^(Cheek|Brow)/.test(f) ? 0.01 : 0.0075;

interface Built {
  readonly id: string;
  readonly file: string;
  readonly sex: 'female' | 'male';
  readonly head: HeadBase;
  readonly rig: Rig;
}

function build(files: SourceFiles, spec: (typeof HEAD_SET)[number]): Built {
  const head = buildHeadBase(files, spec.macroTargets);
  openEyes(head, eyeOpeningOf(files, spec));
  return { id: spec.identity!.id, file: spec.name, sex: spec.identity!.sex, head, rig: buildRig(head) };
}

const dist = (a: ArrayLike<number>, b: ArrayLike<number>) =>
  Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!);

/** Where hm08 vertex `hm` lies on the head's skin. */
function hm08Position(head: HeadBase, hm: number): [number, number, number] {
  const k = head.skin.source.indexOf(hm);
  if (k < 0) throw new Error(`hm08 vertex ${hm} is not in the skin`);
  const P = head.skin.positions;
  return [P[3 * k]!, P[3 * k + 1]!, P[3 * k + 2]!];
}

describe.skipIf(!cached)('the head set: anchors on the same landmarks', () => {
  let heads: Built[];
  let reference: Record<'female' | 'male', Rig>;
  beforeAll(() => {
    const files = readSourceFiles(loadWheel('.cache/anny'), SET_TARGET_FILES);
    heads = HEAD_SET.map((s) => build(files, s));
    // Today's bundled heads (HEADS: male, female) are the set's <sex>-young-caucasian.
    const ref = (sex: 'female' | 'male') => heads.find((h) => h.id === ALIASES[sex])!.rig;
    reference = { female: ref('female'), male: ref('male') };
  }, 300_000);

  it('builds the 12 identities', () => {
    expect(heads.map((h) => h.id).sort()).toEqual(
      ['female', 'male']
        .flatMap((s) =>
          ['young', 'old'].flatMap((a) => ['african', 'asian', 'caucasian'].map((c) => `${s}-${a}-${c}`)),
        )
        .sort(),
    );
  });

  it('puts every anchor within its tolerance of the bundled same-sex head’s hm08 vertex', () => {
    const worst = new Map<FeatureName, number>();
    for (const h of heads) {
      const ref = reference[h.sex];
      for (const a of h.rig.anchors) {
        const hm = ref.anchors.find((r) => r.feature === a.feature)!.hm08Vertex;
        const d = a.hm08Vertex === hm ? 0 : dist(a.position, hm08Position(h.head, hm));
        worst.set(a.feature, Math.max(worst.get(a.feature) ?? 0, d));
        expect(
          d,
          `${h.id} ${a.feature}: hm08 ${a.hm08Vertex}, ${(d * 1000).toFixed(1)} mm from hm08 ${hm}`,
        ).toBeLessThanOrEqual(ANCHOR_TOLERANCE(a.feature));
      }
    }
    // The bundled heads are their own reference: distance 0 by construction, so the check above bites on
    // the other ten; at least one anchor there is on another vertex (the rules found it, not the index).
    expect([...worst.values()].some((d) => d > 0)).toBe(true);
    if (process.env['EMOFACE_ANCHOR_TABLE'])
      console.log([...worst].map(([f, d]) => `${f} ${(d * 1000).toFixed(1)}`).join('\n'));
  });

  it('keeps every anchor on the front of the skin and mirrors left and right', () => {
    for (const h of heads) {
      const P = h.head.skin.positions;
      for (const a of h.rig.anchors) {
        // The lip corners sit in the commissure, which the lips and cheek hide from the front.
        if (!a.feature.startsWith('LipCorner')) {
          const hit = castFromFront(P, h.head.skin.indices, a.position[0], a.position[1]);
          expect(hit, `${h.id} ${a.feature}`).not.toBeNull();
          expect(hit!.point[2] - a.position[2], `${h.id} ${a.feature}: skin in front of it`).toBeLessThan(
            FRONT_TOLERANCE(a.feature),
          );
        }
        if (a.feature.endsWith('Left')) {
          const b = h.rig.anchors.find((x) => x.feature === a.feature.replace(/Left$/, 'Right'))!;
          const mirrored = dist([-a.position[0], a.position[1], a.position[2]], b.position);
          expect(
            mirrored,
            `${h.id} ${a.feature}: its right twin is ${(mirrored * 1000).toFixed(2)} mm off the mirror image`,
          ).toBeLessThan(MIRROR_TOLERANCE(a.feature));
        }
      }
    }
  });

  it('has the rig editor’s autoPlace land on the same landmarks (the committed glb, as the editor opens it)', async () => {
    const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
    const table: string[] = [];
    const worst = new Map<FeatureName, number>();
    for (const h of heads) {
      const path = `public/heads/${h.file}.glb`;
      if (!existsSync(path)) continue;
      const source = readHead(await io.readBinary(new Uint8Array(readFileSync(path))));
      const placed = autoPlace(weldPrimitives(source.primitives), { eyes: eyeCentres(source) });
      const ref = reference[h.sex];
      const row: string[] = [];
      for (const f of FEATURES) {
        const hm = ref.anchors.find((r) => r.feature === f)!.hm08Vertex;
        const d = dist(placed.anchors[f], hm08Position(h.head, hm));
        worst.set(f, Math.max(worst.get(f) ?? 0, d));
        row.push((d * 1000).toFixed(1));
        expect(d, `${h.id} ${f}: autoPlace ${(d * 1000).toFixed(1)} mm from hm08 ${hm}`).toBeLessThanOrEqual(
          AUTO_LANDMARK_TOLERANCE(f),
        );
      }
      table.push(`| ${h.id} | ${row.join(' | ')} |`);
    }
    expect(table.length).toBeGreaterThanOrEqual(2);
    if (process.env['EMOFACE_ANCHOR_TABLE'])
      console.log(
        [
          `| head | ${FEATURES.join(' | ')} |`,
          ...table,
          `worst: ${[...worst].map(([f, d]) => `${f} ${(d * 1000).toFixed(1)}`).join(', ')}`,
        ].join('\n'),
      );
  }, 120_000);
});
