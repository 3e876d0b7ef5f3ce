/**
 * Eyeballs: a sphere (sclera) with a cornea bulge in front, iris and pupil as vertex colours on rings
 * placed exactly at the colour edges so they stay crisp. Built in the eye's own frame: origin at the
 * eyeball centre, looking along +z, so rotating the node is gaze.
 */

/** Linear-RGB colour. */
export type Rgb = readonly [number, number, number];

/** Eye geometry with vertex colours. */
export interface EyeMesh {
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  readonly colors: Float32Array;
  readonly indices: Uint16Array;
}

/** Colours and sizes of one eye. */
export interface EyeStyle {
  /** Sclera radius (m). */
  readonly radius: number;
  /** Cornea apex distance from the centre (m). */
  readonly corneaRadius: number;
  /** Iris radius (m), measured across the front. */
  readonly irisRadius: number;
  /** Pupil radius (m). */
  readonly pupilRadius: number;
  readonly iris: Rgb;
  readonly irisInner: Rgb;
  readonly sclera: Rgb;
  /**
   * Baked shading of the sclera, 0…1 (default 0): how much darker and redder it gets towards the eye
   * corners (polar angle beyond the iris) and under the upper lid, where the socket and the lid shade it.
   */
  readonly scleraShade?: number;
}

/** The sclera's colour at polar angle `a` from the front and azimuth `phi` (0 = +x, π/2 = up). */
function scleraAt(style: EyeStyle, aIris: number, a: number, phi: number): Rgb {
  const k = style.scleraShade ?? 0;
  if (k === 0) return style.sclera;
  // The visible sclera lies between the limbus and about 60° from the front; the socket shades it
  // more the farther it is from the cornea.
  const t = Math.min(1, Math.max(0, (a - aIris * 1.05) / (1.05 - aIris)));
  const side = t * t * (3 - 2 * t);
  const top = Math.max(0, Math.sin(phi)) ** 2 * Math.min(1, Math.max(0, (a - aIris * 0.6) / aIris));
  const dark = 1 - k * (0.45 * side + 0.3 * top);
  const red = k * 0.5 * side;
  const c = style.sclera;
  return [c[0] * dark * (1 + 0.15 * red), c[1] * dark * (1 - 0.1 * red), c[2] * dark * (1 - 0.15 * red)];
}

const SEGMENTS = 40;

/** sRGB (0…1) → linear. */
export function srgbToLinear(c: Rgb): Rgb {
  const f = (v: number) => (v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4);
  return [f(c[0]), f(c[1]), f(c[2])];
}

/** Builds one eyeball. */
export function buildEye(style: EyeStyle): EyeMesh {
  const aPupil = Math.asin(style.pupilRadius / style.radius);
  const aIris = Math.asin(style.irisRadius / style.radius);
  const aCornea = aIris * 1.08;
  // Polar angle from the front (+z) of each ring, with the colour at that ring. Rings repeat at colour
  // edges (two rings at almost the same angle) to keep the edges sharp.
  const black: Rgb = [0.005, 0.005, 0.005];
  const limbus: Rgb = [style.iris[0] * 0.35, style.iris[1] * 0.35, style.iris[2] * 0.35];
  const rings: [number, Rgb | null][] = [
    [0, black],
    [aPupil * 0.98, black],
    [aPupil * 1.02, style.irisInner],
    [aPupil + (aIris - aPupil) * 0.45, style.iris],
    [aIris * 0.93, style.iris],
    [aIris * 0.985, limbus],
    [aIris * 1.02, null],
  ];
  // Sclera rings (null: coloured per vertex by scleraAt).
  for (let k = 1; k <= 14; k++) {
    const a = aIris * 1.02 + ((Math.PI - aIris * 1.02) * k) / 14;
    rings.push([a, null]);
  }
  const radiusAt = (a: number) => {
    if (a >= aCornea) return style.radius;
    const t = Math.cos((a / aCornea) * (Math.PI / 2));
    return style.radius + (style.corneaRadius - style.radius) * t * t;
  };
  const pos: number[] = [],
    nrm: number[] = [],
    col: number[] = [],
    idx: number[] = [];
  rings.forEach(([a, c], i) => {
    const count = i === 0 || i === rings.length - 1 ? 1 : SEGMENTS;
    const r = radiusAt(a);
    for (let s = 0; s < count; s++) {
      const phi = (2 * Math.PI * s) / SEGMENTS;
      const dir = [Math.sin(a) * Math.cos(phi), Math.sin(a) * Math.sin(phi), Math.cos(a)];
      pos.push(dir[0]! * r, dir[1]! * r, dir[2]! * r);
      nrm.push(dir[0]!, dir[1]!, dir[2]!);
      col.push(...(c ?? scleraAt(style, aIris, a, phi)));
    }
  });
  // Triangles: pole fans at both ends, quads between rings.
  const ringStart = (i: number) => (i === 0 ? 0 : 1 + (i - 1) * SEGMENTS);
  const last = rings.length - 1;
  for (let s = 0; s < SEGMENTS; s++) {
    const s1 = (s + 1) % SEGMENTS;
    idx.push(0, ringStart(1) + s, ringStart(1) + s1);
    for (let i = 1; i < last - 1; i++) {
      const a = ringStart(i),
        b = ringStart(i + 1);
      idx.push(a + s, b + s, b + s1, a + s, b + s1, a + s1);
    }
    idx.push(ringStart(last - 1) + s, ringStart(last), ringStart(last - 1) + s1);
  }
  return {
    positions: Float32Array.from(pos),
    normals: Float32Array.from(nrm),
    colors: Float32Array.from(col),
    indices: Uint16Array.from(idx),
  };
}
