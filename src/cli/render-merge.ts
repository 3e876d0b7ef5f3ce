/**
 * `npm run -s render -- --merge dirA dirB … --out all`: merges the folders of `--shard i/n` runs into
 * the folder the unsharded run would have written (its images and a byte-identical manifest.json). It
 * refuses, with one line naming the problem, shards of different specs, sets, options or renderer
 * builds, a shard given twice or missing, and a stimulus missing, duplicated or without its image.
 */
import { copyFileSync, existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { UsageError } from './render-args.js';
import {
  batchManifestText,
  setSha256,
  unshardedCommand,
  type BatchManifest,
  type ManifestEntry,
} from './render-manifest.js';

/** Parsed `--merge dirA dirB … --out all`. */
export interface MergeArgs {
  readonly dirs: readonly string[];
  /** As given (it goes into the merged manifest's command). */
  readonly out: string;
}

export const MERGE_USAGE = 'usage: npm run -s render -- --merge <shard dir> <shard dir> … --out <dir>';

/** Parses the merge command line (without node and script). @throws UsageError */
export function parseMergeArgs(argv: readonly string[]): MergeArgs {
  const dirs: string[] = [];
  let out: string | null = null;
  let merging = false;
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i]!;
    if (a === '--merge') merging = true;
    else if (a === '--out' || a.startsWith('--out=')) {
      const v = a === '--out' ? argv[++i] : a.slice('--out='.length);
      if (!v || v.startsWith('--')) throw new UsageError('--out needs a folder for the merged set');
      out = v;
      merging = false;
    } else if (a.startsWith('--'))
      throw new UsageError(
        `--merge takes only shard folders and --out, got ${JSON.stringify(a)}\n${MERGE_USAGE}`,
      );
    else if (merging) dirs.push(a);
    else throw new UsageError(`unexpected argument ${JSON.stringify(a)}\n${MERGE_USAGE}`);
  }
  if (dirs.length === 0) throw new UsageError(`--merge needs the shards' folders\n${MERGE_USAGE}`);
  if (!out) throw new UsageError('--out <dir> is required with --merge');
  const target = resolve(out);
  const same = dirs.find((d) => resolve(d) === target);
  if (same)
    throw new UsageError(`--out ${JSON.stringify(out)} is one of the shards' folders; merge into a new one`);
  return { dirs, out };
}

/** A shard's folder and its manifest. */
export interface ShardFolder {
  readonly dir: string;
  readonly manifest: BatchManifest;
}

/** Reads a shard folder's manifest.json. @throws UsageError naming the folder */
export function readShardFolder(dir: string): ShardFolder {
  const file = join(dir, 'manifest.json');
  if (!existsSync(file))
    throw new UsageError(`--merge: ${dir} has no manifest.json (not a render --batch folder)`);
  let manifest: BatchManifest;
  try {
    manifest = JSON.parse(readFileSync(file, 'utf8')) as BatchManifest;
  } catch (err) {
    throw new UsageError(`--merge: ${file} is not valid JSON: ${(err as Error).message}`);
  }
  if (!manifest || typeof manifest !== 'object' || !Array.isArray(manifest.stimuli))
    throw new UsageError(`--merge: ${file} is not a render --batch manifest (no "stimuli")`);
  if (!manifest.shard || !Array.isArray(manifest.shard.set))
    throw new UsageError(
      `--merge: ${file} is not a shard's manifest (no "shard"; render with --batch … --shard i/n)`,
    );
  return { dir, manifest };
}

/** At most five names, then how many more. */
function some(names: readonly string[]): string {
  const head = names.slice(0, 5).join(', ');
  return names.length > 5 ? `${head} and ${names.length - 5} more` : head;
}

const short = (hex: string) => String(hex).slice(0, 12);

/** The merge of some shards: the merged manifest's text and each image's source file. */
export interface MergePlan {
  readonly manifestText: string;
  readonly images: readonly { readonly from: string; readonly file: string }[];
}

/**
 * Checks that the shards are the whole of one set, made alike, and returns the merge.
 * @param exists whether an image file exists (default: the file system)
 * @throws UsageError naming what is missing, duplicated or mismatched
 */
export function planMerge(
  shards: readonly ShardFolder[],
  out: string,
  exists: (file: string) => boolean = existsSync,
): MergePlan {
  const first = shards[0]!;
  const f = first.manifest;
  const same = (what: string, get: (m: BatchManifest) => unknown, show = (v: unknown) => String(v)) => {
    for (const s of shards.slice(1)) {
      const a = get(f);
      const b = get(s.manifest);
      if (JSON.stringify(a) !== JSON.stringify(b))
        throw new UsageError(
          `--merge: the shards come from ${what}: ${first.dir} has ${show(a)}, ${s.dir} has ${show(b)}`,
        );
    }
  };
  same(
    'different specs',
    (m) => m.specSha256,
    (v) => `spec sha256 ${short(String(v))}…`,
  );
  same(
    'different sets',
    (m) => m.shard!.setSha256,
    (v) => `set sha256 ${short(String(v))}…`,
  );
  same(
    'splits into different numbers of shards',
    (m) => m.shard!.count,
    (v) => `n = ${String(v)}`,
  );
  same('different emoface versions', (m) => m.emofaceVersion);
  same(
    'different renderer builds',
    (m) => m.rendererBuild,
    (v) => `build ${short(String(v))}…`,
  );
  same('different Chromium versions', (m) => m.chromium);
  same(
    'different WebGL renderers',
    (m) => m.webglRenderer,
    (v) => JSON.stringify(v),
  );
  same(
    'different command lines',
    (m) => unshardedCommand(m.command, out),
    (v) => JSON.stringify((v as string[]).slice(5).join(' ')),
  );

  const count = f.shard!.count;
  const byIndex = new Map<number, string>();
  for (const s of shards) {
    const i = s.manifest.shard!.index;
    const other = byIndex.get(i);
    if (other !== undefined)
      throw new UsageError(`--merge: shard ${i}/${count} is given twice: ${other} and ${s.dir}`);
    byIndex.set(i, s.dir);
  }
  const set = f.shard!.set;
  const position = new Map(set.map((name, k) => [name, k] as const));
  const found = new Map<string, { entry: ManifestEntry; dir: string }>();
  for (const s of shards) {
    for (const entry of s.manifest.stimuli) {
      const name = entry.file.replace(/\.png$/, '');
      if (!position.has(name))
        throw new UsageError(`--merge: ${s.dir} has ${entry.file}, which is not in the set of its spec`);
      const other = found.get(name);
      if (other)
        throw new UsageError(
          other.dir === s.dir
            ? `--merge: ${entry.file} is listed twice in ${join(s.dir, 'manifest.json')}`
            : `--merge: ${entry.file} is in two shards: ${other.dir} and ${s.dir}`,
        );
      found.set(name, { entry, dir: s.dir });
    }
  }
  const missingShards = Array.from({ length: count }, (_, k) => k + 1).filter((i) => !byIndex.has(i));
  const missing = set.filter((name) => !found.has(name));
  if (missingShards.length || missing.length)
    throw new UsageError(
      `--merge: ${missingShards.length ? `shard ${missingShards.map((i) => `${i}/${count}`).join(', ')} missing; ` : ''}` +
        `${missing.length} of ${set.length} stimuli missing: ${some(missing)}`,
    );
  const merged = set.map((name) => found.get(name)!);
  for (const m of merged) {
    const from = join(m.dir, m.entry.file);
    if (!exists(from)) throw new UsageError(`--merge: ${from} is missing (listed in ${m.dir}/manifest.json)`);
  }
  const stimuli = merged.map((m) => m.entry);
  if (setSha256(stimuli) !== f.shard!.setSha256)
    throw new UsageError(
      `--merge: the shards' manifest entries do not add up to their set (set sha256 ${short(f.shard!.setSha256)}…); was a manifest edited?`,
    );
  const manifestText = batchManifestText({
    emofaceVersion: f.emofaceVersion,
    chromium: f.chromium,
    webglRenderer: f.webglRenderer,
    rendererBuild: f.rendererBuild,
    command: unshardedCommand(f.command, out),
    spec: f.spec,
    specSha256: f.specSha256,
    stimuli,
  });
  return {
    manifestText,
    images: merged.map((m) => ({ from: join(m.dir, m.entry.file), file: m.entry.file })),
  };
}

/** Runs the merge: checks, copies the images into `out`, then writes manifest.json. Returns the count. */
export function mergeShards(args: MergeArgs): number {
  const shards = args.dirs.map(readShardFolder);
  const plan = planMerge(shards, args.out);
  const outDir = resolve(args.out);
  mkdirSync(outDir, { recursive: true });
  for (const img of plan.images) copyFileSync(img.from, join(outDir, img.file));
  writeFileSync(join(outDir, 'manifest.json'), plan.manifestText);
  return plan.images.length;
}
