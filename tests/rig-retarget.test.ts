/**
 * The ARKit retargeting solver (src/rig/linalg.ts, src/rig/retarget.ts): known weights are recovered,
 * bounds hold, and rank-deficient avatars are reported.
 */
import { describe, expect, it } from 'vitest';
import { FIELD_LENGTH, createRng, defaultExpressions, BASIC_EXPRESSIONS } from '../src/engine/index.js';
import { applyArkitMap, arkitName } from '../src/render/arkit.js';
import { boundedLeastSquares, gram, symmetricEigen, times } from '../src/rig/linalg.js';
import { FIT_GAIN, solveRetarget } from '../src/rig/retarget.js';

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
