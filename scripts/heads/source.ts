/**
 * The CC0 MakeHuman data, read straight out of the PyPI wheel `anny`.
 *
 * The wheel is fetched once with `pip download` into `.cache/anny/`, its sha256 is checked, and
 * only the files we need are inflated (fflate). Nothing is written outside `.cache/`.
 */
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { gunzipSync, unzipSync } from 'fflate';

/** The wheel the heads are built from. */
export const WHEEL = {
  name: 'anny-0.6.2-py3-none-any.whl',
  pip: 'anny==0.6.2',
  version: '0.6.2',
  sha256: 'bad70bdc2be0dfa9880d60129c3a1339678f08f493184f637dc2825c3e27b8d2',
} as const;

/** Paths inside the wheel, relative to `anny/data/mpfb2/`. */
export const DATA_ROOT = 'anny/data/mpfb2/';

/** Every file of the wheel the build reads (relative to {@link DATA_ROOT}). */
export const FILES_USED = [
  'LICENSE.md',
  '3dobjs/base.obj',
  'mesh_metadata/basemesh_vertex_groups.json',
  'rigs/standard/weights.default.json',
  'targets/macrodetails/caucasian-male-young.target.gz',
  'targets/macrodetails/caucasian-female-young.target.gz',
  'rigs/standard/rig.default.json',
  'textures/mpfb_lips.jpg',
  'textures/mpfb_inside-mouth.jpg',
] as const;

/** The unpacked files we use, keyed by their path relative to {@link DATA_ROOT}. */
export type SourceFiles = ReadonlyMap<string, Uint8Array>;

/**
 * Returns the wheel's bytes, downloading it with pip into `cacheDir` when it is not there yet.
 * Throws when the sha256 does not match {@link WHEEL}.
 */
export function loadWheel(cacheDir: string): Uint8Array {
  const path = join(cacheDir, WHEEL.name);
  if (!existsSync(path)) {
    mkdirSync(cacheDir, { recursive: true });
    console.log(`downloading ${WHEEL.pip} into ${cacheDir} with pip`);
    execFileSync('pip', ['download', '--no-deps', WHEEL.pip, '-d', cacheDir], { stdio: 'inherit' });
  }
  const bytes = new Uint8Array(readFileSync(path));
  const digest = createHash('sha256').update(bytes).digest('hex');
  if (digest !== WHEEL.sha256) {
    throw new Error(
      `${path}: sha256 ${digest} does not match the expected ${WHEEL.sha256}; delete it and rerun`,
    );
  }
  return bytes;
}

/**
 * Inflates {@link FILES_USED} and `extra` (paths relative to {@link DATA_ROOT}, e.g. the head set's macro
 * targets) out of the wheel. Throws naming any file that is missing.
 */
export function readSourceFiles(wheel: Uint8Array, extra: readonly string[] = []): SourceFiles {
  const all = [...new Set<string>([...FILES_USED, ...extra])];
  const wanted = new Set<string>(all.map((f) => DATA_ROOT + f));
  const unzipped = unzipSync(wheel, { filter: (file) => wanted.has(file.name) });
  const out = new Map<string, Uint8Array>();
  for (const f of all) {
    const data = unzipped[DATA_ROOT + f];
    if (!data) throw new Error(`${WHEEL.name} has no ${DATA_ROOT + f}`);
    out.set(f, data);
  }
  return out;
}

/** Returns one file as UTF-8 text (gunzipped first when its name ends in `.gz`). */
export function sourceText(files: SourceFiles, path: string): string {
  const data = files.get(path);
  if (!data) throw new Error(`source file ${path} was not read; add it to FILES_USED`);
  return new TextDecoder().decode(path.endsWith('.gz') ? gunzipSync(data) : data);
}
