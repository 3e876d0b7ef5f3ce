import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { brotliDecompressSync, gunzipSync } from 'node:zlib';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { pickEncoding } from '../../src/server/static.js';
import { ROOT, startTest } from './helpers.js';

let server: Awaited<ReturnType<typeof startTest>>;
beforeAll(async () => {
  server = await startTest({ distDir: join(ROOT, 'public') });
});
afterAll(async () => server?.cleanup());

const get = (path: string, acceptEncoding?: string) =>
  new Promise<{ status: number; headers: Record<string, string | string[] | undefined>; body: Buffer }>(
    (ok, fail) => {
      // node:http, not fetch: fetch would decompress and hide the encoding.
      import('node:http').then(({ get: httpGet }) =>
        httpGet(
          `${server.url}${path}`,
          { headers: acceptEncoding ? { 'accept-encoding': acceptEncoding } : {} },
          (res) => {
            const chunks: Buffer[] = [];
            res.on('data', (c: Buffer) => chunks.push(c));
            res.on('end', () =>
              ok({ status: res.statusCode ?? 0, headers: res.headers, body: Buffer.concat(chunks) }),
            );
          },
        ).on('error', fail),
      );
    },
  );

describe('static files are served compressed', () => {
  const glb = readFileSync(join(ROOT, 'public/heads/male.glb'));

  it('brotli when offered: the head is less than half its size and decodes to the same bytes', async () => {
    const r = await get('/heads/male.glb', 'gzip, deflate, br');
    expect(r.status).toBe(200);
    expect(r.headers['content-encoding']).toBe('br');
    expect(r.headers.vary).toBe('Accept-Encoding');
    expect(Number(r.headers['content-length'])).toBe(r.body.length);
    expect(r.body.length).toBeLessThan(glb.length / 2);
    expect(brotliDecompressSync(r.body).equals(glb)).toBe(true);
  });

  it('gzip when only gzip is offered; identity when nothing is', async () => {
    const g = await get('/heads/male.glb', 'gzip');
    expect(g.headers['content-encoding']).toBe('gzip');
    expect(gunzipSync(g.body).equals(glb)).toBe(true);
    const plain = await get('/heads/male.glb');
    expect(plain.headers['content-encoding']).toBeUndefined();
    expect(plain.body.equals(glb)).toBe(true);
  });

  it('parses Accept-Encoding with q-values', () => {
    expect(pickEncoding('br;q=0, gzip')).toBe('gzip');
    expect(pickEncoding('*')).toBe('br');
    expect(pickEncoding('identity')).toBeNull();
    expect(pickEncoding(undefined)).toBeNull();
    expect(pickEncoding('gzip;q=0, br;q=0')).toBeNull();
  });
});
