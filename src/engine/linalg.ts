/**
 * Small dense linear algebra for the ARKit retargeting (52 shapes × 54 feature components): a
 * symmetric eigen-decomposition (cyclic Jacobi) and a box-constrained least-squares solver.
 * Matrices are row-major `Float64Array`s. Pure: no three.js, no DOM.
 */

/** Eigen-decomposition of a symmetric matrix: `S = V diag(values) Vᵀ`. */
export interface SymmetricEigen {
  /** Eigenvalues, descending. */
  readonly values: Float64Array;
  /** Eigenvectors as the columns of an n × n row-major matrix, in the order of `values`. */
  readonly vectors: Float64Array;
}

/**
 * Cyclic Jacobi eigen-decomposition of the symmetric n × n matrix `s` (row-major; not modified).
 * Accurate to round-off for the sizes used here (n ≤ ~60).
 */
export function symmetricEigen(s: ArrayLike<number>, n: number): SymmetricEigen {
  const a = Float64Array.from(s);
  const v = new Float64Array(n * n);
  for (let i = 0; i < n; i++) v[i * n + i] = 1;
  for (let sweep = 0; sweep < 100; sweep++) {
    let off = 0;
    let diag = 0;
    for (let i = 0; i < n; i++) {
      diag += a[i * n + i]! ** 2;
      for (let j = i + 1; j < n; j++) off += a[i * n + j]! ** 2;
    }
    if (off <= 1e-30 * Math.max(diag, 1e-300)) break;
    for (let p = 0; p < n; p++)
      for (let q = p + 1; q < n; q++) {
        const apq = a[p * n + q]!;
        if (apq === 0) continue;
        const theta = (a[q * n + q]! - a[p * n + p]!) / (2 * apq);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const sn = t * c;
        for (let k = 0; k < n; k++) {
          const akp = a[k * n + p]!,
            akq = a[k * n + q]!;
          a[k * n + p] = c * akp - sn * akq;
          a[k * n + q] = sn * akp + c * akq;
        }
        for (let k = 0; k < n; k++) {
          const apk = a[p * n + k]!,
            aqk = a[q * n + k]!;
          a[p * n + k] = c * apk - sn * aqk;
          a[q * n + k] = sn * apk + c * aqk;
        }
        for (let k = 0; k < n; k++) {
          const vkp = v[k * n + p]!,
            vkq = v[k * n + q]!;
          v[k * n + p] = c * vkp - sn * vkq;
          v[k * n + q] = sn * vkp + c * vkq;
        }
      }
  }
  const order = Array.from({ length: n }, (_, i) => i).sort((i, j) => a[j * n + j]! - a[i * n + i]!);
  const values = Float64Array.from(order, (i) => a[i * n + i]!);
  const vectors = new Float64Array(n * n);
  order.forEach((src, dst) => {
    for (let k = 0; k < n; k++) vectors[k * n + dst] = v[k * n + src]!;
  });
  return { values, vectors };
}

/** `AᵀA` of the rows × cols matrix `a` (cols × cols). */
export function gram(a: ArrayLike<number>, rows: number, cols: number): Float64Array {
  const g = new Float64Array(cols * cols);
  for (let r = 0; r < rows; r++)
    for (let i = 0; i < cols; i++) {
      const ari = a[r * cols + i]!;
      if (ari === 0) continue;
      for (let j = i; j < cols; j++) g[i * cols + j]! += ari * a[r * cols + j]!;
    }
  for (let i = 0; i < cols; i++) for (let j = 0; j < i; j++) g[i * cols + j] = g[j * cols + i]!;
  return g;
}

/** `Aᵀb` of the rows × cols matrix `a`. */
export function transposeTimes(
  a: ArrayLike<number>,
  rows: number,
  cols: number,
  b: ArrayLike<number>,
): Float64Array {
  const out = new Float64Array(cols);
  for (let r = 0; r < rows; r++) {
    const br = b[r]!;
    if (br === 0) continue;
    for (let c = 0; c < cols; c++) out[c]! += a[r * cols + c]! * br;
  }
  return out;
}

/** `A x` of the rows × cols matrix `a`. */
export function times(a: ArrayLike<number>, rows: number, cols: number, x: ArrayLike<number>): Float64Array {
  const out = new Float64Array(rows);
  for (let r = 0; r < rows; r++) {
    let s = 0;
    for (let c = 0; c < cols; c++) s += a[r * cols + c]! * x[c]!;
    out[r] = s;
  }
  return out;
}

/** Options of {@link boundedLeastSquares}. */
export interface BoundedLsqOptions {
  /** Lower bound of every unknown (default 0). */
  readonly lower?: number;
  /** Upper bound of every unknown (default 1). */
  readonly upper?: number;
  /**
   * Tikhonov term, relative to the mean diagonal of `AᵀA` (default 1e-9): picks the smallest solution
   * when shapes are redundant, without moving a well-posed one measurably.
   */
  readonly ridge?: number;
  /**
   * Sparsity: adds `l1 · Σ x` to the objective (x ≥ 0 makes it the L1 norm), relative to the largest
   * pull `max |Aᵀb|` (default 0: plain least squares). 0.05 leaves out unknowns that help less than
   * 5 % of the most useful one.
   */
  readonly l1?: number;
  /** Stop when no unknown changes by more than this in a sweep (default 1e-12). */
  readonly tolerance?: number;
  /** At most this many sweeps (default 20000). */
  readonly maxSweeps?: number;
}

/**
 * Solves `min ½‖A x − b‖² + ½ridge‖x‖² + l1·Σx` subject to `lower ≤ x ≤ upper` by cyclic coordinate descent
 * on the normal equations (convex; converges to the unique minimiser when ridge > 0).
 * @param a rows × cols row-major
 * @returns x (cols) and the number of sweeps it took
 */
export function boundedLeastSquares(
  a: ArrayLike<number>,
  rows: number,
  cols: number,
  b: ArrayLike<number>,
  options: BoundedLsqOptions = {},
): { x: Float64Array; sweeps: number } {
  const lower = options.lower ?? 0;
  const upper = options.upper ?? 1;
  const tol = options.tolerance ?? 1e-12;
  const maxSweeps = options.maxSweeps ?? 20000;
  const h = gram(a, rows, cols);
  const g = transposeTimes(a, rows, cols, b);
  let trace = 0;
  for (let i = 0; i < cols; i++) trace += h[i * cols + i]!;
  const ridge = (options.ridge ?? 1e-9) * (trace / cols || 1);
  let pull = 0;
  for (let j = 0; j < cols; j++) pull = Math.max(pull, Math.abs(g[j]!));
  const mu = (options.l1 ?? 0) * pull;
  if (mu > 0) for (let j = 0; j < cols; j++) g[j]! -= mu;
  for (let i = 0; i < cols; i++) h[i * cols + i]! += ridge;
  const x = new Float64Array(cols);
  // hx = H x, kept up to date as x changes.
  const hx = new Float64Array(cols);
  let sweep = 0;
  for (; sweep < maxSweeps; sweep++) {
    let change = 0;
    for (let j = 0; j < cols; j++) {
      const hjj = h[j * cols + j]!;
      if (hjj <= 0) continue;
      const old = x[j]!;
      const next = Math.min(upper, Math.max(lower, old + (g[j]! - hx[j]!) / hjj));
      const d = next - old;
      if (d === 0) continue;
      x[j] = next;
      for (let k = 0; k < cols; k++) hx[k]! += h[k * cols + j]! * d;
      change = Math.max(change, Math.abs(d));
    }
    if (change <= tol) break;
  }
  return { x, sweeps: sweep + 1 };
}
