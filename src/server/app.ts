import { readdirSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseHeadCatalogue, type Heads } from '../study/head-sample.js';
import type { Socket } from 'node:net';
import { createServer, type IncomingMessage, type Server, type ServerResponse } from 'node:http';
import { handleApi, type ApiContext } from './api.js';
import type { SessionTokens } from './auth.js';
import {
  HttpError,
  SECURITY_HEADERS,
  TRANSCODER_WORKER_CSP,
  TRANSCODER_WORKER_PATH,
  sendError,
  sendJson,
} from './http.js';
import { ServerMetrics } from './metrics.js';
import openapiDocument from './openapi.json' with { type: 'json' };
import { RateLimiter } from './ratelimit.js';
import { SCHEMA_DIR } from './schemas.js';
import { serveStatic } from './static.js';
import type { ResultsStore } from './store.js';
import { createValidators } from './validate.js';

/** Options of {@link createApp}. */
export interface AppOptions {
  readonly store: ResultsStore;
  readonly tokens: SessionTokens;
  readonly adminToken: string;
  /** Built app served outside /api/ (vite's dist/). */
  readonly distDir: string;
  /** Requests per minute per client IP on /api/; 0 disables. */
  readonly rateLimitPerMinute: number;
  readonly trustProxy?: boolean;
  /** New sessions per client IP per hour; 0 (default) disables. */
  readonly sessionsPerHour?: number;
  /** Open connections per client IP; 0 (default) disables. Not applied behind a proxy (trustProxy). */
  readonly maxConnectionsPerClient?: number;
  /** Origins allowed to call the participant routes cross-origin; empty = CORS off. */
  readonly corsOrigins?: readonly string[];
  /**
   * The head catalogue sessions of protocols that sample heads are checked against (default: the
   * package's own, public/heads/heads.json; {@link loadHeadCatalogue}).
   */
  readonly headCatalogue?: Heads;
  /** Server clock (default the system's). */
  readonly now?: () => Date;
  /** Where unexpected errors are logged (default console.error). Clients never see them. */
  readonly log?: (message: string) => void;
}

/** The package's head catalogue (the one `npm run heads` writes and the app serves as heads/heads.json). */
export const PACKAGE_HEAD_CATALOGUE = fileURLToPath(
  new URL('../../public/heads/heads.json', import.meta.url),
);

/**
 * Reads and validates a head catalogue file (schemas/heads.schema.json, aliases naming its heads).
 * @throws Error naming the file and every problem
 */
export function loadHeadCatalogue(path: string = PACKAGE_HEAD_CATALOGUE): Heads {
  let doc: unknown;
  try {
    doc = JSON.parse(readFileSync(path, 'utf8'));
  } catch (err) {
    throw new Error(`head catalogue ${path}: ${(err as Error).message}`);
  }
  try {
    return parseHeadCatalogue(doc, path);
  } catch (err) {
    throw new Error(`head catalogue ${path} is invalid: ${(err as Error).message}`);
  }
}

function clientIp(req: IncomingMessage, trustProxy: boolean): string {
  if (trustProxy) {
    const fwd = req.headers['x-forwarded-for'];
    const last = (Array.isArray(fwd) ? fwd.join(',') : (fwd ?? '')).split(',').pop()?.trim();
    if (last) return last;
  }
  return req.socket.remoteAddress ?? 'unknown';
}

/** The HTTP server: the API under /api/, the built app everywhere else. Not yet listening. */
export function createApp(o: AppOptions): Server {
  const now = o.now ?? (() => new Date());
  const log = o.log ?? ((m: string) => console.error(m));
  const schemas = new Map<string, string>();
  for (const f of readdirSync(SCHEMA_DIR))
    if (f.endsWith('.json')) schemas.set(f, readFileSync(new URL(f, SCHEMA_DIR), 'utf8'));
  const ctx: ApiContext = {
    store: o.store,
    tokens: o.tokens,
    adminToken: o.adminToken,
    validators: createValidators(),
    headCatalogue: o.headCatalogue ?? loadHeadCatalogue(),
    openapi: JSON.stringify(openapiDocument),
    schemas,
    now,
    sessionLimiter: new RateLimiter(o.sessionsPerHour ?? 0, Date.now, 3_600_000),
    clientKey: (req) => clientIp(req, o.trustProxy ?? false),
    metrics: new ServerMetrics(),
  };
  const limiter = new RateLimiter(o.rateLimitPerMinute);
  const overLimit = new WeakSet<Socket>();
  const cors = new Set(o.corsOrigins ?? []);

  async function handle(req: IncomingMessage, res: ServerResponse): Promise<void> {
    for (const [k, v] of Object.entries(SECURITY_HEADERS)) res.setHeader(k, v);
    if (overLimit.has(req.socket))
      throw new HttpError(
        503,
        'too_many_connections',
        `this client has more than ${o.maxConnectionsPerClient} connections open (EMOFACE_MAX_CONNECTIONS); close some and retry`,
        [],
        { 'Retry-After': '1', Connection: 'close' },
      );
    const path = (req.url ?? '/').split('?')[0]!;
    if (!path.startsWith('/api/')) {
      if (req.method !== 'GET' && req.method !== 'HEAD')
        throw new HttpError(405, 'method_not_allowed', `${req.method} is not allowed on ${path}`, [], {
          Allow: 'GET, HEAD',
        });
      if (TRANSCODER_WORKER_PATH.test(path)) res.setHeader('Content-Security-Policy', TRANSCODER_WORKER_CSP);
      if (!serveStatic(o.distDir, req, res, path)) throw new HttpError(404, 'not_found', `no page ${path}`);
      return;
    }
    // Health is exempt from the rate limit: the study page polls it to decide whether the server is up.
    const wait = path === '/api/health' ? 0 : limiter.take(clientIp(req, o.trustProxy ?? false));
    if (wait > 0)
      throw new HttpError(429, 'rate_limited', `too many requests; retry in ${wait} s`, [], {
        'Retry-After': String(wait),
      });
    const origin = req.headers.origin;
    if (origin !== undefined && cors.has(origin) && path.startsWith('/api/sessions')) {
      res.setHeader('Access-Control-Allow-Origin', origin);
      res.setHeader('Vary', 'Origin');
      if (req.method === 'OPTIONS') {
        res.writeHead(204, {
          'Access-Control-Allow-Methods': 'POST, PUT',
          'Access-Control-Allow-Headers': 'Content-Type, Authorization, Idempotency-Key',
          'Access-Control-Max-Age': '600',
        });
        res.end();
        return;
      }
    }
    await handleApi(ctx, req, res, path);
  }

  const server = createServer((req, res) => {
    const t0 = performance.now();
    res.once('finish', () =>
      ctx.metrics.record(req.method ?? 'GET', (req.url ?? '/').split('?')[0]!, performance.now() - t0),
    );
    handle(req, res).catch((err: unknown) => {
      if (res.headersSent) {
        log(`error after response started: ${(err as Error).stack ?? String(err)}`);
        res.destroy();
        return;
      }
      if (err instanceof HttpError) {
        sendError(res, err);
        return;
      }
      const code = (err as { code?: string }).code;
      // SQLite's SQLITE_FULL; PostgreSQL's disk_full (53100)
      if (code === 'SQLITE_FULL' || code === '53100') {
        log(`${req.method} ${req.url}: the disk is full (${(err as Error).message})`);
        sendError(
          res,
          new HttpError(
            507,
            'disk_full',
            "the server's disk is full; nothing of this request was stored, and data already acknowledged is kept",
          ),
        );
        return;
      }
      log(`${req.method} ${req.url}: ${(err as Error).stack ?? String(err)}`);
      sendJson(res, 500, { error: 'internal', message: 'internal server error' });
    });
  });
  const maxConn = o.trustProxy ? 0 : (o.maxConnectionsPerClient ?? 0);
  // A connection over the per-client cap is answered 503 on its first request and closed.
  if (maxConn > 0) {
    const open = new Map<string, number>();
    server.on('connection', (socket) => {
      const key = socket.remoteAddress ?? 'unknown';
      const n = (open.get(key) ?? 0) + 1;
      if (n > maxConn) {
        overLimit.add(socket);
        return;
      }
      open.set(key, n);
      socket.once('close', () => {
        const left = (open.get(key) ?? 1) - 1;
        if (left <= 0) open.delete(key);
        else open.set(key, left);
      });
    });
  }
  server.once('close', () => ctx.metrics.close());
  server.requestTimeout = 30_000;
  // A participant sends a trial every few seconds: keep its connection open between trials (Node's
  // default of 5 s would close it before nearly every trial, and a new connection costs more than the
  // trial's write). Idle connections count towards EMOFACE_MAX_CONNECTIONS.
  server.keepAliveTimeout = 75_000;
  server.headersTimeout = 15_000;
  return server;
}
