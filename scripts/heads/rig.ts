/**
 * Step 1 of the paper, "feature instrumentation", for the MakeHuman heads: the 18 anchors found on the
 * neutral skin from the CC0 data, and their weighted vertex regions (weights in [0, 1]). The region
 * maths is the rig library's (src/rig/: `BUNDLED_REGIONS`, `geodesicWeights`, `disjointLids`); what is
 * MakeHuman-specific stays here: the landmarks and the CC0 bone masks.
 *
 * Method (see docs/heads.md):
 * - Geodesic regions: weight = peak × (1 − (d/R)²)² where d is the distance along the skin from the
 *   anchor vertex (Dijkstra over mesh edges) and R the region radius. The walk is confined to one side
 *   of the mouth for the lip anchors: "lower face" is where the CC0 skin weights of the `jaw` bone and
 *   its descendants sum to ≥ 0.5, so upper- and lower-lip regions cannot overlap.
 * - Brows, cheeks, nostrils and lip corners fade to 0 over the eyelids (their weight is multiplied by
 *   1 − smoothstep(0, 0.5, CC0 lid weight)), so they never push the lid margins into the eyeballs; the
 *   inner brows also fade to 0 at the midline.
 * - Eyelids use the CC0 orbicularis03 (upper) and orbicularis04 (lower) weights made disjoint:
 *   upper = max(0, w03 − w04) / max, lower = max(0, w04 − w03) / max.
 * - The jaw uses the summed jaw-hierarchy weight / 0.75, clamped to 1; lower teeth and tongue get 1.
 * - Then regions with `smoothRounds` (src/rig/params.ts BUNDLED_REGIONS) are Laplacian-smoothed with
 *   their anchor vertex pinned (src/rig/smooth.ts), so they meet their neighbours without steep weight
 *   gradients (fewer fold-overs at 2.4).
 * - The cheeks do not fade over the lids: their column ramp (`lidShare`, src/rig/cheek.ts) caps them so
 *   that the skin up to the lower-lid margin is squeezed evenly when the cheek rises with the lid; the
 *   lids are computed first (the cheeks need the lower lid's weights). The cheeks and lids are then
 *   fitted to Table 1's largest moves at 2.4 (`fitMoves`, src/rig/cheek.ts `fitRegion`) so that those
 *   moves turn no skin triangle over; every anchor keeps its weight.
 */
import { FEATURES, type FeatureName } from '../../src/engine/index.js';
import { cleanWeight } from '../../src/rig/falloff.js';
import { adjacency, castFromFront, type Adjacency } from '../../src/rig/geometry.js';
import { disjointLids, rotateLids, type LidOpening, type LidWeights } from '../../src/rig/lids.js';
import { BUNDLED_REGIONS, type RegionSettings } from '../../src/rig/params.js';
import { finishRegion, geodesicWeights, sideOf } from '../../src/rig/weights.js';
import { lidFade, midlineFactor, smoothstep } from '../../src/rig/falloff.js';
import { bandFade, broadField, type Coupling } from '../../src/rig/response.js';
import { fitRegion, fitTogether, lidColumnCap } from '../../src/rig/cheek.js';
import type { HeadBase, Part } from './base.js';

/** One placed anchor. */
export interface Anchor {
  readonly feature: FeatureName;
  /** Skin vertex the anchor sits on (index in the skin primitive). */
  readonly skinVertex: number;
  /** hm08 vertex index of that vertex. */
  readonly hm08Vertex: number;
  /** Anchor position on the neutral mesh (m, head frame). */
  readonly position: readonly [number, number, number];
  readonly params: RegionSettings;
  /** Weight per skin vertex. */
  readonly skinWeights: Float32Array;
  /** Weight per lower-teeth and tongue vertex (Jaw only; zero elsewhere). */
  readonly lowerTeethWeights: Float32Array;
  readonly tongueWeights: Float32Array;
  /** Couplings beyond weight × axis (src/rig/response.ts); empty for most features. */
  readonly couplings: readonly Coupling[];
}

/** The rig of one head. */
export interface Rig {
  readonly anchors: readonly Anchor[];
  /** Disjoint eyelid weights per skin vertex, per eye (used by the anchors and the blink targets). */
  readonly lids: LidWeights;
  readonly adjacency: Adjacency;
}

function argBest(n: number, score: (v: number) => number): number {
  let best = -1,
    bestScore = -Infinity;
  for (let v = 0; v < n; v++) {
    const s = score(v);
    if (s > bestScore) {
      bestScore = s;
      best = v;
    }
  }
  if (best < 0 || !Number.isFinite(bestScore)) throw new Error('landmark search found no vertex');
  return best;
}

/** Skin vertex nearest to where a ray from the front at (x, y) meets the skin. */
function frontVertex(skin: Part, x: number, y: number): number {
  const hit = castFromFront(skin.positions, skin.indices, x, y);
  if (!hit) throw new Error(`no skin in front at x=${x.toFixed(4)} y=${y.toFixed(4)} m`);
  const corners = [0, 1, 2].map((k) => skin.indices[3 * hit.triangle + k]!);
  const b = hit.bary;
  return corners[b[0] >= b[1] && b[0] >= b[2] ? 0 : b[1] >= b[2] ? 1 : 2]!;
}

/**
 * Disjoint, normalised eyelid weights per eye from the CC0 orbicularis03 (upper) / 04 (lower) weights
 * (src/rig/lids.ts `disjointLids`).
 */
export function lidWeights(head: HeadBase): LidWeights {
  return disjointLids(head.skin.positions, head.skinData.upperLid, head.skinData.lowerLid);
}

/**
 * Opens or closes the eyes of the neutral mesh to a natural resting aperture: upper-lid vertices rotate
 * up by `upper` × weight and lower-lid vertices down by `lower` × weight (negative: the other way)
 * about the horizontal axis through the eyeball centre. The bundled heads' openings are per head
 * (`HeadSpec.eyeOpening`, scripts/heads/head.ts): hm08's own lids differ between the macro targets.
 */
export function openEyes(head: HeadBase, opening: LidOpening): void {
  rotateLids(head.skin.positions, lidWeights(head), head.eyeCentres, opening);
}

/**
 * How a lip corner's move shapes the lips and cheek beyond weight × axis (src/rig/response.ts), per m of
 * corner move: pulled outward, the upper lip rises (`upperLift`) and rolls out (`roll`, on the red of
 * the lip) and the lower lip drops (`lowerDrop`), so a broad smile parts the lips and shows the upper
 * teeth, and a corner pulled inward presses them; pulled up, the lips part a little more (`part`: the
 * upper lip up, the lower down; pulled down, they close) and the cheek above the corner bunches forward
 * (`cheekBunch`). Up or down and forward or back, the skin beside the mouth follows further out: the
 * region stretched to R·(1 + `riseStretch`) straight outward (src/rig/weights.ts `lateralDistance`), less
 * the region itself (`rise`), so joy's 17 mm rise and 12 mm pull back spread over the cheek. Fields: broad
 * falloffs of `radius` (lips, within ~2 cm of the corner's height) and `cheekRadius` (cheek, above the
 * corner), × (1 − the corner's own weight), and `rise`, all 0 at the corner, so the corner itself moves
 * exactly its Table 1 displacement. Sideways (x only) the corner's weight fades to 0 at the midline over
 * `midline` (m).
 */
export const LIP_COUPLING = Object.freeze({
  radius: 0.05,
  cheekRadius: 0.04,
  upperLift: 0.5,
  lowerDrop: 0.3,
  roll: 0.2,
  cheekBunch: 0.3,
  part: 0.12,
  midline: 0.02,
  riseStretch: 0.8,
});

/** The CC0 lips mask value (0…1) a vertex needs to be a lip-corner candidate. */
export const LIP_CORNER_MASK = 0.7;

/**
 * Horizontal distance from the lid anchor (m) over which the lids' weights fade to 0 towards the eye
 * corners: 1 within the first, 0 beyond the second.
 */
export const CANTHUS_FADE: readonly [number, number] = [0.006, 0.016];

/**
 * Places the 18 anchors and computes their regions on the neutral head.
 * @param regions the region parameters (default the bundled heads' `BUNDLED_REGIONS`; the fold probe
 *   tries others)
 */
export function buildRig(
  head: HeadBase,
  regions: Readonly<Record<FeatureName, RegionSettings>> = BUNDLED_REGIONS,
): Rig {
  const { skin, skinData } = head;
  const P = skin.positions;
  const n = skin.source.length;
  const adj = adjacency(n, skin.indices);
  const x = (v: number) => P[3 * v]!,
    y = (v: number) => P[3 * v + 1]!,
    z = (v: number) => P[3 * v + 2]!;
  const upperFace = (v: number) => skinData.jawInfluence[v]! < 0.5;
  const lipsMask = (v: number) => skinData.lips[v]! > 0.5;

  // Eyelids: disjoint, normalised CC0 weights, split per eye by the sign of x.
  const lids = lidWeights(head);
  const lidWeight = (v: number) => skinData.upperLid[v]! + skinData.lowerLid[v]!;

  // Landmarks.
  // Lip corners: the widest vertices of the red of the lips. The CC0 mask is not quite symmetric at the
  // corners (hm08 425 on the right has 0.55, its mirror 10403 0.64: both on the front of the lip, 5 mm
  // ahead of the commissure), so the corners use the mask's core (≥ 0.7): the commissure on both sides.
  const lipCore = (v: number) => skinData.lips[v]! >= LIP_CORNER_MASK;
  const cornerL = argBest(n, (v) => (lipCore(v) ? x(v) : -Infinity));
  const cornerR = argBest(n, (v) => (lipCore(v) ? -x(v) : -Infinity));
  const mouthY = (y(cornerL) + y(cornerR)) / 2;
  const lipVertex = (side: 1 | -1, upper: boolean) => {
    const cx = side > 0 ? x(cornerL) : x(cornerR);
    return argBest(n, (v) =>
      lipsMask(v) &&
      upperFace(v) === upper &&
      x(v) * side >= Math.abs(cx) * 0.35 &&
      x(v) * side <= Math.abs(cx) * 0.65
        ? z(v)
        : -Infinity,
    );
  };
  const midline = (v: number) => Math.abs(x(v)) < 1e-4;
  const chin = argBest(n, (v) => (midline(v) && !upperFace(v) && y(v) < mouthY - 0.025 ? z(v) : -Infinity));
  const noseTip = argBest(n, (v) => (midline(v) && y(v) > mouthY ? z(v) : -Infinity));
  // On the front surface: nothing of the skin in front of it (within 1 mm), seen along −z. Keeps the
  // profile searches off the inside of the nostrils (the septum of the african targets' wider noses).
  const onFront = (v: number) => {
    const hit = castFromFront(P, skin.indices, x(v), y(v));
    return hit !== null && hit.point[2] - z(v) < 0.001;
  };
  // Subnasale: the deepest point of the front midline profile between the nose tip and the upper lip.
  const subnasale = argBest(n, (v) =>
    midline(v) &&
    upperFace(v) &&
    y(v) < y(noseTip) - 0.005 &&
    y(v) > mouthY &&
    !lipsMask(v) &&
    z(v) > z(noseTip) - 0.02 &&
    onFront(v)
      ? -z(v)
      : -Infinity,
  );
  const eye = (side: 1 | -1) => (side > 0 ? head.eyeCentres.left : head.eyeCentres.right);
  // Lid anchors: the front lid-margin vertex nearest the eye's vertical midline among the strongly
  // weighted (≥ 0.8) lid vertices.
  const lidAnchor = (w: Float32Array, side: 1 | -1) =>
    argBest(n, (v) =>
      w[v]! >= 0.8 && z(v) > eye(side)[2] + 0.01 ? -Math.abs(x(v) - eye(side)[0]) : -Infinity,
    );
  const cheek = (side: 1 | -1) => frontVertex(skin, eye(side)[0] + side * 0.006, eye(side)[1] - 0.032);
  const browInner = (side: 1 | -1) => frontVertex(skin, eye(side)[0] - side * 0.013, eye(side)[1] + 0.021);
  const browOuter = (side: 1 | -1) => frontVertex(skin, eye(side)[0] + side * 0.017, eye(side)[1] + 0.021);

  const anchorVertex: Record<FeatureName, number> = {
    Jaw: chin,
    Nostrils: subnasale,
    LipLowerLeft: lipVertex(1, false),
    LipLowerRight: lipVertex(-1, false),
    LipUpperLeft: lipVertex(1, true),
    LipUpperRight: lipVertex(-1, true),
    LipCornerLeft: cornerL,
    LipCornerRight: cornerR,
    CheekLeft: cheek(1),
    CheekRight: cheek(-1),
    LidLowerLeft: lidAnchor(lids.lower.left, 1),
    LidLowerRight: lidAnchor(lids.lower.right, -1),
    LidUpperLeft: lidAnchor(lids.upper.left, 1),
    LidUpperRight: lidAnchor(lids.upper.right, -1),
    BrowInnerLeft: browInner(1),
    BrowInnerRight: browInner(-1),
    BrowOuterLeft: browOuter(1),
    BrowOuterRight: browOuter(-1),
  };

  const zeros = (k: number) => new Float32Array(k);
  const lipCouplings = (feature: FeatureName, a: number, w: Float32Array): Coupling[] => {
    const s = sideOf(feature);
    const level = y(a);
    const fadeLids = (v: number) => lidFade(lidWeight(v));
    const field = (allowed: (v: number) => boolean, radius: number, mask: (v: number) => number) =>
      broadField({ positions: P, adjacency: adj, anchor: a, weights: w, allowed, radius, mask });
    const up = field(upperFace, LIP_COUPLING.radius, (v) => fadeLids(v) * bandFade(y(v), level, 0.01, 0.024));
    const low = field(
      (v) => !upperFace(v),
      LIP_COUPLING.radius,
      (v) => bandFade(y(v), level, 0.008, 0.02),
    );
    const roll = Float32Array.from(up, (f, v) => f * Math.min(1, skinData.lips[v]! * 2));
    const cheek = field(
      upperFace,
      LIP_COUPLING.cheekRadius,
      (v) => fadeLids(v) * smoothstep(0.004, 0.016, y(v) - level),
    );
    const k = LIP_COUPLING;
    // Up, down, forward and back the corner's region reaches further outward (weights.ts
    // `lateralDistance`, R·(1 + riseStretch) straight out): the y and z columns get the stretched region's
    // extra weight, so joy's rise and pull back spread over the cheek beside the mouth instead of turning
    // it over at the nasolabial line; the x column, and so every pull inward or outward alone (anger,
    // surprise, disgust), keeps the plain region.
    const stretched = finishRegion(
      geodesicWeights(
        P,
        adj,
        a,
        () => true,
        { ...regions[feature], lateralStretch: k.riseStretch },
        s,
        (v) => lidWeight(v),
      ),
      adj,
      a,
      regions[feature],
    );
    const rise = Float32Array.from(stretched, (ws, v) => (v === a ? 0 : Math.max(0, ws - w[v]!)));
    // Sideways, the corner's own weight fades to 0 at the midline (the x column only), so corners pulled
    // inward press the lips instead of creasing the philtrum.
    const medial = Float32Array.from(w, (wv, v) => cleanWeight(wv * (1 - midlineFactor(x(v), s, k.midline))));
    return [
      { from: 0, to: 0, coefficient: -1, field: medial },
      { from: 0, to: 1, coefficient: s * k.upperLift, field: up },
      { from: 0, to: 1, coefficient: -s * k.lowerDrop, field: low },
      { from: 0, to: 2, coefficient: s * k.roll, field: roll },
      { from: 1, to: 1, coefficient: k.part, field: up },
      { from: 1, to: 1, coefficient: -k.part, field: low },
      { from: 1, to: 2, coefficient: k.cheekBunch, field: cheek },
      { from: 1, to: 1, coefficient: 1, field: rise },
      { from: 2, to: 2, coefficient: 1, field: rise },
    ];
  };
  const lidRegion = (feature: FeatureName) => {
    const params = regions[feature];
    const a = anchorVertex[feature];
    const side = feature.endsWith('Left') ? 'left' : 'right';
    const src = feature.startsWith('LidUpper') ? lids.upper[side] : lids.lower[side];
    // Towards the eye corners the lid moves less (the canthi stay put), so the lids do not shear the
    // skin there into folds; the mid-lid margin (the anchor) keeps its weight.
    const c = x(a);
    return Float32Array.from(src, (w, v) =>
      cleanWeight(params.peak * w * (1 - smoothstep(CANTHUS_FADE[0], CANTHUS_FADE[1], Math.abs(x(v) - c)))),
    );
  };
  // Every anchor keeps its weight in every region's fit (src/rig/cheek.ts `fitRegion`).
  const pinned = Object.values(anchorVertex);
  const fit = (w: Float32Array, feature: FeatureName, lowerLid: Float32Array | null = null) =>
    fitRegion(w, { positions: P, indices: skin.indices, pinned, region: regions[feature], lowerLid });
  // The lids' finished, fitted regions (the cheeks' column ramp and fit need the lower lids').
  const finishedLids = new Map<FeatureName, Float32Array>();
  const finishedLid = (feature: FeatureName) => {
    let w = finishedLids.get(feature);
    if (!w) {
      w = fit(finishRegion(lidRegion(feature), adj, anchorVertex[feature], regions[feature]), feature);
      finishedLids.set(feature, w);
    }
    return w;
  };
  const lowerLidOf = (feature: FeatureName) =>
    finishedLid(sideOf(feature) > 0 ? 'LidLowerLeft' : 'LidLowerRight');
  // The column ramp of a region with `lidShare` (the cheeks, src/rig/cheek.ts): against the finished
  // lower lid of its eye, whose margin is found on the lid's weights before the fade to the canthi.
  const columnCap = (feature: FeatureName, a: number) => {
    const share = regions[feature].lidShare;
    if (share === undefined) return null;
    return lidColumnCap({
      positions: P,
      anchor: a,
      lid: lowerLidOf(feature),
      marginOf: sideOf(feature) > 0 ? lids.lower.left : lids.lower.right,
      share,
    });
  };
  const anchors = FEATURES.map((feature): Anchor => {
    const params = regions[feature];
    const a = anchorVertex[feature];
    let skinWeights: Float32Array;
    let lowerTeethWeights = zeros(head.lowerTeeth.source.length);
    let tongueWeights = zeros(head.tongue.source.length);
    if (params.kind === 'jaw-bones') {
      skinWeights = Float32Array.from(skinData.jawInfluence, (w) => cleanWeight((params.peak * w) / 0.75));
      lowerTeethWeights = lowerTeethWeights.fill(params.peak);
      tongueWeights = tongueWeights.fill(params.peak);
    } else if (params.kind === 'lid-bones') {
      skinWeights = finishedLid(feature);
    } else {
      const allowed =
        params.side === 'upper'
          ? upperFace
          : params.side === 'lower'
            ? (v: number) => !upperFace(v)
            : () => true;
      const lidScale = params.lidFadeScale ?? 1;
      skinWeights = geodesicWeights(
        P,
        adj,
        a,
        allowed,
        params,
        sideOf(feature),
        (v) => lidScale * lidWeight(v),
      );
    }
    if (params.kind !== 'lid-bones') {
      skinWeights = finishRegion(skinWeights, adj, a, params, columnCap(feature, a));
      skinWeights = fit(skinWeights, feature, params.lidShare !== undefined ? lowerLidOf(feature) : null);
    }
    return {
      feature,
      skinVertex: a,
      hm08Vertex: skin.source[a]!,
      position: [x(a), y(a), z(a)],
      params,
      skinWeights,
      lowerTeethWeights,
      tongueWeights,
      couplings: feature.startsWith('LipCorner') ? lipCouplings(feature, a, skinWeights) : [],
    };
  });
  // Regions fitted together with the others (src/rig/cheek.ts `fitTogether`: the nostrils), after them.
  const others = Object.fromEntries(
    anchors.filter((an) => !an.params.fitTogether).map((an) => [an.feature, an.skinWeights]),
  );
  const fitted = anchors.map((an) =>
    an.params.fitTogether
      ? {
          ...an,
          skinWeights: fitTogether(an.skinWeights, {
            positions: P,
            indices: skin.indices,
            pinned,
            feature: an.feature,
            others,
          }),
        }
      : an,
  );
  return { anchors: fitted, lids, adjacency: adj };
}

/** The anchor nearest to skin vertex `v` of `positions` (m), and its distance (m): fold diagnostics. */
export function nearestAnchor(
  positions: ArrayLike<number>,
  anchors: readonly Anchor[],
  v: number,
): { feature: FeatureName; distance: number } {
  let best = anchors[0]!,
    bd = Infinity;
  for (const a of anchors) {
    const d = Math.hypot(
      positions[3 * v]! - a.position[0],
      positions[3 * v + 1]! - a.position[1],
      positions[3 * v + 2]! - a.position[2],
    );
    if (d < bd) [best, bd] = [a, d];
  }
  return { feature: best.feature, distance: bd };
}
