import { request } from 'node:http';
import { afterEach, describe, expect, it } from 'vitest';
import { safeEqual, SessionTokens } from '../../src/server/auth.js';
import { createApp } from '../../src/server/app.js';
import type { ResultsStore } from '../../src/server/store.js';
import { RateLimiter } from '../../src/server/ratelimit.js';
import { call, participant } from '../../src/server/harness.js';
import { startTest } from './helpers.js';

let server: Awaited<ReturnType<typeof startTest>> | undefined;
afterEach(async () => {
  await server?.cleanup();
  server = undefined;
});

/** A raw GET whose path is sent exactly as given (fetch would normalise "..").*/
function rawGet(port: number, path: string): Promise<{ status: number; body: string }> {
  return new Promise((resolve, reject) => {
    const req = request({ host: '127.0.0.1', port, path, method: 'GET' }, (res) => {
      let body = '';
      res.on('data', (c: Buffer) => (body += c.toString()));
      res.on('end', () => resolve({ status: res.statusCode ?? 0, body }));
    });
    req.on('error', reject);
    req.end();
  });
}

describe('security headers', { timeout: 30_000 }, () => {
  it('pages and API responses carry a CSP of the own origin only, nosniff, no framing, no referrer', async () => {
    server = await startTest();
    for (const path of ['/', '/study', '/assets/app.js', '/api/health', '/api/nope']) {
      const r = await call(server.url, 'GET', path);
      const csp = r.headers.get('content-security-policy') ?? '';
      expect(csp).toContain("default-src 'self'");
      expect(csp).toContain("script-src 'self'");
      expect(csp).toContain("frame-ancestors 'none'");
      // No eval and no inline script; WebAssembly compilation only ('wasm-unsafe-eval', the decoders).
      expect(csp).not.toMatch(/unsafe-inline|'unsafe-eval'|\*/);
      expect(csp).toContain("script-src 'self' 'wasm-unsafe-eval'");
      expect(r.headers.get('x-content-type-options')).toBe('nosniff');
      expect(r.headers.get('x-frame-options')).toBe('DENY');
      expect(r.headers.get('referrer-policy')).toBe('no-referrer');
    }
    const page = await call(server.url, 'GET', '/study');
    expect(page.status).toBe(200);
    expect(page.headers.get('content-type')).toMatch(/^text\/html/);
    expect((await call(server.url, 'GET', '/assets/app.js')).headers.get('cache-control')).toContain(
      'immutable',
    );
  });

  it('gives the KTX2 transcoder’s worker script its own policy (eval in that worker only)', async () => {
    server = await startTest();
    const policy = async (path: string) =>
      (await call(server!.url, 'GET', path)).headers.get('content-security-policy') ?? '';
    const worker = await policy('/assets/ktx2-worker-7WUwUxVl.js');
    expect(worker).toBe("default-src 'none'; script-src 'unsafe-eval' 'wasm-unsafe-eval'");
    // Everything else, look-alikes included, keeps the pages' policy.
    for (const path of [
      '/',
      '/assets/app.js',
      '/assets/ktx2-worker-7WUwUxVl.js.map',
      '/ktx2-worker-7WUwUxVl.js',
      '/assets/x/ktx2-worker-7WUwUxVl.js',
      '/assets/ktx2-CJiILBXp.js',
      '/api/health',
    ]) {
      const csp = await policy(path);
      expect(csp, path).toContain("script-src 'self' 'wasm-unsafe-eval'");
      expect(csp, path).not.toMatch(/'unsafe-eval'/);
    }
  });

  it('serves nothing outside the built app', async () => {
    server = await startTest();
    for (const path of [
      '/../package.json',
      '/%2e%2e/package.json',
      '/..%2f..%2fpackage.json',
      '/%00',
      '/%E0%A4%A',
    ]) {
      const r = await rawGet(server.port, path);
      expect(r.status, path).toBe(404);
      expect(r.body).not.toContain('"name": "emoface"');
    }
  });
});

describe('CORS', { timeout: 30_000 }, () => {
  it('is off by default: no Access-Control headers for a foreign origin, preflight included', async () => {
    server = await startTest();
    const headers = { origin: 'https://evil.example' };
    const r = await call(server.url, 'POST', '/api/sessions', { body: participant('cors').body, headers });
    expect(r.headers.get('access-control-allow-origin')).toBeNull();
    const pre = await call(server.url, 'OPTIONS', '/api/sessions', {
      headers: { ...headers, 'access-control-request-method': 'POST' },
    });
    expect(pre.headers.get('access-control-allow-origin')).toBeNull();
    expect(pre.status).toBe(405);
  });

  it('EMOFACE_CORS_ORIGINS allows exactly the listed origins on participant routes, never admin', async () => {
    server = await startTest({ corsOrigins: ['https://study.example'] });
    const pre = await call(server.url, 'OPTIONS', '/api/sessions', {
      headers: { origin: 'https://study.example' },
    });
    expect(pre.status).toBe(204);
    expect(pre.headers.get('access-control-allow-origin')).toBe('https://study.example');
    const other = await call(server.url, 'OPTIONS', '/api/sessions', {
      headers: { origin: 'https://other.example' },
    });
    expect(other.headers.get('access-control-allow-origin')).toBeNull();
    const admin = await call(server.url, 'GET', '/api/admin/sessions', {
      headers: { origin: 'https://study.example' },
    });
    expect(admin.headers.get('access-control-allow-origin')).toBeNull();
  });
});

describe('errors', { timeout: 30_000 }, () => {
  it('an internal error is a bare 500: no stack trace, no message, logged on the server', async () => {
    const logs: string[] = [];
    const broken = {
      createSession: () => Promise.reject(new Error('disk on fire at /secret/path')),
    } as unknown as ResultsStore;
    const app = createApp({
      store: broken,
      tokens: new SessionTokens('x'.repeat(32)),
      adminToken: 'y'.repeat(32),
      distDir: '/nonexistent',
      rateLimitPerMinute: 0,
      log: (m) => logs.push(m),
    });
    await new Promise<void>((r) => app.listen(0, '127.0.0.1', r));
    const port = (app.address() as { port: number }).port;
    try {
      const r = await call(`http://127.0.0.1:${port}`, 'POST', '/api/sessions', {
        body: participant('boom').body,
      });
      expect(r.status).toBe(500);
      expect(r.json).toEqual({ error: 'internal', message: 'internal server error' });
      expect(r.text).not.toMatch(/secret|at .*\.ts|Error:/);
      expect(logs.join('\n')).toContain('disk on fire');
    } finally {
      await new Promise((r) => app.close(r));
    }
  });

  it('unknown routes and methods are JSON 404 / 405', async () => {
    server = await startTest();
    expect(await call(server.url, 'GET', '/api/nothing')).toMatchObject({
      status: 404,
      json: { error: 'not_found' },
    });
    const r = await call(server.url, 'DELETE', '/api/sessions');
    expect(r).toMatchObject({ status: 405, json: { error: 'method_not_allowed' } });
    expect(r.headers.get('allow')).toBe('POST');
  });
});

describe('rate limit', { timeout: 30_000 }, () => {
  it('answers 429 with Retry-After past the per-IP limit; /api/health is exempt', async () => {
    server = await startTest({ rateLimitPerMinute: 5 });
    const statuses: number[] = [];
    let retryAfter: string | null = null;
    for (let i = 0; i < 7; i++) {
      const r = await call(server.url, 'GET', '/api/openapi.json');
      statuses.push(r.status);
      if (r.status === 429) retryAfter = r.headers.get('retry-after');
    }
    expect(statuses).toEqual([200, 200, 200, 200, 200, 429, 429]);
    expect(Number(retryAfter)).toBeGreaterThanOrEqual(1);
    expect((await call(server.url, 'GET', '/')).status).toBe(200); // pages are not limited
    for (let i = 0; i < 20; i++) expect((await call(server.url, 'GET', '/api/health')).status).toBe(200);
  });

  it('refills over time, per key', () => {
    let t = 0;
    const rl = new RateLimiter(60, () => t);
    for (let i = 0; i < 60; i++) expect(rl.take('a')).toBe(0);
    expect(rl.take('a')).toBe(1);
    expect(rl.take('b')).toBe(0);
    t += 1000;
    expect(rl.take('a')).toBe(0);
    expect(rl.take('a')).toBe(1);
  });
});

describe('tokens', { timeout: 30_000 }, () => {
  it('compares in constant time over hashes (equal strings only)', () => {
    expect(safeEqual('abc', 'abc')).toBe(true);
    expect(safeEqual('abc', 'abd')).toBe(false);
    expect(safeEqual('abc', 'abcd')).toBe(false);
    expect(safeEqual('', '')).toBe(true);
  });

  it('binds a write token to one session under one secret', () => {
    const a = new SessionTokens('s'.repeat(32));
    const b = new SessionTokens('t'.repeat(32));
    const t = a.issue('session-1');
    expect(a.verify('session-1', t)).toBe(true);
    expect(a.verify('session-2', t)).toBe(false);
    expect(b.verify('session-1', t)).toBe(false);
  });

  it('accepts only the issued token, byte for byte, before and after it verified once', () => {
    const a = new SessionTokens('s'.repeat(32));
    const t = a.issue('session-1');
    const last = t.at(-1)!;
    const near = [
      t.slice(0, -1), // shorter
      `${t}A`, // longer
      `${t.slice(0, -1)}${last === 'A' ? 'B' : 'A'}`, // one character changed (base64url decodes alike for some)
      `${t.slice(0, -1)}\u0100`, // a non-ASCII last character (as latin1 it would be 0x00)
      '',
    ];
    for (const bad of near) expect(a.verify('session-1', bad)).toBe(false); // before: computed
    expect(a.verify('session-1', t)).toBe(true);
    for (const bad of near) expect(a.verify('session-1', bad)).toBe(false); // after: kept
    expect(a.verify('session-1', t)).toBe(true);
    expect(a.verify('session-2', t)).toBe(false);
  });
});
