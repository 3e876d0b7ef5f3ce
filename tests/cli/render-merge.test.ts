import { mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { defaultJob } from '../../src/cli/render-args.js';
import { expandBatch } from '../../src/cli/render-batch.js';
import {
  batchManifestText,
  manifestEntry,
  setSha256,
  specSha256,
  unshardedCommand,
  type BatchManifest,
} from '../../src/cli/render-manifest.js';
import { mergeShards, parseMergeArgs, planMerge, type ShardFolder } from '../../src/cli/render-merge.js';
import { assignShards } from '../../src/cli/render-shard.js';

const dir = mkdtempSync(join(tmpdir(), 'emoface-merge-'));
const specText = JSON.stringify({ protocol: 'broekens2010', defaults: { size: 64 } });
const specFile = join(dir, 'paper.json');
writeFileSync(specFile, specText);
const jobs = expandBatch(specFile, defaultJob());
const hashes = new Map(jobs.map((j) => [j.headFile, `sha-of-${j.job.head}`] as const));
const entries = jobs.map((j) => manifestEntry(`${j.name}.png`, j.job, j.headFile, hashes));
const provenance = {
  emofaceVersion: '0.1.0',
  chromium: '131.0',
  webglRenderer: 'SwiftShader',
  rendererBuild: 'b'.repeat(64),
};
const command = (extra: string[]) => ['npm', 'run', '-s', 'render', '--', '--batch', 'paper.json', ...extra];

/** The manifests the n shards of the paper's set write (as render.ts does), with folders s1…sn. */
function shards(n: number, over: (m: BatchManifest, i: number) => BatchManifest = (m) => m): ShardFolder[] {
  const split = assignShards(jobs, n);
  const info = { count: n, setSha256: setSha256(entries), set: jobs.map((j) => j.name) };
  return Array.from({ length: n }, (_, k) => ({
    dir: `s${k + 1}`,
    manifest: over(
      {
        ...provenance,
        command: command(['--shard', `${k + 1}/${n}`, '--out', `s${k + 1}`]),
        spec: 'paper.json',
        specSha256: specSha256(specText),
        shard: { index: k + 1, ...info },
        stimuli: entries.filter((_, i) => split[i] === k + 1),
      },
      k + 1,
    ),
  }));
}

const unsharded = batchManifestText({
  ...provenance,
  command: command(['--out', 'all']),
  spec: 'paper.json',
  specSha256: specSha256(specText),
  stimuli: entries,
});
const exists = () => true;

describe('render --merge: the merged manifest', () => {
  it.each([1, 2, 3, 4])('of %i shards is the unsharded run’s manifest, byte for byte', (n) => {
    const plan = planMerge(shards(n), 'all', exists);
    expect(plan.manifestText).toBe(unsharded);
    expect(plan.images.map((i) => i.file)).toEqual(jobs.map((j) => `${j.name}.png`));
  });

  it('does not depend on the order the folders are given in', () => {
    expect(planMerge(shards(3).reverse(), 'all', exists).manifestText).toBe(unsharded);
  });

  it('rewrites the command to the unsharded one: no --shard, the merge’s --out', () => {
    expect(unshardedCommand(command(['--shard', '2/3', '--out', 's2', '--size', '64']), 'all')).toEqual(
      command(['--out', 'all', '--size', '64']),
    );
    expect(unshardedCommand(command(['--shard=2/3', '--out=s2']), 'all')).toEqual(command(['--out=all']));
  });

  it('spec digest ignores formatting and key order', () => {
    expect(specSha256('{ "defaults": { "size": 64 },\r\n "protocol": "broekens2010" }')).toBe(
      specSha256(specText),
    );
  });
});

describe('render --merge refuses, naming what is wrong', () => {
  const refuse = (s: ShardFolder[], message: string | RegExp) =>
    expect(() => planMerge(s, 'all', exists)).toThrow(message);

  it('a missing shard, with its stimuli', () => {
    const s = shards(3);
    refuse(
      [s[0]!, s[2]!],
      '--merge: shard 2/3 missing; 20 of 60 stimuli missing: c1-joy, c1-angry, c1-evil, c2-surprised, c2-afraid and 15 more',
    );
  });

  it('a shard given twice', () => {
    const s = shards(3);
    refuse(
      [s[0]!, s[1]!, { ...s[1]!, dir: 'copy-of-s2' }],
      '--merge: shard 2/3 is given twice: s2 and copy-of-s2',
    );
  });

  it('a stimulus in two shards', () => {
    const [s1, s2] = shards(2);
    const twice = {
      ...s2!,
      manifest: { ...s2!.manifest, stimuli: [s1!.manifest.stimuli[0]!, ...s2!.manifest.stimuli] },
    };
    refuse([s1!, twice], `--merge: ${s1!.manifest.stimuli[0]!.file} is in two shards: s1 and s2`);
    const again = {
      ...s2!,
      manifest: { ...s2!.manifest, stimuli: [...s2!.manifest.stimuli, s2!.manifest.stimuli[0]!] },
    };
    refuse([s1!, again], `--merge: ${s2!.manifest.stimuli[0]!.file} is listed twice in s2/manifest.json`);
  });

  it('shards of different specs', () => {
    const s = shards(2, (m, i) =>
      i === 2 ? { ...m, specSha256: specSha256('{"protocol":"other.json"}') } : m,
    );
    refuse(
      s,
      /^--merge: the shards come from different specs: s1 has spec sha256 [0-9a-f]{12}…, s2 has spec sha256 [0-9a-f]{12}…$/,
    );
  });

  it('a different split, renderer build, Chromium, WebGL renderer or command line', () => {
    refuse(
      shards(2, (m, i) => (i === 2 ? { ...m, shard: { ...m.shard!, count: 3 } } : m)),
      '--merge: the shards come from splits into different numbers of shards: s1 has n = 2, s2 has n = 3',
    );
    refuse(
      shards(2, (m, i) => (i === 2 ? { ...m, rendererBuild: 'c'.repeat(64) } : m)),
      '--merge: the shards come from different renderer builds: s1 has build bbbbbbbbbbbb…, s2 has build cccccccccccc…',
    );
    refuse(
      shards(2, (m, i) => (i === 2 ? { ...m, chromium: '132.0' } : m)),
      '--merge: the shards come from different Chromium versions: s1 has 131.0, s2 has 132.0',
    );
    refuse(
      shards(2, (m, i) => (i === 2 ? { ...m, webglRenderer: 'NVIDIA' } : m)),
      '--merge: the shards come from different WebGL renderers: s1 has "SwiftShader", s2 has "NVIDIA"',
    );
    refuse(
      shards(2, (m, i) => (i === 2 ? { ...m, command: [...m.command, '--light', 'flat'] } : m)),
      /^--merge: the shards come from different command lines: s1 has "--batch paper.json --out all", s2 has "--batch paper.json --out all --light flat"$/,
    );
  });

  it('an entry that is not the set’s (a manifest edited, or a different head)', () => {
    const s = shards(2, (m, i) =>
      i === 1 ? { ...m, stimuli: m.stimuli.map((e, k) => (k === 0 ? { ...e, headSha256: 'other' } : e)) } : m,
    );
    refuse(s, /^--merge: the shards' manifest entries do not add up to their set/);
  });

  it('a missing image', () => {
    expect(() => planMerge(shards(2), 'all', (f) => !f.endsWith('c2-joy.png'))).toThrow(
      /^--merge: s[12]\/c2-joy\.png is missing \(listed in s[12]\/manifest\.json\)$/,
    );
  });

  it('a folder without a shard manifest, and bad arguments', () => {
    const plain = join(dir, 'plain');
    mkdirSync(plain);
    writeFileSync(join(plain, 'manifest.json'), unsharded);
    expect(() => mergeShards({ dirs: [plain], out: join(dir, 'out') })).toThrow(/is not a shard's manifest/);
    expect(() => mergeShards({ dirs: [join(dir, 'none')], out: join(dir, 'out') })).toThrow(
      /has no manifest\.json/,
    );
    expect(() => parseMergeArgs(['--merge', '--out', 'all'])).toThrow(/--merge needs the shards' folders/);
    expect(() => parseMergeArgs(['--merge', 'a', 'b'])).toThrow(/--out <dir> is required with --merge/);
    expect(() => parseMergeArgs(['--merge', 'a', '--out', 'a'])).toThrow(/is one of the shards' folders/);
    expect(() => parseMergeArgs(['--merge', 'a', '--size', '64', '--out', 'b'])).toThrow(
      /--merge takes only shard folders and --out, got "--size"/,
    );
    expect(parseMergeArgs(['--merge', 'a', 'b', '--out=all'])).toEqual({ dirs: ['a', 'b'], out: 'all' });
  });

  it('writes nothing when it refuses', () => {
    const s = shards(2);
    for (const f of s) {
      mkdirSync(join(dir, f.dir), { recursive: true });
      writeFileSync(join(dir, f.dir, 'manifest.json'), batchManifestText(f.manifest));
    }
    const out = join(dir, 'merged');
    expect(() => mergeShards({ dirs: [join(dir, 's1')], out })).toThrow(/shard 2\/2 missing/);
    expect(() => readFileSync(join(out, 'manifest.json'))).toThrow();
  });
});
