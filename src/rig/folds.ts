/**
 * Fold-over counts of a deformed skin: which triangles flip (their normal turns more than 90° from the
 * neutral one), and which of them lie in the glabella between the two inner-brow anchors, where Table 1
 * itself forces a fold at high gains (angry and disgusted carry each inner brow 31 mm towards the
 * midline at 2.4, from about 16 mm off it: the two anchors pass each other above a gain of about 1.23).
 * Shared by the heads' tests and the fold probe (scripts/fold-probe.ts). Pure: no three.js, no DOM.
 */

/** Inputs of {@link foldedTriangles}. */
export interface FoldInput {
  /** Neutral positions, xyz per vertex (m). */
  readonly positions: ArrayLike<number>;
  /** Triangle vertex indices. */
  readonly indices: ArrayLike<number>;
  /** Displacement per unit gain, xyz per vertex (m). */
  readonly delta: ArrayLike<number>;
  /** Gain the displacement is scaled by. */
  readonly gain: number;
}

function normal(
  P: ArrayLike<number>,
  D: ArrayLike<number> | null,
  s: number,
  I: ArrayLike<number>,
  t: number,
) {
  const p = (k: number, d: number) => P[3 * I[t + k]! + d]! + (D ? s * D[3 * I[t + k]! + d]! : 0);
  const u0 = p(1, 0) - p(0, 0),
    u1 = p(1, 1) - p(0, 1),
    u2 = p(1, 2) - p(0, 2);
  const w0 = p(2, 0) - p(0, 0),
    w1 = p(2, 1) - p(0, 1),
    w2 = p(2, 2) - p(0, 2);
  return [u1 * w2 - u2 * w1, u2 * w0 - u0 * w2, u0 * w1 - u1 * w0] as const;
}

/** Per triangle (index / 3), true where the deformed triangle's normal points against its neutral one. */
export function foldedTriangles(input: FoldInput): boolean[] {
  const { positions: P, indices: I, delta: D, gain } = input;
  const out: boolean[] = [];
  for (let t = 0; t + 2 < I.length; t += 3) {
    const a = normal(P, null, 0, I, t),
      b = normal(P, D, gain, I, t);
    out.push(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < 0);
  }
  return out;
}

/** Inputs of {@link glabellaZone}. */
export interface GlabellaInput {
  readonly positions: ArrayLike<number>;
  readonly indices: ArrayLike<number>;
  /** Neutral positions of the BrowInnerLeft and BrowInnerRight anchors (m). */
  readonly anchors: readonly [left: ArrayLike<number>, right: ArrayLike<number>];
  /** Half height of the brow band about the anchors' mean y (m); default {@link GLABELLA_BAND}. */
  readonly band?: number;
}

/**
 * Half height of the forced glabella fold's band (m): 25 mm above and below the inner-brow anchors,
 * which at 2.4 Table 1 carries 29 mm down (angry) and 14 mm up (afraid); on the bundled heads this
 * reaches from mid-forehead to the nose root between the medial canthi.
 */
export const GLABELLA_BAND = 0.025;

/**
 * How far inside each edge of the zone a vertex must be (m): 2 µm. The MakeHuman vertices and the anchors
 * lie on a grid of a few µm, so some vertices sit exactly on an edge (the anchor vertices on the x edges;
 * on male-old-caucasian two on the band's lower edge), where a head file's float32 positions and its rig
 * JSON's anchors (rounded to 1 µm) would decide at random against the fold probe's float64; the nearest
 * other vertices are ≥ 5.8 µm from an edge on the twelve heads. The face's edges are ≈ 1 mm.
 */
export const GLABELLA_TOLERANCE = 2e-6;

/**
 * The forced glabella fold's zone, per triangle: true where each of its three vertices lies, on the
 * neutral head, strictly between the two inner-brow anchors' x (the strip the anchors cross when Table 1
 * carries them past each other) and within `band` of their mean y, on the front of the face (z above
 * the anchors' mean z − `band`, so the back of the head is not counted); each by more than
 * {@link GLABELLA_TOLERANCE}.
 */
export function glabellaZone(input: GlabellaInput): boolean[] {
  const { positions: P, indices: I, anchors } = input;
  const band = input.band ?? GLABELLA_BAND;
  const [l, r] = anchors;
  const tol = GLABELLA_TOLERANCE;
  const lo = Math.min(l[0]!, r[0]!) + tol,
    hi = Math.max(l[0]!, r[0]!) - tol;
  const y0 = (l[1]! + r[1]!) / 2,
    z0 = (l[2]! + r[2]!) / 2;
  const inside = (v: number) => {
    const x = P[3 * v]!;
    return x > lo && x < hi && Math.abs(P[3 * v + 1]! - y0) < band - tol && P[3 * v + 2]! > z0 - band + tol;
  };
  const out: boolean[] = [];
  for (let t = 0; t + 2 < I.length; t += 3) out.push(inside(I[t]!) && inside(I[t + 1]!) && inside(I[t + 2]!));
  return out;
}

/** Fold-over shares of one deformation: of all triangles, and split by a zone (the glabella's). */
export interface FoldCount {
  /** Triangles counted. */
  readonly triangles: number;
  /** Flipped triangles, all. */
  readonly folded: number;
  /** Flipped triangles inside the zone. */
  readonly inZone: number;
  /** folded / triangles. */
  readonly total: number;
  /** (folded − inZone) / triangles: the share outside the zone. */
  readonly outside: number;
}

/** Counts flipped triangles, all and inside `zone` (per triangle; default none). */
export function countFolds(folded: readonly boolean[], zone?: readonly boolean[]): FoldCount {
  let f = 0,
    z = 0;
  folded.forEach((x, t) => {
    if (!x) return;
    f++;
    if (zone?.[t]) z++;
  });
  const n = folded.length;
  return { triangles: n, folded: f, inZone: z, total: f / n, outside: (f - z) / n };
}
