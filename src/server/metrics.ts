import {
  createHistogram,
  monitorEventLoopDelay,
  PerformanceObserver,
  type IntervalHistogram,
  type RecordableHistogram,
} from 'node:perf_hooks';

/** Percentiles of one histogram, in milliseconds. */
export interface Spread {
  readonly count: number;
  readonly p50Ms: number;
  readonly p99Ms: number;
  readonly maxMs: number;
}

/** What `GET /api/admin/metrics` answers: the server's own view of one window. */
export interface MetricsWindow {
  /** Start of the window (ISO): the previous read, or the server's start. */
  readonly since: string;
  readonly seconds: number;
  /**
   * Service time per route, from the request's headers being parsed to the last byte of the answer
   * handed to the socket: reading the body, validation, the database (a write's group commit
   * included), the answer. Routes are named by their pattern (`/api/sessions/{id}/trials/{index}`).
   */
  readonly routes: Readonly<Record<string, Spread>>;
  /** How late the event loop ran a timer due every 10 ms (perf_hooks.monitorEventLoopDelay): time it was blocked. */
  readonly eventLoopDelay: Spread;
  /** Garbage collections in the window: how many, their total and longest pause (ms). */
  readonly gc: { readonly count: number; readonly totalMs: number; readonly maxMs: number };
}

/** Route names kept apart; more distinct paths (unknown ones) are counted together. */
const MAX_ROUTES = 32;

const UUID = /[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}/g;

/** The name a request's service time is counted under: method and path pattern. */
export function routeName(method: string, path: string): string {
  if (!path.startsWith('/api/')) return `${method} (static files)`;
  const pattern = path
    .replace(UUID, '{id}')
    .replace(/\/trials\/[^/]+$/, '/trials/{index}')
    .replace(/^\/api\/schemas\/.+$/, '/api/schemas/{name}');
  return `${method} ${pattern}`;
}

/** Event-loop sampling interval (ms): the monitor's figures are intervals, this much more than the delay. */
const LOOP_RESOLUTION_MS = 10;

const spread = (h: RecordableHistogram | IntervalHistogram, unitMs: number, offsetMs = 0): Spread => {
  const ms = (v: number) => (h.count ? Math.max(0, v * unitMs - offsetMs) : 0);
  return { count: h.count, p50Ms: ms(h.percentile(50)), p99Ms: ms(h.percentile(99)), maxMs: ms(h.max) };
};

/**
 * The server's measurements of itself, cheap enough to be always on: service time per route,
 * event-loop delay and GC pauses, read (and restarted) as windows by `GET /api/admin/metrics`.
 * They show what a client-side latency cannot: how much of it is the server's.
 */
export class ServerMetrics {
  #since = new Date();
  #routes = new Map<string, RecordableHistogram>();
  readonly #loop = monitorEventLoopDelay({ resolution: LOOP_RESOLUTION_MS });
  readonly #gc = { count: 0, totalMs: 0, maxMs: 0 };
  readonly #observer = new PerformanceObserver((list) => {
    for (const e of list.getEntries()) {
      this.#gc.count++;
      this.#gc.totalMs += e.duration;
      this.#gc.maxMs = Math.max(this.#gc.maxMs, e.duration);
    }
  });

  constructor() {
    this.#loop.enable();
    this.#observer.observe({ entryTypes: ['gc'] });
  }

  /** Counts one request's service time (ms) under {@link routeName}. */
  record(method: string, path: string, ms: number): void {
    let name = routeName(method, path);
    if (!this.#routes.has(name) && this.#routes.size >= MAX_ROUTES) name = `${method} (other)`;
    let h = this.#routes.get(name);
    if (h === undefined) this.#routes.set(name, (h = createHistogram()));
    h.record(Math.max(1, Math.round(ms * 1000))); // microseconds
  }

  /** The window since the previous read (or the start), and starts the next one. */
  read(now = new Date()): MetricsWindow {
    const routes: Record<string, Spread> = {};
    for (const [k, h] of [...this.#routes].sort(([a], [b]) => (a < b ? -1 : 1))) routes[k] = spread(h, 1e-3);
    const w: MetricsWindow = {
      since: this.#since.toISOString(),
      seconds: (now.getTime() - this.#since.getTime()) / 1000,
      routes,
      eventLoopDelay: spread(this.#loop, 1e-6, LOOP_RESOLUTION_MS),
      gc: { ...this.#gc },
    };
    this.#since = now;
    this.#routes = new Map();
    this.#loop.reset();
    Object.assign(this.#gc, { count: 0, totalMs: 0, maxMs: 0 });
    return w;
  }

  /** Stops the event-loop and GC observers. */
  close(): void {
    this.#loop.disable();
    this.#observer.disconnect();
  }
}
