/**
 * Expression wrinkle height maps, generated (CC0 by construction): one height field per wrinkle region
 * of src/engine/wrinkles.ts, placed on the head by its anchors, in the skin uv window (skin-uv.ts). The
 * skin shader blends them by the regions' weights every frame and derives the normal from the blended
 * height, so the creases deepen with their features and vanish at neutral.
 *
 * Heights are in units of {@link WRINKLE_HEIGHT_M}, in [−1, 1] (creases negative, the skin bulging
 * between them positive). Patterns are mirror-symmetric in layout with seeded breaks and depths, so the
 * two sides are not identical.
 */
import { hash01, noise1, noise2 } from './noise.js';
import { texelMetres } from './skin-uv.js';

/** Full-scale height of the wrinkle maps (m): a texel value of ±1 is ±this. */
export const WRINKLE_HEIGHT_M = 0.0006;

/** Face landmarks in window metres `[s, t]` (s > 0 the character's left, t > 0 down); left side given. */
export interface FaceLandmarks {
  readonly browInner: readonly [number, number];
  readonly browOuter: readonly [number, number];
  readonly eye: readonly [number, number];
  /** Lateral eye corner (outer canthus). */
  readonly canthus: readonly [number, number];
  readonly lidLower: readonly [number, number];
  readonly nostrils: readonly [number, number];
  readonly lipCorner: readonly [number, number];
  readonly lipUpper: readonly [number, number];
  readonly lipLower: readonly [number, number];
  readonly cheek: readonly [number, number];
  readonly jaw: readonly [number, number];
}

type P2 = readonly [number, number];

/** A crease across distance `d` (m) of width `sigma` (m): −1 at its floor, small bulges either side. */
function crease(d: number, sigma: number): number {
  const a = d / sigma;
  const b = (Math.abs(d) - 2.2 * sigma) / (1.3 * sigma);
  return -Math.exp(-a * a) + 0.25 * Math.exp(-b * b);
}

/** Distance from p to segment ab, and the position along it (0…1). */
function segment(p: P2, a: P2, b: P2): { d: number; along: number; side: number } {
  const ex = b[0] - a[0],
    ey = b[1] - a[1];
  const len2 = ex * ex + ey * ey || 1e-12;
  const along = Math.min(1, Math.max(0, ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / len2));
  const dx = p[0] - a[0] - along * ex,
    dy = p[1] - a[1] - along * ey;
  return { d: Math.hypot(dx, dy), along, side: Math.sign(ex * (p[1] - a[1]) - ey * (p[0] - a[0])) };
}

/** 0 outside [a, b], 1 inside, with smooth ramps of width `f` inside the ends. */
function window1(x: number, a: number, b: number, f: number): number {
  const r = (t: number) => (t <= 0 ? 0 : t >= 1 ? 1 : t * t * (3 - 2 * t));
  return r((x - a) / f) * r((b - x) / f);
}

/** A line of crease that tapers at both ends and breaks up along its length (seeded). */
function line(p: P2, a: P2, b: P2, sigma: number, depth: number, seed: number): number {
  const { d, along } = segment(p, a, b);
  if (d > 5 * sigma) return 0;
  const taper = Math.sin(Math.PI * along) ** 0.7;
  const breaks = 0.55 + 0.45 * noise1(along * 5, seed);
  return depth * taper * breaks * crease(d, sigma);
}

/** Horizontal forehead lines above the brows, following their arch. */
function forehead(p: P2, m: FaceLandmarks, seed: number): number {
  const s = Math.abs(p[0]);
  const reach = m.browOuter[0] + 0.006;
  const arch = (x: number) => m.browInner[1] + (m.browOuter[1] - m.browInner[1]) * Math.min(1, x / reach);
  const base = arch(s) - 0.011; // first line 11 mm above the brow
  let h = 0;
  for (let k = 0; k < 4; k++) {
    const t = base - k * 0.0085 + 0.0012 * Math.sin(p[0] * 55 + 1.7 * k);
    const d = p[1] - t;
    if (Math.abs(d) > 0.004) continue;
    const along = window1(p[0], -reach + 0.004 * k, reach - 0.004 * k, 0.012);
    const breaks = 0.45 + 0.55 * noise1(p[0] * 160 + 17 * k, seed + k);
    h += (1 - 0.12 * k) * along * breaks * crease(d, 0.0009);
  }
  return h;
}

/** Vertical furrows between the brows (corrugator), from the brows' inner ends down to the nose root. */
function glabella(p: P2, m: FaceLandmarks, seed: number): number {
  const t0 = m.browInner[1];
  const side = p[0] >= 0 ? 1 : -1;
  let h = 0;
  for (let k = 0; k < 2; k++) {
    const s0 = 0.005 + 0.0045 * k;
    const top: P2 = [side * (s0 + 0.002), t0 - 0.011 + 0.004 * k];
    const bottom: P2 = [side * (s0 - 0.0015), t0 + 0.013 - 0.004 * k];
    h += line(p, top, bottom, 0.0017 - 0.0004 * k, k === 0 ? 1 : 0.65, seed + 7 * k + (side > 0 ? 0 : 3));
  }
  return h;
}

/** Oblique "bunny lines" on the sides of the nose root and a crease across its bridge. */
function noseRoot(p: P2, m: FaceLandmarks, seed: number): number {
  const side = p[0] >= 0 ? 1 : -1;
  const t0 = m.eye[1] + 0.004;
  let h = 0;
  for (let k = 0; k < 4; k++) {
    const a: P2 = [side * 0.0035, t0 + 0.0042 * k];
    const b: P2 = [side * (0.0035 + 0.011 * Math.cos(0.5)), t0 + 0.0042 * k + 0.011 * Math.sin(0.5)];
    h += line(p, a, b, 0.0007, 1 - 0.15 * k, seed + k + (side > 0 ? 0 : 11));
  }
  const bridge = window1(p[0], -0.008, 0.008, 0.004) * crease(p[1] - (m.eye[1] - 0.001), 0.0008);
  return h + 0.8 * bridge;
}

/** The nasolabial fold: a crease from the nose wing past the lip corner, the cheek bulging above it. */
function nasolabial(p: P2, m: FaceLandmarks, _seed: number): number {
  const q: P2 = [Math.abs(p[0]), p[1]];
  const c = Math.abs(m.lipCorner[0]);
  const ala: P2 = [c * 0.68, m.nostrils[1] - 0.011];
  const mid: P2 = [c + 0.005, m.lipCorner[1] - 0.005];
  const end: P2 = [c + 0.007, m.lipCorner[1] + 0.012];
  // Distance to the two-segment polyline; the side (cheek = lateral/upper) from the nearer segment.
  const s1 = segment(q, ala, mid),
    s2 = segment(q, mid, end);
  const near = s1.d < s2.d ? s1 : s2;
  const along = near === s1 ? 0.5 * s1.along : 0.5 + 0.5 * s2.along;
  const taper = Math.sin(Math.PI * Math.min(1, 0.2 + 0.8 * along)) ** 0.5;
  const cheekSide = near.side < 0 ? 1 : 0; // the segments run down and out: the lateral side is negative
  const bulge = cheekSide * Math.exp(-(((near.d - 0.004) / 0.0035) ** 2));
  return taper * (crease(near.d, 0.0015) + 0.8 * bulge);
}

/** Crow's feet fanning from the outer eye corner, and the lower-lid bulge with the crease below it. */
function eyeCreases(p: P2, m: FaceLandmarks, seed: number): number {
  const side = p[0] >= 0 ? 1 : -1;
  const q: P2 = [Math.abs(p[0]), p[1]];
  let h = 0;
  const angles = [-0.7, -0.35, -0.05, 0.3, 0.6];
  angles.forEach((a, k) => {
    const len = 0.011 + 0.008 * hash01(k, side, seed);
    const start: P2 = [m.canthus[0] + 0.004, m.canthus[1] + 0.002 * Math.sin(a)];
    const end: P2 = [start[0] + len * Math.cos(a), start[1] + len * Math.sin(a)];
    h += line(q, start, end, 0.0007, 0.8 + 0.2 * hash01(k, 9 + side, seed), seed + 31 * k + side);
  });
  // Lower lid: a bulge just under the lid margin and an arc-shaped crease under it.
  const ds = q[0] - m.lidLower[0];
  const lidLine = m.lidLower[1] + 0.0035 - 14 * ds * ds;
  const across = window1(ds, -0.013, 0.016, 0.006);
  const bulge = across * Math.exp(-(((q[1] - lidLine) / 0.0028) ** 2));
  const fold = across * crease(q[1] - (lidLine + 0.0055), 0.001);
  return h + 0.6 * bulge + 0.8 * fold;
}

/** Chin dimpling (peau d'orange) over the mentalis and a deeper mentolabial crease above it. */
function chin(p: P2, m: FaceLandmarks, seed: number): number {
  const centre: P2 = [0, (m.lipLower[1] + m.jaw[1]) / 2 + 0.002];
  const rs = 0.015,
    rt = Math.max(0.007, (m.jaw[1] - m.lipLower[1]) / 2 - 0.003);
  const e = ((p[0] - centre[0]) / rs) ** 2 + ((p[1] - centre[1]) / rt) ** 2;
  let h = 0;
  if (e < 1.6) {
    const mask = Math.exp(-2 * e * e);
    const dimples = noise2(p[0] / 0.0025, p[1] / 0.0025, seed) - 0.5;
    const fine = noise2(p[0] / 0.0012, p[1] / 0.0012, seed + 5) - 0.5;
    h += mask * (1.4 * dimples + 0.35 * fine);
  }
  const sulcus = window1(p[0], -0.014, 0.014, 0.007) * crease(p[1] - (m.lipLower[1] + 0.008), 0.0016);
  return h + 0.7 * sulcus;
}

/** The wrinkle regions' height functions, in src/engine/wrinkles.ts WRINKLE_REGIONS order. */
type Height = (p: P2, m: FaceLandmarks, seed: number) => number;
const REGIONS: readonly Height[] = [forehead, glabella, noseRoot, nasolabial, eyeCreases, chin];

/**
 * Where two regions share a channel: R holds the forehead above `splitT` and the chin below it; G the
 * glabella within `splitS` of the midline and the eye creases beyond it (window metres). The regions of
 * a shared channel are far apart, so one map of 4 channels holds all 6 (half the texture reads).
 */
export function wrinkleSplit(m: FaceLandmarks): { splitT: number; splitS: number } {
  return { splitT: m.nostrils[1], splitS: 0.019 };
}

/**
 * The RGBA wrinkle map (n × n, 8 bits, 128 = flat): R = forehead | chin, G = glabella | eyeCreases
 * (split by {@link wrinkleSplit}), B = noseRoot, A = nasolabial. Row j is v = v0 + (j + 0.5)/n · size
 * (glTF: no flip).
 */
export function wrinkleMap(m: FaceLandmarks, n: number, seed: number): Uint8Array {
  const out = new Uint8Array(4 * n * n);
  const enc = (h: number) => Math.round(128 + 127 * Math.max(-1, Math.min(1, h)));
  const { splitT, splitS } = wrinkleSplit(m);
  const [fh, gl, nr, nl, ec, ch] = REGIONS as [Height, Height, Height, Height, Height, Height];
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) {
      const p = texelMetres(i, j, n);
      const k = 4 * (j * n + i);
      out[k] = enc(p[1] < splitT ? fh(p, m, seed) : ch(p, m, seed + 5000));
      out[k + 1] = enc(Math.abs(p[0]) < splitS ? gl(p, m, seed + 1000) : ec(p, m, seed + 4000));
      out[k + 2] = enc(nr(p, m, seed + 2000));
      out[k + 3] = enc(nl(p, m, seed + 3000));
    }
  return out;
}
