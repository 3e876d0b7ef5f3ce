/**
 * Sharding of a stimulus set (`npm run -s render -- --batch spec.json --shard i/n`): which stimuli shard
 * i of n renders. Pure (no I/O): the split depends only on the stimuli's names and parameters, so every
 * machine computes the same one, whatever order files were listed or read in.
 */
import type { StimulusJob } from './render-args.js';

/**
 * Estimated time of one still, in microseconds: 20 ms per image (PNG encoding and the round trip to
 * Node) plus the drawing, proportional to the pixels: 97 ms (studio light) or 62 ms (flat) per 512² px,
 * the in-page figures of docs/rendering.md on SwiftShader. A batch renders one frame and one view per
 * stimulus, so frames × views is 1. An integer, so every machine sums the same numbers.
 */
export function stimulusCost(job: Pick<StimulusJob, 'size' | 'light'>): number {
  const perMegapixel = job.light === 'flat' ? 62_000 : 97_000;
  return 20_000 + Math.round((perMegapixel * job.size * job.size) / (512 * 512));
}

/** Code-unit order: the same on every machine (localeCompare depends on the locale). */
const byCodeUnits = (a: string, b: string) => (a < b ? -1 : a > b ? 1 : 0);

/**
 * Splits a set into `count` shards balanced by {@link stimulusCost}: greedy longest processing time
 * first. The stimuli, costliest first (ties by name), each go to the shard with the least estimated time
 * so far (ties: the lowest shard). Returns each stimulus's shard (1-based), in the set's order.
 * @param stimuli the whole set: unique names and their jobs.
 */
export function assignShards(
  stimuli: readonly { readonly name: string; readonly job: Pick<StimulusJob, 'size' | 'light'> }[],
  count: number,
): number[] {
  const cost = stimuli.map((s) => stimulusCost(s.job));
  const order = stimuli
    .map((_, i) => i)
    .sort((a, b) => cost[b]! - cost[a]! || byCodeUnits(stimuli[a]!.name, stimuli[b]!.name));
  const load = new Array<number>(count).fill(0);
  const shard = new Array<number>(stimuli.length);
  for (const i of order) {
    let best = 0;
    for (let k = 1; k < count; k++) if (load[k]! < load[best]!) best = k;
    load[best]! += cost[i]!;
    shard[i] = best + 1;
  }
  return shard;
}

/** Estimated time (µs, {@link stimulusCost}) and number of stimuli of each shard, for the log and docs. */
export function shardLoads(
  stimuli: readonly { readonly job: Pick<StimulusJob, 'size' | 'light'> }[],
  shards: readonly number[],
  count: number,
): { stimuli: number; cost: number }[] {
  const out = Array.from({ length: count }, () => ({ stimuli: 0, cost: 0 }));
  stimuli.forEach((s, i) => {
    const o = out[shards[i]! - 1]!;
    o.stimuli++;
    o.cost += stimulusCost(s.job);
  });
  return out;
}
