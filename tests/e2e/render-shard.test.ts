import { mkdtempSync, readFileSync, readdirSync, renameSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { main } from '../../src/cli/render.js';

// A small set with both heads, both lights, three sizes and idle motion on and off: sharded in two,
// merged, it must be the unsharded run's folder byte for byte (images and manifest.json).
const dir = mkdtempSync(join(tmpdir(), 'emoface-render-shard-'));
const spec = join(dir, 'small.json');
writeFileSync(
  spec,
  JSON.stringify({
    defaults: { size: 64, light: 'flat' },
    stimuli: [
      { name: 'male-joy', expression: 'joy' },
      { name: 'female-evil', head: 'female', expression: 'evil', intensity: 1.2, size: 96 },
      { name: 'male-lateral', view: 'lateral', idle: false, light: 'studio' },
      { name: 'female-surprised', head: 'female', expression: 'surprised', size: 128, seed: 7 },
      { name: 'male-angry-far', expression: 'angry', distance: 3, idle: false },
    ],
  }),
);
const out = (name: string) => join(dir, name);
const files = (d: string) => readdirSync(d).sort();
const manifest = (d: string) => JSON.parse(readFileSync(join(d, 'manifest.json'), 'utf8'));

beforeAll(async () => {
  // The unsharded run writes `all`, then moves aside, so the merge writes the same --out.
  expect(await main(['--batch', spec, '--out', out('all')])).toBe(0);
  renameSync(out('all'), out('unsharded'));
  for (const i of [1, 2])
    expect(await main(['--batch', spec, '--shard', `${i}/2`, '--out', out(`s${i}`)])).toBe(0);
  expect(await main(['--merge', out('s2'), out('s1'), '--out', out('all')])).toBe(0);
}, 300_000);

describe('render --shard and --merge (2 shards of a 5-stimulus set)', () => {
  it('each shard renders its part of the set and says which shard of which spec it is', () => {
    const [a, b] = [manifest(out('s1')), manifest(out('s2'))];
    expect(a.stimuli.length + b.stimuli.length).toBe(5);
    expect(a.stimuli.length).toBeGreaterThan(0);
    expect(b.stimuli.length).toBeGreaterThan(0);
    for (const [m, i] of [
      [a, 1],
      [b, 2],
    ] as const) {
      expect(m.shard).toMatchObject({
        index: i,
        count: 2,
        set: ['male-joy', 'female-evil', 'male-lateral', 'female-surprised', 'male-angry-far'],
      });
      expect(m.specSha256).toBe(manifest(out('unsharded')).specSha256);
      expect(files(out(`s${i}`))).toEqual(
        ['manifest.json', ...m.stimuli.map((e: { file: string }) => e.file)].sort(),
      );
    }
    expect(a.shard.setSha256).toBe(b.shard.setSha256);
    // Costliest first: the 128 px image to shard 1, the 96 px and the studio one to shard 2, then the rest.
    expect(a.stimuli.map((e: { file: string }) => e.file)).toContain('female-surprised.png');
  });

  it('merged, they are the unsharded run: the same files, byte-identical images and manifest.json', () => {
    expect(files(out('all'))).toEqual(files(out('unsharded')));
    for (const f of files(out('unsharded')))
      expect(readFileSync(join(out('all'), f)).equals(readFileSync(join(out('unsharded'), f))), f).toBe(true);
    expect(manifest(out('all')).command.slice(4)).toEqual(['--', '--batch', spec, '--out', out('all')]);
  });

  it('refuses a merge of one shard with one line naming the missing shard and stimuli', async () => {
    const lines: string[] = [];
    const write = process.stderr.write.bind(process.stderr);
    process.stderr.write = ((s: string) => (lines.push(String(s)), true)) as typeof process.stderr.write;
    try {
      expect(await main(['--merge', out('s1'), '--out', out('partial')])).toBe(2);
    } finally {
      process.stderr.write = write;
    }
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/^emoface render: --merge: shard 2\/2 missing; \d of 5 stimuli missing: /);
  });
});
