import { readFileSync } from 'node:fs';
import { get as httpGet } from 'node:http';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startStaticServer } from '../../src/server/static.js';
import { ROOT } from './helpers.js';

const site = join(ROOT, 'tests/server/fixtures/site');
const head = join(ROOT, 'public/heads/male.glb');
let server: Awaited<ReturnType<typeof startStaticServer>>;
beforeAll(async () => {
  server = await startStaticServer(site, { extra: new Map([['/__heads/a.glb', head]]) });
});
afterAll(async () => server?.close());

/** node:http, not fetch: fetch would decompress and hide the encoding. */
const get = (path: string) =>
  new Promise<{ status: number; headers: Record<string, string | string[] | undefined>; body: Buffer }>(
    (ok, fail) =>
      httpGet(`${server.url}${path}`, { headers: { 'accept-encoding': 'br, gzip' } }, (res) => {
        const chunks: Buffer[] = [];
        res.on('data', (c: Buffer) => chunks.push(c));
        res.on('end', () =>
          ok({ status: res.statusCode ?? 0, headers: res.headers, body: Buffer.concat(chunks) }),
        );
      }).on('error', fail),
  );

describe('startStaticServer (render command, benchmarks, tests)', () => {
  it('serves the root with the MIME table, uncompressed and uncached', async () => {
    const r = await get('/');
    expect(r.status).toBe(200);
    expect(r.headers['content-type']).toBe('text/html; charset=utf-8');
    expect(r.headers['cache-control']).toBe('no-store');
    expect(r.headers['content-encoding']).toBeUndefined();
    expect(r.body.equals(readFileSync(join(site, 'index.html')))).toBe(true);
    expect((await get('/study?x=1')).body.equals(readFileSync(join(site, 'study.html')))).toBe(true);
  });

  it('serves the extra files under their URL paths', async () => {
    const r = await get('/__heads/a.glb');
    expect(r.status).toBe(200);
    expect(r.headers['content-type']).toBe('model/gltf-binary');
    expect(r.body.equals(readFileSync(head))).toBe(true);
  });

  it('answers 404 for missing files and paths that leave the root', async () => {
    expect((await get('/nope.js')).status).toBe(404);
    expect((await get('/%2e%2e/helpers.ts')).status).toBe(404);
    expect((await get('/__heads/b.glb')).status).toBe(404);
  });
});
