/** Small statistics for benchmark samples. */

/** Arithmetic mean; NaN for an empty list. */
export function mean(xs: readonly number[]): number {
  return xs.length ? xs.reduce((s, x) => s + x, 0) / xs.length : NaN;
}

/** Sample standard deviation (n − 1); 0 for fewer than two values. */
export function sd(xs: readonly number[]): number {
  if (xs.length < 2) return 0;
  const m = mean(xs);
  return Math.sqrt(xs.reduce((s, x) => s + (x - m) ** 2, 0) / (xs.length - 1));
}

/** Nearest-rank percentile (p in 0…100) of a non-empty list. */
export function percentile(xs: readonly number[], p: number): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.max(0, Math.ceil((p / 100) * s.length) - 1))]!;
}

/** Median of a non-empty list. */
export function median(xs: readonly number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m]! : (s[m - 1]! + s[m]!) / 2;
}

/** Median with the range of the repetitions, e.g. "1.23 (1.10–1.52, n=7)". */
export function spread(xs: readonly number[], digits = 2): string {
  const f = (x: number) => x.toFixed(digits);
  return `median ${f(median(xs))}, range ${f(Math.min(...xs))}–${f(Math.max(...xs))}, n=${xs.length}`;
}

/**
 * Runs `fn` `warmup` times unmeasured, then `reps` times, and returns what each measured run returned
 * (the caller's figure, e.g. milliseconds).
 */
export async function repeat(
  fn: (rep: number) => number | Promise<number>,
  o: { warmup: number; reps: number },
): Promise<number[]> {
  for (let i = 0; i < o.warmup; i++) await fn(-1 - i);
  const out: number[] = [];
  for (let i = 0; i < o.reps; i++) out.push(await fn(i));
  return out;
}
