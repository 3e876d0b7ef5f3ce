/**
 * The machine observer's check of the head set (docs/heads.md "Validated per head").
 *
 *   tsx scripts/heads-observe.ts spec [--catalogue public/heads/heads.json] > docs/heads-observer.spec.json
 *     the render batch: every head of the catalogue, neutral and the six basic expressions at 2.4,
 *     frontal, 1 m, studio light, 512 px, idle off (as docs/observer-baseline.spec.json)
 *   npm run -s render -- --batch docs/heads-observer.spec.json --out heads-check --sheet
 *   npm run -s observe -- heads-check --out heads-check/observed
 *   tsx scripts/heads-observe.ts report heads-check/observed/observations.json [--write]
 *     prints the markdown table per head; with --write, records each head's neutral reading in the
 *     catalogue (`neutral`: top label, its probability, flagged when the top label is not neutral)
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { parseArgs } from 'node:util';
import type { Heads } from '../src/generated/schema-types.js';
import { validateHeads } from '../src/generated/validators.js';
import { catalogueText } from './heads/catalogue.js';

/** The basic six, in the paper's order, and their observer label. */
export const BASICS: readonly (readonly [string, string])[] = [
  ['joy', 'happy'],
  ['sad', 'sad'],
  ['angry', 'angry'],
  ['surprised', 'surprised'],
  ['disgusted', 'disgusted'],
  ['afraid', 'fearful'],
];
/** The gain of the check (the paper's high intensity). */
export const GAIN = 2.4;

function readCatalogue(path: string): Heads {
  const doc: unknown = JSON.parse(readFileSync(path, 'utf8'));
  if (!validateHeads(doc))
    throw new Error(
      `${path} does not match schemas/heads.schema.json: ${JSON.stringify(validateHeads.errors)}`,
    );
  return doc;
}

/** The render batch spec of the check (heads as paths relative to docs/). */
export function checkSpec(cat: Heads, headsDir = '../public/heads') {
  return {
    defaults: { size: 512, idle: false, distance: 1, view: 'frontal', light: 'studio' },
    stimuli: cat.heads.flatMap((h) => [
      { name: `${h.id}-neutral`, head: `${headsDir}/${h.file}`, expression: 'neutral' },
      ...BASICS.map(([e]) => ({
        name: `${h.id}-${e}-${GAIN}`,
        head: `${headsDir}/${h.file}`,
        expression: e,
        intensity: GAIN,
      })),
    ]),
  };
}

interface Observation {
  readonly file: string;
  readonly top: string;
  readonly probabilities: Readonly<Record<string, number>>;
}

/** One head's row: the top label and probability of neutral and each basic, and the target probability. */
export interface HeadRow {
  readonly id: string;
  readonly cells: readonly { expression: string; top: string; score: number; target: number; hit: boolean }[];
}

/** The rows of the check, per catalogue head, from observations.json (images named by checkSpec). */
export function checkRows(cat: Heads, observations: readonly Observation[]): HeadRow[] {
  const byName = new Map(observations.map((o) => [basename(o.file).replace(/\.png$/, ''), o]));
  return cat.heads.map((h) => ({
    id: h.id,
    cells: [['neutral', 'neutral'] as const, ...BASICS].map(([e, label]) => {
      const name = e === 'neutral' ? `${h.id}-neutral` : `${h.id}-${e}-${GAIN}`;
      const o = byName.get(name);
      // The observer leaves out an image in which it finds no face (src/cli/observe.ts): a miss.
      if (!o) {
        if (e === 'neutral') throw new Error(`observations have no image ${name}.png (no face found?)`);
        return { expression: e, top: 'no face', score: 0, target: 0, hit: false };
      }
      return {
        expression: e,
        top: o.top,
        score: o.probabilities[o.top]!,
        target: o.probabilities[label]!,
        hit: o.top === label,
      };
    }),
  }));
}

/** The markdown table: one row per head, a cell per expression (✓ top label probability / target probability). */
export function checkTable(rows: readonly HeadRow[]): string {
  const exprs = rows[0]!.cells.map((c) => c.expression);
  const lines = [
    `| head | ${exprs.map((e) => (e === 'neutral' ? e : `${e} ${GAIN}`)).join(' | ')} | basic six read right |`,
    `|---|${exprs.map(() => '---').join('|')}|---:|`,
  ];
  for (const r of rows) {
    const cell = (c: HeadRow['cells'][number]) =>
      `${c.hit ? '✓ ' : ''}${c.top} ${c.score.toFixed(2)}${c.hit ? '' : ` / ${c.target.toFixed(2)}`}`;
    const hits = r.cells.filter((c) => c.expression !== 'neutral' && c.hit).length;
    lines.push(`| ${r.id} | ${r.cells.map(cell).join(' | ')} | ${hits} of 6 |`);
  }
  return lines.join('\n') + '\n';
}

function main(): void {
  const [command, ...rest] = process.argv.slice(2);
  const { values, positionals } = parseArgs({
    args: rest,
    allowPositionals: true,
    options: {
      catalogue: { type: 'string', default: 'public/heads/heads.json' },
      write: { type: 'boolean', default: false },
    },
  });
  const cat = readCatalogue(values.catalogue);
  if (command === 'spec') {
    process.stdout.write(JSON.stringify(checkSpec(cat), null, 2) + '\n');
    return;
  }
  if (command === 'report' && positionals.length === 1) {
    const doc = JSON.parse(readFileSync(positionals[0]!, 'utf8')) as { images: Observation[] };
    const rows = checkRows(cat, doc.images);
    process.stdout.write(checkTable(rows));
    if (values.write) {
      const neutral = new Map(rows.map((r) => [r.id, r.cells[0]!]));
      const next: Heads = {
        ...cat,
        heads: cat.heads.map((h) => {
          const n = neutral.get(h.id)!;
          return {
            ...h,
            neutral: { reads: n.top, score: Number(n.score.toFixed(3)), flagged: n.top !== 'neutral' },
          };
        }),
      };
      if (!validateHeads(next)) throw new Error('the updated catalogue does not validate');
      writeFileSync(values.catalogue, catalogueText(next));
      process.stderr.write(`${values.catalogue}: neutral readings of ${rows.length} heads written\n`);
    }
    return;
  }
  process.stderr.write(
    'usage: tsx scripts/heads-observe.ts spec [--catalogue FILE] | report observations.json [--write] [--catalogue FILE]\n',
  );
  process.exit(2);
}

main();
