import { createReadStream, readFileSync, statSync, type Stats } from 'node:fs';
import type { IncomingMessage, ServerResponse } from 'node:http';
import { extname, join, normalize, sep } from 'node:path';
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

/** Serves GET/HEAD of a file of `root`; returns false when there is none (the caller answers 404). */
export function serveStatic(
  root: string,
  req: IncomingMessage,
  res: ServerResponse,
  urlPath: string,
): boolean {
  const found = resolveStatic(root, urlPath);
  if (!found) return false;
  const ext = extname(found.path).toLowerCase();
  const type = TYPES[ext] ?? 'application/octet-stream';
  const immutable = urlPath.startsWith('/assets/');
  const encoding =
    COMPRESSIBLE.has(ext) && found.stat.size >= MIN_COMPRESS_BYTES
      ? pickEncoding(req.headers['accept-encoding'])
      : null;
  const body = encoding ? compressedFile(found.path, found.stat, encoding) : null;
  res.writeHead(200, {
    'Content-Type': type,
    'Content-Length': body ? body.length : found.stat.size,
    'Cache-Control': immutable ? 'public, max-age=31536000, immutable' : 'no-cache',
    'Last-Modified': found.stat.mtime.toUTCString(),
    ...(COMPRESSIBLE.has(ext) ? { Vary: 'Accept-Encoding' } : {}),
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
