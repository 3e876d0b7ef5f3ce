/**
 * The ARKit retargeting core, pure maths in src/engine/ (linalg.ts, retarget.ts, arkit-anchors.ts,
 * arkit-fit.ts), the one implementation behind `npm run retarget`, the rig editor and the browser's
 * solve at load: known weights are recovered, bounds hold, rank-deficient avatars are reported, the
 * anchors are found where the shapes move most, and what is missing is named.
 */
import { describe, expect, it } from 'vitest';
import {
  ArkitAnchorError,
  BASIC_EXPRESSIONS,
  FEATURES,
  FIELD_LENGTH,
  FIT_GAIN,
  applyArkitMap,
  arkitName,
  createRng,
  defaultExpressions,
  fitArkitFace,
  locateArkitAnchors,
  solveRetarget,
  type ArkitFace,
} from '../../src/engine/index.js';
import { boundedLeastSquares, gram, symmetricEigen, times } from '../../src/engine/linalg.js';
import * as rigRetarget from '../../src/rig/retarget.js';
import * as rigFit from '../../src/rig/arkit-fit.js';

function randomMatrix(rows: number, cols: number, seed: number, scale = 1): Float64Array {
  const rng = createRng(seed);
  return Float64Array.from({ length: rows * cols }, () => scale * (2 * rng() - 1));
}

describe('symmetricEigen', () => {
  it('reconstructs a symmetric matrix from its eigenpairs', () => {
    const n = 12;
    const s = gram(randomMatrix(20, n, 3), 20, n);
    const { values, vectors } = symmetricEigen(s, n);
    for (let i = 0; i < n; i++)
      for (let j = 0; j < n; j++) {
        let r = 0;
        for (let e = 0; e < n; e++) r += vectors[i * n + e]! * values[e]! * vectors[j * n + e]!;
        expect(r).toBeCloseTo(s[i * n + j]!, 9);
      }
    for (let e = 1; e < n; e++) expect(values[e]!).toBeLessThanOrEqual(values[e - 1]!);
  });
});

describe('boundedLeastSquares', () => {
  it('recovers known weights inside the box exactly', () => {
    const rows = 54,
      cols = 40;
    const a = randomMatrix(rows, cols, 7, 0.01);
    const rng = createRng(11);
    const truth = Float64Array.from({ length: cols }, () => 0.05 + 0.9 * rng());
    const b = times(a, rows, cols, truth);
    const { x } = boundedLeastSquares(a, rows, cols, b);
    for (let k = 0; k < cols; k++) expect(x[k]).toBeCloseTo(truth[k]!, 5);
  });

  it('keeps every weight in [0, 1] and meets the optimality conditions when the target is out of reach', () => {
    const rows = 54,
      cols = 30;
    const a = randomMatrix(rows, cols, 5, 0.01);
    const rng = createRng(13);
    // Weights from −1 to 2: about half of them must clamp.
    const wanted = Float64Array.from({ length: cols }, () => -1 + 3 * rng());
    const b = times(a, rows, cols, wanted);
    const { x } = boundedLeastSquares(a, rows, cols, b);
    let clampedLow = 0,
      clampedHigh = 0;
    const r = times(a, rows, cols, x).map((v, i) => v - b[i]!);
    for (let k = 0; k < cols; k++) {
      expect(x[k]).toBeGreaterThanOrEqual(0);
      expect(x[k]).toBeLessThanOrEqual(1);
      let g = 0; // ∂/∂x_k of ½‖Ax − b‖²
      for (let i = 0; i < rows; i++) g += a[i * cols + k]! * r[i]!;
      if (x[k] === 0) {
        clampedLow++;
        expect(g).toBeGreaterThan(-1e-9);
      } else if (x[k] === 1) {
        clampedHigh++;
        expect(g).toBeLessThan(1e-9);
      } else expect(Math.abs(g)).toBeLessThan(1e-9);
    }
    expect(clampedLow).toBeGreaterThan(3);
    expect(clampedHigh).toBeGreaterThan(3);
  });
});

describe('solveRetarget', () => {
  const basics = BASIC_EXPRESSIONS.map((id) => ({ id, field: defaultExpressions.field(id) }));

  it('recovers the weights that made each expression, per unit intensity, with zero residual', () => {
    // A synthetic avatar of 30 shapes whose weights w_e (in [0, 1] at the fit gain) produce each
    // basic expression exactly: A is built so that A w_e = f_e.
    const n = 30;
    const rng = createRng(21);
    const truth = basics.map(() => Float64Array.from({ length: n }, () => 0.8 * rng()));
    // A = F Wᵀ (W Wᵀ)⁻¹-free construction: random A, then fields defined as A w / gain.
    const a = randomMatrix(FIELD_LENGTH, n, 22, 0.004);
    const train = truth.map((w, i) => ({
      id: basics[i]!.id,
      field: times(a, FIELD_LENGTH, n, w).map((v) => v / FIT_GAIN),
    }));
    // Plain least squares (no sparsity), so the exact weights are the optimum.
    const { map, rank, fits, stillShapes, unreachable } = solveRetarget(
      Array.from({ length: n }, (_, k) => `s${k}`),
      a,
      train,
      { sparsity: 0 },
    );
    expect(rank).toBe(n);
    expect(stillShapes).toEqual([]);
    expect(unreachable).toEqual([]);
    const w = new Float64Array(n);
    train.forEach((t, i) => {
      applyArkitMap(
        map,
        t.field.map((v) => v * FIT_GAIN),
        w,
      );
      for (let k = 0; k < n; k++) expect(w[k]).toBeCloseTo(truth[i]![k]!, 5);
      // Half the intensity: half the weights (the map is linear).
      applyArkitMap(
        map,
        t.field.map((v) => v * 1.2),
        w,
      );
      for (let k = 0; k < n; k++) expect(w[k]).toBeCloseTo(truth[i]![k]! / 2, 5);
    });
    for (const f of fits) expect(f.maxResidualMm).toBeLessThan(1e-3);
  });

  it('keeps blends of the training expressions inside [0, 1] at the fit gain, even when they cannot be reached', () => {
    const n = 16;
    const a = randomMatrix(FIELD_LENGTH, n, 31, 0.002); // small shapes: Table 1 at 2.4 is out of reach
    const { map, fits } = solveRetarget(
      Array.from({ length: n }, (_, k) => `s${k}`),
      a,
      basics,
    );
    const w = new Float64Array(n);
    const raw = new Float64Array(n);
    for (const [p, q] of [
      ['joy', 'surprised'],
      ['angry', 'sad'],
    ] as const) {
      const f = defaultExpressions
        .field(p)
        .map((v, i) => (FIT_GAIN * (v + defaultExpressions.field(q)[i]!)) / 2);
      applyArkitMap(map, f, w);
      // The unclamped product, so the bound is the map's and not the clamp's.
      for (let k = 0; k < n; k++) {
        let s = 0;
        for (let j = 0; j < FIELD_LENGTH; j++) s += map.matrix[k * FIELD_LENGTH + j]! * f[j]!;
        raw[k] = s;
      }
      for (let k = 0; k < n; k++) {
        expect(raw[k]).toBeGreaterThan(-1e-9);
        expect(raw[k]).toBeLessThan(1 + 1e-9);
      }
    }
    expect(fits.some((f) => f.saturated.length > 0)).toBe(true);
    expect(fits.every((f) => f.maxResidualMm > 0.1)).toBe(true);
  });

  it('reports a rank-deficient avatar: duplicate and still shapes, unreachable components', () => {
    const n = 10;
    const a = randomMatrix(FIELD_LENGTH, n, 41, 0.003);
    for (let r = 0; r < FIELD_LENGTH; r++) {
      a[r * n + 1] = a[r * n + 0]!; // s1 duplicates s0
      a[r * n + 9] = 0; // s9 moves nothing
    }
    for (let k = 0; k < n; k++) a[0 * n + k] = 0; // nothing moves Jaw.z (row 0)
    const { rank, stillShapes, unreachable } = solveRetarget(
      Array.from({ length: n }, (_, k) => `s${k}`),
      a,
      basics,
    );
    expect(rank).toBe(8);
    expect(stillShapes).toEqual(['s9']);
    expect(unreachable).toEqual(['Jaw.z']);
  });

  it('with sparsity, makes each expression of fewer shapes', () => {
    const n = 40;
    const a = randomMatrix(FIELD_LENGTH, n, 51, 0.004);
    const names = Array.from({ length: n }, (_, k) => `s${k}`);
    const used = (sparsity: number) => {
      const { map } = solveRetarget(names, a, basics, { sparsity });
      const w = new Float64Array(n);
      applyArkitMap(
        map,
        defaultExpressions.field('joy').map((v) => v * FIT_GAIN),
        w,
      );
      return w.filter((x) => x > 1e-6).length;
    };
    expect(used(0.05)).toBeLessThan(used(0));
  });

  it('rejects a matrix of the wrong size, naming the sizes', () => {
    expect(() => solveRetarget(['a', 'b'], new Float64Array(54), basics)).toThrow(/54 × 2 shapes = 108/);
  });
});

describe('arkitName', () => {
  it('accepts exporter spellings and rejects other names', () => {
    expect(arkitName('mouthSmileLeft')).toBe('mouthSmileLeft');
    expect(arkitName('blendShape1.mouthSmileLeft')).toBe('mouthSmileLeft');
    expect(arkitName('MouthSmileLeft')).toBe('mouthSmileLeft');
    expect(arkitName('ARKit_jawOpen')).toBe('jawOpen');
    expect(arkitName('Joy')).toBeUndefined();
    expect(arkitName('Jaw.x')).toBeUndefined();
  });
});

/**
 * A synthetic ARKit face: a 2 mm grid on a gently curved front (x ±8 cm, y ±10 cm), each shape a
 * Gaussian bump (σ 5 mm) centred on a known point, so the anchor each rule finds is known.
 */
function syntheticFace(): { face: ArkitFace; vertexAt: (x: number, y: number) => number } {
  const xs = 81,
    ys = 101;
  const positions = new Float64Array(3 * xs * ys);
  const at = (i: number, j: number) => j * xs + i;
  for (let j = 0; j < ys; j++)
    for (let i = 0; i < xs; i++) {
      const x = -0.08 + 0.002 * i,
        y = -0.1 + 0.002 * j;
      positions.set([x, y, 0.05 - 2 * (x * x + y * y)], 3 * at(i, j));
    }
  const vertexAt = (x: number, y: number) =>
    at(Math.round((x + 0.08) / 0.002), Math.round((y + 0.1) / 0.002));
  const bump = (centres: [number, number][], dir: [number, number, number], peak = 0.008) => {
    const d = new Float64Array(positions.length);
    for (let v = 0; v < xs * ys; v++) {
      let w = 0;
      for (const [cx, cy] of centres)
        w += Math.exp(
          -((positions[3 * v]! - cx) ** 2 + (positions[3 * v + 1]! - cy) ** 2) / (2 * 0.005 ** 2),
        );
      for (let k = 0; k < 3; k++) d[3 * v + k] = peak * w * dir[k]!;
    }
    return d;
  };
  const sides = (name: string, x: number, y: number, dir: [number, number, number]) => [
    [`${name}Left`, bump([[x, y]], dir)] as const,
    [`${name}Right`, bump([[-x, y]], [-dir[0], dir[1], dir[2]])] as const,
  ];
  const jaw = new Float64Array(positions.length);
  for (let v = 0; v < xs * ys; v++) {
    const y = positions[3 * v + 1]!;
    jaw[3 * v + 1] = y < -0.05 ? -0.012 * Math.min(1, (-0.05 - y) / 0.02) : 0;
  }
  const shapes = new Map<string, Float64Array>([
    ...sides('mouthSmile', 0.024, -0.04, [0.5, 0.5, 0]),
    ...sides('mouthUpperUp', 0.008, -0.032, [0, 1, 0]),
    ...sides('mouthLowerDown', 0.008, -0.05, [0, -1, 0]),
    ...sides('eyeBlink', 0.032, 0.03, [0, -1, 0]),
    ...sides('eyeSquint', 0.032, 0.014, [0, 1, 0]),
    ...sides('browOuterUp', 0.046, 0.05, [0, 1, 0]),
    ...sides('cheekSquint', 0.036, -0.01, [0, 1, 0.3]),
    [
      'browInnerUp',
      bump(
        [
          [0.012, 0.052],
          [-0.012, 0.052],
        ],
        [0, 1, 0],
      ),
    ],
    ['jawOpen', jaw],
  ]);
  return { face: { positions, shapes }, vertexAt };
}

describe('locateArkitAnchors', () => {
  it('puts each anchor where the shape that acts on it moves the skin most', () => {
    const { face, vertexAt } = syntheticFace();
    const a = locateArkitAnchors(face);
    expect(a.LipCornerLeft).toMatchObject({ vertex: vertexAt(0.024, -0.04), from: 'mouthSmileLeft' });
    expect(a.LipCornerRight).toMatchObject({ vertex: vertexAt(-0.024, -0.04), from: 'mouthSmileRight' });
    expect(a.LipUpperLeft.vertex).toBe(vertexAt(0.008, -0.032));
    expect(a.LipLowerRight.vertex).toBe(vertexAt(-0.008, -0.05));
    expect(a.LidUpperLeft.vertex).toBe(vertexAt(0.032, 0.03));
    expect(a.LidLowerLeft).toMatchObject({ vertex: vertexAt(0.032, 0.014), from: 'eyeSquintLeft' });
    expect(a.BrowOuterRight.vertex).toBe(vertexAt(-0.046, 0.05));
    // One browInnerUp for both sides: each side's own maximum.
    expect(a.BrowInnerLeft).toMatchObject({ vertex: vertexAt(0.012, 0.052), from: 'browInnerUp' });
    expect(a.BrowInnerRight.vertex).toBe(vertexAt(-0.012, 0.052));
    // The midline rules: the chin on x = 0 below the lower lip, the nostrils above the upper lip.
    expect(a.Jaw.position[0]).toBeCloseTo(0, 9);
    expect(a.Jaw.position[1]).toBeLessThan(-0.05 - 0.048 / 3 + 1e-9);
    expect(a.Nostrils.position[0]).toBeCloseTo(0, 9);
    const lift = a.Nostrils.position[1] - -0.032;
    expect(lift).toBeGreaterThanOrEqual(0.12 * 0.048 - 1e-9);
    expect(lift).toBeLessThanOrEqual(0.18 * 0.048 + 1e-9);
    // Cheeks on their own side, between the lip corner and the lower lid.
    expect(a.CheekLeft.position[0]).toBeGreaterThan(0);
    expect(a.CheekRight.position[0]).toBeLessThan(0);
    expect(a.CheekLeft.position[1]).toBeGreaterThan(-0.04);
    expect(a.CheekLeft.position[1]).toBeLessThan(0.014);
  });

  it('names the shapes an anchor needs, and the rig editor, when the avatar has none of them', () => {
    const { face } = syntheticFace();
    const shapes = new Map(face.shapes);
    shapes.delete('jawOpen');
    expect(() => locateArkitAnchors({ ...face, shapes })).toThrow(ArkitAnchorError);
    expect(() => locateArkitAnchors({ ...face, shapes })).toThrow(
      /cannot place Jaw: the avatar has no jawOpen; place it in the rig editor/,
    );
    const noCorner = new Map(face.shapes);
    noCorner.delete('mouthSmileLeft');
    expect(() => locateArkitAnchors({ ...face, shapes: noCorner })).toThrow(
      /cannot place LipCornerLeft: the avatar has none of mouthPressLeft, mouthSmileLeft/,
    );
  });
});

describe('fitArkitFace', () => {
  it('fits on the located anchors, and on corrected ones when given (the rig editor)', () => {
    const { face, vertexAt } = syntheticFace();
    const fit = fitArkitFace(face);
    expect(Object.keys(fit.anchors)).toEqual([...FEATURES]);
    expect(fit.retarget.map.shapes).toContain('mouthSmileLeft');
    expect(fit.retarget.map.shapes).not.toContain('eyeBlinkLeft'); // the idle layer's, never the map's
    expect(fit.deltas).toHaveLength(FIELD_LENGTH * fit.retarget.map.shapes.length);
    expect(fit.retarget.fits).toHaveLength(20); // ten expressions at 1.2 and 2.4
    // Move the left lip corner 1 cm off the smile's peak: the smile moves it less, the fit changes.
    const moved = vertexAt(0.035, -0.04);
    const corrected = fitArkitFace(face, {
      anchors: { LipCornerLeft: { vertex: moved, position: [0.035, -0.04, 0], from: 'editor' } },
    });
    expect(corrected.anchors.LipCornerLeft.vertex).toBe(moved);
    expect(corrected.anchors.LipCornerRight).toEqual(fit.anchors.LipCornerRight);
    const k = fit.retarget.map.shapes.indexOf('mouthSmileLeft');
    const n = fit.retarget.map.shapes.length;
    const row = 3 * FEATURES.indexOf('LipCornerLeft') + 1; // its x component
    expect(Math.abs(corrected.deltas[row * n + k]!)).toBeLessThan(0.5 * Math.abs(fit.deltas[row * n + k]!));
  });
});

describe('the old src/rig paths', () => {
  it('re-export the same functions (one implementation)', () => {
    expect(rigRetarget.solveRetarget).toBe(solveRetarget);
    expect(rigFit.fitArkitFace).toBe(fitArkitFace);
  });
});
