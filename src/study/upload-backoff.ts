/** The retry schedule of the upload queue. */

/**
 * Delay before retry number `failures` (1 = first retry): `baseMs · 2^(failures−1)` capped at
 * `maxMs`, with "equal jitter" (uniform in [½, 1] of that), and never shorter than the server's
 * Retry-After.
 */
export function backoffDelay(
  failures: number,
  random: () => number,
  o: { baseMs: number; maxMs: number; retryAfterMs?: number },
): number {
  const d = Math.min(o.maxMs, o.baseMs * 2 ** Math.max(0, failures - 1));
  return Math.max(o.retryAfterMs ?? 0, Math.round(d / 2 + random() * (d / 2)));
}
