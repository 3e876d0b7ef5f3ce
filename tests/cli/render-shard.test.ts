import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { defaultJob, parseRenderArgs, parseShard } from '../../src/cli/render-args.js';
import { expandBatch } from '../../src/cli/render-batch.js';
import { assignShards, shardLoads, stimulusCost } from '../../src/cli/render-shard.js';

const root = new URL('../..', import.meta.url).pathname;
const dir = mkdtempSync(join(tmpdir(), 'emoface-shard-'));
const paperSpec = join(dir, 'paper.json');
writeFileSync(paperSpec, JSON.stringify({ protocol: 'broekens2010', defaults: { size: 512 } }));
const paper = expandBatch(paperSpec, defaultJob());

const cli = (args: string[]) =>
  spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/render.ts', ...args], {
    encoding: 'utf8',
    cwd: root,
  });

describe('--shard i/n', () => {
  it('parses i/n, counted from 1', () => {
    expect(parseShard('1/3')).toEqual({ index: 1, count: 3 });
    expect(parseShard('3/3')).toEqual({ index: 3, count: 3 });
    expect(parseRenderArgs(['--batch', 's.json', '--shard=2/4', '--out', 'd']).shard).toEqual({
      index: 2,
      count: 4,
    });
    expect(parseRenderArgs(['--batch', 's.json', '--out', 'd']).shard).toBeNull();
  });

  it.each(['0/3', '3/2', 'a/b', '1/0', '-1/3', '1.5/3', '1/1001', '', '2'])('refuses %j naming it', (v) => {
    expect(() => parseShard(v)).toThrow(
      `--shard must be i/n with 1 ≤ i ≤ n ≤ 1000 (shard i of n, counted from 1), got ${JSON.stringify(v)}`,
    );
  });

  it('needs --batch and excludes --sheet', () => {
    expect(() => parseRenderArgs(['--shard', '1/2', '--out', 'x.png'])).toThrow(/--shard needs --batch/);
    expect(() => parseRenderArgs(['--batch', 's.json', '--shard', '1/2', '--sheet', '--out', 'd'])).toThrow(
      /--sheet needs the whole set/,
    );
    expect(() => parseRenderArgs(['--batch', 's.json', '--shard', '--out', 'd'])).toThrow(
      /--shard needs a value i\/n/,
    );
  });

  it.each([
    ['0/3', '"0/3"'],
    ['3/2', '"3/2"'],
    ['a/b', '"a/b"'],
  ])('the command prints one line for --shard %s and exits 2, before any browser starts', (v, shown) => {
    const r = cli(['--batch', paperSpec, '--shard', v, '--out', join(dir, 'never')]);
    expect(r.status).toBe(2);
    expect(r.stderr.trim().split('\n')).toEqual([
      `emoface render: --shard must be i/n with 1 ≤ i ≤ n ≤ 1000 (shard i of n, counted from 1), got ${shown}`,
    ]);
  });
});

describe('the split (greedy longest processing time by estimated cost)', () => {
  it('estimates a still by its pixels and light: 20 ms + 97 ms (studio) or 62 ms (flat) per 512² px', () => {
    expect(stimulusCost({ size: 512, light: 'studio' })).toBe(117_000);
    expect(stimulusCost({ size: 512, light: 'flat' })).toBe(82_000);
    expect(stimulusCost({ size: 256, light: 'studio' })).toBe(20_000 + 24_250);
    expect(stimulusCost({ size: 1024, light: 'studio' })).toBe(20_000 + 388_000);
  });

  it.each([
    [2, [30, 30]],
    [3, [20, 20, 20]],
    [4, [15, 15, 15, 15]],
  ])('the paper’s 60 stimuli in %i shards: %j stimuli, equal estimated time', (n, counts) => {
    const shards = assignShards(paper, n);
    const loads = shardLoads(paper, shards, n);
    expect(loads.map((l) => l.stimuli)).toEqual(counts);
    expect(new Set(loads.map((l) => l.cost)).size).toBe(1);
  });

  it('puts every stimulus in exactly one shard, the same one whatever order the set is listed in', () => {
    const mixed = paper.map((j, i) => ({ ...j, job: { ...j.job, size: [128, 256, 512, 1024][i % 4]! } }));
    const a = assignShards(mixed, 3);
    const byName = new Map(mixed.map((j, i) => [j.name, a[i]] as const));
    const reversed = [...mixed].reverse();
    const rotated = [...mixed.slice(17), ...mixed.slice(0, 17)];
    for (const order of [reversed, rotated]) {
      const b = assignShards(order, 3);
      order.forEach((j, i) => expect(b[i]).toBe(byName.get(j.name)));
    }
    expect(a.every((s) => s >= 1 && s <= 3)).toBe(true);
    expect(a).toHaveLength(60);
  });

  it('balances by cost, not by count: one large image against several small ones', () => {
    const set = [
      { name: 'big', job: { size: 1024, light: 'studio' as const } }, // 408 ms
      ...['a', 'b', 'c', 'd', 'e'].map((name) => ({ name, job: { size: 512, light: 'studio' as const } })), // 117 ms each
    ];
    // big → 1 (408 ms); a, b, c → 2 (351 ms); d → 2 (351 < 408: 468 ms); e → 1 (408 < 468: 525 ms).
    expect(assignShards(set, 2)).toEqual([1, 2, 2, 2, 2, 1]);
    const loads = shardLoads(set, assignShards(set, 2), 2);
    expect(loads).toEqual([
      { stimuli: 2, cost: 408_000 + 117_000 },
      { stimuli: 4, cost: 4 * 117_000 },
    ]);
  });

  it('leaves shards empty when there are more shards than stimuli', () => {
    const set = paper.slice(0, 2);
    expect(assignShards(set, 4)).toEqual([1, 2]);
  });
});
