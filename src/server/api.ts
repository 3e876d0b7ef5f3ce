import type { IncomingMessage, ServerResponse } from 'node:http';
import { bearer, safeEqual, type SessionTokens } from './auth.js';
import { checkSessionCreate } from './consistency.js';
import { csvExportChunks, exportHeaders, jsonExportChunks } from './export.js';
import { writePsychDsExport } from './psychds.js';
import { streamChunks } from './stream.js';
import { HttpError, readJson, sendJson } from './http.js';
import type { ServerMetrics } from './metrics.js';
import type { RateLimiter } from './ratelimit.js';
import type { Heads } from '../study/head-sample.js';
import type { ResultsStore } from './store.js';
import { check, type BodyValidators } from './validate.js';

/** Body size limits in bytes, per route. */
export const LIMITS = Object.freeze({
  /** A results document without trials: protocol, participant, session (the paper's: ~6 KB). */
  sessionCreate: 256 * 1024,
  /** One trial (a typical one: ~1.5 KB; 1000 shows: ~250 KB is refused, 200 fit). */
  trial: 64 * 1024,
  complete: 1024,
});

const SESSION_ID = /^[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}$/;
const INDEX = /^(0|[1-9][0-9]{0,5})$/;
const IDEMPOTENCY_KEY = /^[A-Za-z0-9_-]{16,128}$/;

/** What the API handlers need. */
export interface ApiContext {
  readonly store: ResultsStore;
  readonly tokens: SessionTokens;
  readonly adminToken: string;
  readonly validators: BodyValidators;
  /** The head catalogue that protocols sampling heads are checked against (app.ts). */
  readonly headCatalogue: Heads;
  readonly openapi: string;
  readonly schemas: ReadonlyMap<string, string>;
  readonly now: () => Date;
  /** New sessions per client per hour. */
  readonly sessionLimiter: RateLimiter;
  /** The client's key for the limits (its IP address). */
  readonly clientKey: (req: IncomingMessage) => string;
  /** The server's measurements of itself (GET /api/admin/metrics). */
  readonly metrics: ServerMetrics;
}

type Handler = (
  ctx: ApiContext,
  req: IncomingMessage,
  res: ServerResponse,
  params: string[],
) => Promise<void>;

interface Route {
  readonly method: string;
  readonly pattern: RegExp;
  readonly handler: Handler;
}

function requireSessionToken(ctx: ApiContext, req: IncomingMessage, sessionId: string): void {
  const token = bearer(req.headers.authorization);
  if (token === undefined)
    throw new HttpError(
      401,
      'unauthorized',
      'send the session write token as "Authorization: Bearer <token>"',
      [],
      {
        'WWW-Authenticate': 'Bearer',
      },
    );
  if (!SESSION_ID.test(sessionId) || !ctx.tokens.verify(sessionId, token))
    throw new HttpError(403, 'forbidden', `this token does not grant writing to session ${sessionId}`);
}

function requireAdmin(ctx: ApiContext, req: IncomingMessage): void {
  const token = bearer(req.headers.authorization);
  if (token === undefined)
    throw new HttpError(401, 'unauthorized', 'admin routes need "Authorization: Bearer <admin token>"', [], {
      'WWW-Authenticate': 'Bearer',
    });
  if (!safeEqual(token, ctx.adminToken))
    throw new HttpError(403, 'forbidden', 'this token is not the admin token');
}

const createSession: Handler = async (ctx, req, res) => {
  const key = req.headers['idempotency-key'];
  if (key !== undefined && (typeof key !== 'string' || !IDEMPOTENCY_KEY.test(key)))
    throw new HttpError(400, 'validation', 'Idempotency-Key must be 16–128 characters of A–Z a–z 0–9 _ -', [
      { field: 'Idempotency-Key', message: 'must match ^[A-Za-z0-9_-]{16,128}$' },
    ]);
  const body = check(ctx.validators.sessionCreate, await readJson(req, LIMITS.sessionCreate), 'session');
  if (body.session.completedAt !== null)
    throw new HttpError(
      400,
      'validation',
      'session: /session/completedAt must be null when the session starts',
      [{ field: '/session/completedAt', message: 'must be null when the session starts' }],
    );
  if (body.session.pilot === true)
    throw new HttpError(400, 'validation', 'session: pilot sessions are not stored on the server', [
      { field: '/session/pilot', message: 'pilot sessions are not stored on the server' },
    ]);
  checkSessionCreate(body, ctx.headCatalogue);
  const client = ctx.clientKey(req);
  const wait = ctx.sessionLimiter.take(client);
  if (wait > 0)
    throw new HttpError(
      429,
      'too_many_sessions',
      `this client started too many sessions in the last hour (EMOFACE_SESSIONS_PER_HOUR); retry in ${wait} s`,
      [],
      { 'Retry-After': String(wait) },
    );
  let result: { sessionId: string; created: boolean };
  try {
    result = await ctx.store.createSession(body, key);
  } catch (err) {
    ctx.sessionLimiter.refund(client);
    throw err;
  }
  const { sessionId, created } = result;
  if (!created) ctx.sessionLimiter.refund(client);
  sendJson(res, created ? 201 : 200, { sessionId, token: ctx.tokens.issue(sessionId) });
};

const updateSession: Handler = async (ctx, req, res, [sessionId]) => {
  requireSessionToken(ctx, req, sessionId!);
  const body = check(
    ctx.validators.sessionCreate,
    await readJson(req, LIMITS.sessionCreate),
    'session update',
  );
  checkSessionCreate(body, ctx.headCatalogue);
  const { updated } = await ctx.store.updateSession(sessionId!, body);
  sendJson(res, 200, { sessionId, updated });
};

const putTrial: Handler = async (ctx, req, res, [sessionId, rawIndex]) => {
  requireSessionToken(ctx, req, sessionId!);
  if (!INDEX.test(rawIndex!))
    throw new HttpError(
      400,
      'validation',
      `trial index ${JSON.stringify(rawIndex)} in the path is not an integer ≥ 0`,
      [{ field: 'index', message: 'must be an integer ≥ 0' }],
    );
  const index = Number(rawIndex);
  const trial = check(ctx.validators.trial, await readJson(req, LIMITS.trial), 'trial');
  if (trial.index !== index)
    throw new HttpError(400, 'validation', `trial: /index is ${trial.index} but the path says ${index}`, [
      { field: '/index', message: `must equal the index in the path (${index})` },
    ]);
  const { created } = await ctx.store.putTrial(sessionId!, index, trial);
  sendJson(res, created ? 201 : 200, { sessionId, index, stored: created });
};

const completeSession: Handler = async (ctx, req, res, [sessionId]) => {
  requireSessionToken(ctx, req, sessionId!);
  const raw = await readJson(req, LIMITS.complete);
  const body = check(ctx.validators.complete, raw ?? {}, 'complete');
  const done = await ctx.store.completeSession(sessionId!, body.completedAt);
  sendJson(res, 200, { sessionId, ...done });
};

/** Sessions per page of the admin list: default and most. */
export const PAGE = Object.freeze({ default: 100, max: 1000 });

const listSessions: Handler = async (ctx, req, res) => {
  requireAdmin(ctx, req);
  const q = new URL(req.url ?? '/', 'http://x').searchParams;
  const rawLimit = q.get('limit');
  const limit = rawLimit === null ? PAGE.default : Number(rawLimit);
  if (!Number.isInteger(limit) || limit < 1 || limit > PAGE.max)
    throw new HttpError(
      400,
      'validation',
      `limit ${JSON.stringify(rawLimit)} is not an integer in [1, ${PAGE.max}]`,
      [{ field: 'limit', message: `must be an integer in [1, ${PAGE.max}]` }],
    );
  const after = q.get('after') ?? undefined;
  if (after !== undefined && !SESSION_ID.test(after))
    throw new HttpError(400, 'validation', `after ${JSON.stringify(after)} is not a session id`, [
      { field: 'after', message: 'must be a session id from a previous page' },
    ]);
  sendJson(res, 200, await ctx.store.listSessions(limit, after));
};

const exportJson: Handler = async (ctx, req, res) => {
  requireAdmin(ctx, req);
  const at = ctx.now().toISOString();
  res.writeHead(200, exportHeaders('application/json; charset=utf-8', at, 'json'));
  await streamChunks(res, jsonExportChunks(ctx.store, at));
};

const exportCsv: Handler = async (ctx, req, res) => {
  requireAdmin(ctx, req);
  const at = ctx.now().toISOString();
  res.writeHead(200, exportHeaders('text/csv; charset=utf-8', at, 'csv'));
  await streamChunks(res, csvExportChunks(ctx.store));
};

const exportPsychDs: Handler = async (ctx, req, res) => {
  requireAdmin(ctx, req);
  await writePsychDsExport(res, ctx.store, ctx.now().toISOString());
};

const metrics: Handler = async (ctx, req, res) => {
  requireAdmin(ctx, req);
  sendJson(res, 200, ctx.metrics.read());
};

const openapi: Handler = async (ctx, _req, res) => {
  res.writeHead(200, { 'Content-Type': 'application/json; charset=utf-8', 'Cache-Control': 'no-cache' });
  res.end(ctx.openapi);
};

const schema: Handler = async (ctx, _req, res, [name]) => {
  const text = ctx.schemas.get(name!);
  if (text === undefined) throw new HttpError(404, 'not_found', `no schema ${name}`);
  res.writeHead(200, {
    'Content-Type': 'application/schema+json; charset=utf-8',
    'Cache-Control': 'no-cache',
  });
  res.end(text);
};

const health: Handler = async (_ctx, _req, res) => sendJson(res, 200, { ok: true });

/** The API's routes; tests check that each one is in openapi.json. */
export const ROUTES: readonly Route[] = [
  { method: 'POST', pattern: /^\/api\/sessions$/, handler: createSession },
  { method: 'PUT', pattern: /^\/api\/sessions\/([^/]+)$/, handler: updateSession },
  { method: 'PUT', pattern: /^\/api\/sessions\/([^/]+)\/trials\/([^/]+)$/, handler: putTrial },
  { method: 'POST', pattern: /^\/api\/sessions\/([^/]+)\/complete$/, handler: completeSession },
  { method: 'GET', pattern: /^\/api\/admin\/sessions$/, handler: listSessions },
  { method: 'GET', pattern: /^\/api\/admin\/export\.json$/, handler: exportJson },
  { method: 'GET', pattern: /^\/api\/admin\/export\.csv$/, handler: exportCsv },
  { method: 'GET', pattern: /^\/api\/admin\/export\.psychds\.zip$/, handler: exportPsychDs },
  { method: 'GET', pattern: /^\/api\/admin\/metrics$/, handler: metrics },
  { method: 'GET', pattern: /^\/api\/openapi\.json$/, handler: openapi },
  { method: 'GET', pattern: /^\/api\/schemas\/([a-z0-9.-]+\.json)$/, handler: schema },
  { method: 'GET', pattern: /^\/api\/health$/, handler: health },
];

/** Runs the API route matching `req`; throws 404/405 as {@link HttpError}s. */
export async function handleApi(
  ctx: ApiContext,
  req: IncomingMessage,
  res: ServerResponse,
  path: string,
): Promise<void> {
  const method = req.method === 'HEAD' ? 'GET' : (req.method ?? 'GET');
  const matching = ROUTES.filter((r) => r.pattern.test(path));
  if (matching.length === 0) throw new HttpError(404, 'not_found', `no API route ${path}`);
  const route = matching.find((r) => r.method === method);
  if (!route)
    throw new HttpError(405, 'method_not_allowed', `${method} is not allowed on ${path}`, [], {
      Allow: matching.map((r) => r.method).join(', '),
    });
  let params: string[];
  try {
    params = route.pattern.exec(path)!.slice(1).map(decodeURIComponent);
  } catch {
    throw new HttpError(400, 'bad_request', 'the path is not valid percent-encoding');
  }
  await route.handler(ctx, req, res, params);
}
