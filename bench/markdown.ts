/**
 * `npx tsx bench/markdown.ts`: bench/results.json as the Markdown tables of docs/benchmarks.md
 * (machine, then figure / goal / measured / met, then the method notes of each figure).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fmt, met, type Figure } from './lib/figures.js';
import { ROOT } from './lib/context.js';

interface Results {
  date: string;
  command: string;
  machine: Record<string, string | number>;
  seconds: Record<string, number>;
  figures: Figure[];
}

const r = JSON.parse(readFileSync(join(ROOT, 'bench/results.json'), 'utf8')) as Results;
const cell = (s: string) => s.replace(/\|/g, '\\|');
const out: string[] = [];
out.push(`Run ${r.date} with \`${r.command}\`.`, '');
out.push('| machine | |', '|---|---|');
for (const [k, v] of Object.entries(r.machine)) out.push(`| ${k} | ${cell(String(v))} |`);
out.push(
  `| seconds per benchmark | ${Object.entries(r.seconds)
    .map(([k, v]) => `${k} ${v}`)
    .join(', ')} |`,
  '',
);
out.push('| § | figure | goal | measured | met |', '|---|---|---|---|---|');
for (const f of r.figures) {
  const m = met(f);
  out.push(
    `| ${f.section} | ${cell(f.label)} | ${f.goal ? `${f.goal.op === '<=' ? '≤' : '≥'} ${fmt(f.goal.value, f.digits)} ${f.unit}` : '—'} | ${fmt(f.value, f.digits)} ${f.unit} | ${m === undefined ? '' : m ? 'yes' : '**no**'} |`,
  );
}
out.push('', '| figure | spread and method |', '|---|---|');
for (const f of r.figures) if (f.detail) out.push(`| \`${f.id}\` | ${cell(f.detail)} |`);
console.log(out.join('\n'));
