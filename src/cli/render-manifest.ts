/**
 * The render command's manifests (`manifest.json` beside a batch's images, `<stem>.manifest.json` beside a
 * sequence): one entry per image with every parameter, and what made them. A batch manifest is written
 * by one function ({@link batchManifestText}) for a whole set, a shard and a merge, so a merge of all
 * shards writes the same bytes as the unsharded run.
 */
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, readdirSync, statSync } from 'node:fs';
import { basename, join, relative, resolve } from 'node:path';
import { canonicalJson } from '../study/canonical.js';
import type { StimulusJob } from './render-args.js';

const ROOT = resolve(import.meta.dirname, '../..');

/** SHA-256 (hex) of bytes or a string. */
export const sha256 = (data: string | Buffer): string => createHash('sha256').update(data).digest('hex');

/** SHA-256 (hex) of a file's bytes. */
export const fileSha256 = (file: string): string => sha256(readFileSync(file));

/** One image of a manifest: its file and every parameter. */
export interface ManifestEntry extends Omit<StimulusJob, 'background'> {
  readonly file: string;
  /** `#rrggbb`. */
  readonly background: string;
  /** The head's file name. */
  readonly headFile: string;
  readonly headSha256: string;
}

/** Manifest entry of one image. @param hashes head file → its SHA-256. */
export function manifestEntry(
  file: string,
  job: StimulusJob,
  headFile: string,
  hashes: ReadonlyMap<string, string>,
): ManifestEntry {
  return {
    file,
    ...job,
    background: `#${job.background.toString(16).padStart(6, '0')}`,
    headFile: basename(headFile),
    headSha256: hashes.get(headFile)!,
  };
}

/** What made a set of images: the same for every image of one run. */
export interface RenderProvenance {
  readonly emofaceVersion: string;
  readonly chromium: string;
  readonly webglRenderer: string;
  /** {@link rendererBuild} of the built page that drew the images. */
  readonly rendererBuild: string;
  /** The command line, `npm run -s render -- …`. */
  readonly command: readonly string[];
}

/** Which shard of which set a shard's manifest holds. */
export interface ShardInfo {
  /** 1-based. */
  readonly index: number;
  readonly count: number;
  /** {@link setSha256} of the whole set. */
  readonly setSha256: string;
  /** The names of the whole set, in its order (so a merge can name what is missing). */
  readonly set: readonly string[];
}

/** A batch's manifest.json. */
export interface BatchManifest extends RenderProvenance {
  /** The spec's file name. */
  readonly spec: string;
  /** {@link specSha256} of the spec. */
  readonly specSha256: string;
  /** Only in a shard's manifest. */
  readonly shard?: ShardInfo;
  /** The images of this folder, in the set's order. */
  readonly stimuli: readonly ManifestEntry[];
}

/**
 * The text of a batch manifest (2-space JSON and a newline), fields in a fixed order; a merge of every
 * shard passes no `shard` and gets the unsharded run's bytes.
 */
export function batchManifestText(m: BatchManifest): string {
  const ordered = {
    emofaceVersion: m.emofaceVersion,
    chromium: m.chromium,
    webglRenderer: m.webglRenderer,
    rendererBuild: m.rendererBuild,
    command: m.command,
    spec: m.spec,
    specSha256: m.specSha256,
    ...(m.shard ? { shard: m.shard } : {}),
    stimuli: m.stimuli,
  };
  return JSON.stringify(ordered, null, 2) + '\n';
}

/**
 * Digest of a spec: SHA-256 of its canonical JSON (keys sorted, no whitespace), so line endings,
 * indentation and key order do not change it.
 */
export function specSha256(specText: string): string {
  return sha256(canonicalJson(JSON.parse(specText)));
}

/** Digest of a whole set: SHA-256 of the canonical JSON of all its manifest entries, in order. */
export function setSha256(entries: readonly ManifestEntry[]): string {
  return sha256(canonicalJson(entries));
}

/**
 * Digest of the renderer build: SHA-256 over the relative paths and SHA-256s of the built page
 * (`dist/<page>`) and every file under `dist/assets/` except source maps, sorted by path. The same
 * sources built with the same dependencies give the same digest on every machine.
 * @param page the built page, relative to dist/ (default `render.html`)
 */
export function rendererBuild(page = 'render.html', dist = join(ROOT, 'dist')): string {
  const files: string[] = [join(dist, page)];
  const walk = (dir: string) => {
    if (!existsSync(dir)) return;
    for (const f of readdirSync(dir)) {
      const p = join(dir, f);
      if (statSync(p).isDirectory()) walk(p);
      else if (!f.endsWith('.map')) files.push(p);
    }
  };
  walk(join(dist, 'assets'));
  const lines = files
    .map((f) => `${relative(dist, f).split('\\').join('/')} ${fileSha256(f)}`)
    .sort((a, b) => (a < b ? -1 : a > b ? 1 : 0));
  return sha256(lines.join('\n'));
}

/**
 * The command an unsharded run writing to `out` would have had: `command` without `--shard i/n` and
 * with `--out out` (in the form it was given: `--out x` or `--out=x`).
 */
export function unshardedCommand(command: readonly string[], out: string): string[] {
  const result: string[] = [];
  for (let i = 0; i < command.length; i++) {
    const a = command[i]!;
    if (a === '--shard') i++;
    else if (a.startsWith('--shard=')) continue;
    else if (a === '--out') {
      result.push(a, out);
      i++;
    } else if (a.startsWith('--out=')) result.push(`--out=${out}`);
    else result.push(a);
  }
  return result;
}
