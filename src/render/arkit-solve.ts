/**
 * Solving an ARKit avatar's map at load, in the browser, when its file embeds none: the face is read
 * from the loaded scene (arkit-face.ts), the anchors located and the map solved by the one
 * implementation in src/engine/ (`fitArkitFace`, as `npm run retarget` does), and the map file
 * (`arkitMapJson`) is kept per file content: in memory for the page's life, and in the browser's
 * Cache Storage (cache `emoface-arkit-maps`) across visits. The key is the SHA-256 of the file's
 * bytes with the map format and {@link ARKIT_SOLVER_VERSION}, so an edited file or a new solver fits
 * again. Without `crypto.subtle` (a page not served from https or localhost) nothing is cached and
 * each load solves (tens of milliseconds for the CC0 fixture; `npm run bench`).
 */
import type { Object3D } from 'three';
import { ARKIT_MAP_FORMAT, ArkitAnchorError, fitArkitFace } from '../engine/index.js';
import { arkitMapJson, type ArkitMapFile } from './arkit.js';
import { sceneArkitFace } from './arkit-face.js';
import { HeadFormatError } from './head.js';

/** Bump when the solver's output for the same file changes: cached maps of older versions are ignored. */
export const ARKIT_SOLVER_VERSION = 1;
/** The Cache Storage cache that keeps solved maps across visits. */
export const ARKIT_MAP_CACHE = 'emoface-arkit-maps';

/** Where a solved map came from. */
export type ArkitMapOrigin = 'solved' | 'memory' | 'browser-cache';

/** A map solved (or found cached) at load. */
export interface SolvedArkitMap {
  readonly json: ArkitMapFile;
  readonly from: ArkitMapOrigin;
  /** Time from the start of the call to the map (ms): the solve, or the cache look-up. */
  readonly ms: number;
}

const memory = new Map<string, Promise<ArkitMapFile>>();

/** SHA-256 of the bytes, hex; undefined where `crypto.subtle` is not available. */
export async function contentKey(bytes: ArrayBuffer): Promise<string | undefined> {
  const subtle = globalThis.crypto?.subtle;
  if (!subtle) return undefined;
  const d = new Uint8Array(await subtle.digest('SHA-256', bytes));
  return Array.from(d, (b) => b.toString(16).padStart(2, '0')).join('');
}

const cacheUrl = (key: string) =>
  new URL(`/.emoface/arkit-map/${key}.json`, globalThis.location?.href ?? 'http://localhost/').href;

async function openCache(): Promise<Cache | undefined> {
  try {
    return await globalThis.caches?.open(ARKIT_MAP_CACHE);
  } catch {
    return undefined; // no Cache Storage here (insecure origin, private mode): memory only
  }
}

/** Empties both caches (memory and Cache Storage), e.g. to measure a cold solve. */
export async function clearArkitMapCache(): Promise<void> {
  memory.clear();
  try {
    await globalThis.caches?.delete(ARKIT_MAP_CACHE);
  } catch {
    /* nothing to clear */
  }
}

function solveScene(scene: Object3D, name: string): ArkitMapFile {
  const face = sceneArkitFace(scene);
  if (!face)
    throw new HeadFormatError(
      'avatar has no mesh with ARKit blendshapes (jawOpen, mouthSmileLeft, …): rig it in the rig editor (rig.html)',
    );
  try {
    const fit = fitArkitFace(face);
    return arkitMapJson(fit, { file: name, mesh: face.mesh.name, vertices: face.vertexCount });
  } catch (e) {
    if (e instanceof ArkitAnchorError)
      throw new HeadFormatError(`ARKit avatar ${name}: ${e.message} (rig.html)`);
    throw e;
  }
}

/**
 * The map of an ARKit avatar that embeds none: cached by content, else solved on `scene` (before it is
 * bound: the scene's world matrices are those of the file).
 * @param bytes the file's bytes (the cache key); null: solve without caching
 * @param name the file's name or URL, stored as the map's `source.file` and named in errors
 * @param now clock in ms (default `performance.now`)
 * @throws {HeadFormatError} when an anchor cannot be located (names the shapes it needs and the rig editor)
 */
export async function arkitMapAtLoad(
  scene: Object3D,
  bytes: ArrayBuffer | null,
  name: string,
  now: () => number = () => performance.now(),
): Promise<SolvedArkitMap> {
  const t0 = now();
  const hash = bytes ? await contentKey(bytes) : undefined;
  if (!hash) {
    const json = solveScene(scene, name);
    return { json, from: 'solved', ms: now() - t0 };
  }
  const key = `${ARKIT_MAP_FORMAT.replace('/', '-')}-s${ARKIT_SOLVER_VERSION}-${hash}`;
  const inMemory = memory.get(key);
  if (inMemory) return { json: await inMemory, from: 'memory', ms: now() - t0 };
  let from: ArkitMapOrigin = 'solved';
  const promise = (async () => {
    const cache = await openCache();
    const hit = await cache?.match(cacheUrl(key)).catch(() => undefined);
    if (hit) {
      try {
        const json = (await hit.json()) as ArkitMapFile;
        if (json.format === ARKIT_MAP_FORMAT) {
          from = 'browser-cache';
          return json;
        }
      } catch {
        /* unreadable entry: solve again */
      }
    }
    const json = solveScene(scene, name);
    await cache
      ?.put(
        cacheUrl(key),
        new Response(JSON.stringify(json), { headers: { 'content-type': 'application/json' } }),
      )
      .catch(() => undefined);
    return json;
  })();
  memory.set(key, promise);
  try {
    const json = await promise;
    return { json, from, ms: now() - t0 };
  } catch (e) {
    memory.delete(key);
    throw e;
  }
}
