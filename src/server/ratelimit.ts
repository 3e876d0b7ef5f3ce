/**
 * Per-client token buckets: each key (an IP address) may make `perWindow` requests per window (a
 * minute unless given), in bursts of up to `perWindow`. Idle buckets are forgotten, so memory stays
 * bounded by the number of clients seen in the last window or two.
 */
export class RateLimiter {
  readonly #capacity: number;
  readonly #refillPerMs: number;
  readonly #now: () => number;
  readonly #buckets = new Map<string, { tokens: number; at: number }>();
  #lastSweep: number;

  readonly #windowMs: number;

  /**
   * `perWindow` 0 disables limiting; `now` is a clock in milliseconds (injectable for tests);
   * `windowMs` the window (default 60 000 ms: a minute).
   */
  constructor(perWindow: number, now: () => number = Date.now, windowMs = 60_000) {
    this.#capacity = perWindow;
    this.#refillPerMs = perWindow / windowMs;
    this.#windowMs = windowMs;
    this.#now = now;
    this.#lastSweep = now();
  }

  /** Gives back the token of a request that turned out not to count (e.g. a replayed create). */
  refund(key: string): void {
    const b = this.#buckets.get(key);
    if (b) b.tokens = Math.min(this.#capacity, b.tokens + 1);
  }

  /** Takes one token for `key`: 0 when allowed, else the seconds to wait before retrying. */
  take(key: string): number {
    if (this.#capacity === 0) return 0;
    const now = this.#now();
    if (now - this.#lastSweep > this.#windowMs) this.#sweep(now);
    const b = this.#buckets.get(key) ?? { tokens: this.#capacity, at: now };
    b.tokens = Math.min(this.#capacity, b.tokens + (now - b.at) * this.#refillPerMs);
    b.at = now;
    this.#buckets.set(key, b);
    if (b.tokens >= 1) {
      b.tokens -= 1;
      return 0;
    }
    return Math.max(1, Math.ceil((1 - b.tokens) / this.#refillPerMs / 1000));
  }

  #sweep(now: number): void {
    this.#lastSweep = now;
    for (const [k, b] of this.#buckets)
      if (b.tokens + (now - b.at) * this.#refillPerMs >= this.#capacity) this.#buckets.delete(k);
  }
}
