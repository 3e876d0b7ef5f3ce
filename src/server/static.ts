/**
 * The project's one static file server: the results server's pages (src/server/app.ts) and a loopback
 * server for the render command, the benchmarks and the tests ({@link startStaticServer}). One MIME table;
 * no directory listing; no path leaves the root.
 */
import { createReadStream, readFileSync, statSync, type Stats } from 'node:fs';
import { createServer, type IncomingMessage, type ServerResponse } from 'node:http';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { brotliCompressSync, constants, gzipSync } from 'node:zlib';

const TYPES: Readonly<Record<string, string>> = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
  '.bin': 'application/octet-stream',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.jpeg': 'image/jpeg',
  '.webp': 'image/webp',
  '.ktx2': 'image/ktx2',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/plain; charset=utf-8',
  '.wasm': 'application/wasm',
  '.woff2': 'font/woff2',
};

/** Types worth compressing (text and glTF; images and fonts are compressed already). */
const COMPRESSIBLE = new Set([
  '.html',
  '.js',
  '.mjs',
  '.css',
  '.json',
  '.map',
  '.glb',
  '.gltf',
  '.bin',
  '.svg',
  '.txt',
  '.md',
  '.wasm',
]);

/** Files smaller than this are sent as they are. */
const MIN_COMPRESS_BYTES = 1024;

/** Compressed copies, made once per file version (path, size, mtime) and encoding. */
const compressed = new Map<string, Buffer>();

/**
 * The encoding to answer with for an Accept-Encoding header: brotli, else gzip, else none.
 * A coding with q=0 is refused.
 */
export function pickEncoding(accept: string | undefined): 'br' | 'gzip' | null {
  const offered = new Map<string, number>();
  for (const part of (accept ?? '').toLowerCase().split(',')) {
    const [name, ...params] = part.trim().split(';');
    if (!name) continue;
    const q = params.map((x) => x.trim()).find((x) => x.startsWith('q='));
    offered.set(name, q ? Number(q.slice(2)) : 1);
  }
  const ok = (c: string) => (offered.get(c) ?? offered.get('*') ?? 0) > 0;
  return ok('br') ? 'br' : ok('gzip') ? 'gzip' : null;
}

/** The compressed bytes of a file (cached in memory; static files do not change while served). */
function compressedFile(path: string, stat: Stats, encoding: 'br' | 'gzip'): Buffer {
  const key = `${encoding}:${path}:${stat.size}:${stat.mtimeMs}`;
  let out = compressed.get(key);
  if (!out) {
    const raw = readFileSync(path);
    out =
      encoding === 'br'
        ? brotliCompressSync(raw, {
            params: { [constants.BROTLI_PARAM_QUALITY]: 9, [constants.BROTLI_PARAM_SIZE_HINT]: raw.length },
          })
        : gzipSync(raw, { level: 9 });
    compressed.set(key, out);
  }
  return out;
}

function fileAt(path: string): Stats | undefined {
  try {
    const s = statSync(path);
    return s.isFile() ? s : undefined;
  } catch {
    return undefined;
  }
}

/**
 * The file under `root` that `urlPath` names: the file itself, `<dir>/index.html`, or `<path>.html`
 * (so /study serves study.html). Undefined when there is none or the path leaves `root`.
 */
export function resolveStatic(root: string, urlPath: string): { path: string; stat: Stats } | undefined {
  let decoded: string;
  try {
    decoded = decodeURIComponent(urlPath);
  } catch {
    return undefined;
  }
  if (decoded.includes('\0')) return undefined;
  const base = normalize(join(root, decoded));
  if (base !== root && !base.startsWith(root + sep)) return undefined;
  for (const candidate of [base, join(base, 'index.html'), base + '.html']) {
    if (!candidate.startsWith(root + sep)) continue;
    const stat = fileAt(candidate);
    if (stat) return { path: candidate, stat };
  }
  return undefined;
}

/** How {@link serveStatic} answers. */
export interface StaticOptions {
  /**
   * Compress text and glTF files of 1 KiB or more by Accept-Encoding (brotli, else gzip), cached in
   * memory. Default true.
   */
  readonly compress?: boolean;
  /**
   * `revalidate` (default): `no-cache`, and a year `immutable` for /assets/ (Vite's hashed files).
   * `no-store`: nothing is cached (a loopback server whose files may change between runs).
   */
  readonly cache?: 'revalidate' | 'no-store';
  /** Extra files served under fixed URL paths (URL path → file), outside `root`. Default none. */
  readonly extra?: ReadonlyMap<string, string>;
}

/** Serves GET/HEAD of a file of `root`; returns false when there is none (the caller answers 404). */
export function serveStatic(
  root: string,
  req: IncomingMessage,
  res: ServerResponse,
  urlPath: string,
  o: StaticOptions = {},
): boolean {
  const extra = o.extra?.get(urlPath);
  const stat = extra === undefined ? undefined : fileAt(extra);
  const found = extra !== undefined && stat ? { path: extra, stat } : resolveStatic(root, urlPath);
  if (!found) return false;
  const ext = extname(found.path).toLowerCase();
  const type = TYPES[ext] ?? 'application/octet-stream';
  const compress = (o.compress ?? true) && COMPRESSIBLE.has(ext);
  const immutable = urlPath.startsWith('/assets/');
  const encoding =
    compress && found.stat.size >= MIN_COMPRESS_BYTES ? pickEncoding(req.headers['accept-encoding']) : null;
  const body = encoding ? compressedFile(found.path, found.stat, encoding) : null;
  res.writeHead(200, {
    'Content-Type': type,
    'Content-Length': body ? body.length : found.stat.size,
    'Cache-Control':
      o.cache === 'no-store' ? 'no-store' : immutable ? 'public, max-age=31536000, immutable' : 'no-cache',
    'Last-Modified': found.stat.mtime.toUTCString(),
    ...(compress ? { Vary: 'Accept-Encoding' } : {}),
    ...(encoding ? { 'Content-Encoding': encoding } : {}),
  });
  if (req.method === 'HEAD') {
    res.end();
    return true;
  }
  if (body) {
    res.end(body);
    return true;
  }
  const stream = createReadStream(found.path);
  stream.on('error', () => res.destroy());
  stream.pipe(res);
  return true;
}

/**
 * Serves `root` (and `o.extra`) on 127.0.0.1 at a free port: 404 for anything else. For the render
 * command, the benchmarks and the tests; by default uncompressed and uncached, as a local disk would be.
 * @param o - default `{ compress: false, cache: 'no-store' }`
 * @returns the base URL (no trailing slash) and a function that stops the server
 */
export async function startStaticServer(
  root: string,
  o: StaticOptions = {},
): Promise<{ url: string; close: () => Promise<void> }> {
  const base = resolve(root);
  const options: StaticOptions = { compress: false, cache: 'no-store', ...o };
  const server = createServer((req, res) => {
    const path = new URL(req.url ?? '/', 'http://x').pathname;
    if (!serveStatic(base, req, res, path, options)) res.writeHead(404).end('not found');
  });
  await new Promise<void>((ok) => server.listen(0, '127.0.0.1', ok));
  const address = server.address();
  if (!address || typeof address === 'string') throw new Error('static server has no address');
  return {
    url: `http://127.0.0.1:${address.port}`,
    close: () => new Promise((ok) => server.close(() => ok())),
  };
}
