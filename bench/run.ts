/**
 * `npm run bench [-- <name>…] [--quick] [--check]`: runs the benchmarks of issue 8 (all, or the named
 * ones: timing, loading, engine, render, analysis, server, start, observe, viewer, avatar), prints every figure beside its goal, and
 * writes bench/results.json (figures of benchmarks not run are kept from the previous file).
 *
 * `--check` compares with the committed bench/results.json instead of overwriting it, and exits 1 when
 * a figure is 3× worse than the committed one (gross regressions only: these machines are noisy).
 */
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { format } from 'prettier';
import { benchAnalysis } from './analysis.js';
import { benchEngine } from './engine.js';
import { betterOf, met, table, type Figure } from './lib/figures.js';
import { ROOT, machine, type BenchOptions } from './lib/context.js';
import { benchLoading } from './loading.js';
import { benchObserve } from './observe.js';
import { benchRender } from './render.js';
import { benchServer } from './server.js';
import { benchStart } from './start.js';
import { benchTiming } from './timing.js';
import { benchViewer } from './viewer.js';
import { benchAvatar } from './avatar.js';

const BENCHES: Record<string, (o: BenchOptions) => Promise<Figure[]>> = {
  timing: benchTiming,
  loading: benchLoading,
  engine: benchEngine,
  render: benchRender,
  analysis: benchAnalysis,
  server: benchServer,
  start: benchStart,
  observe: benchObserve,
  viewer: benchViewer,
  avatar: benchAvatar,
};

/** bench/results.json. */
export interface Results {
  readonly date: string;
  readonly command: string;
  readonly machine: Record<string, string | number>;
  readonly seconds: Record<string, number>;
  readonly figures: (Figure & { met?: boolean })[];
}

const RESULTS = join(ROOT, 'bench/results.json');
/** How much worse than the committed figure counts as a regression. */
const REGRESSION_FACTOR = 3;

function regressions(now: readonly Figure[], before: readonly Figure[]): string[] {
  const old = new Map(before.map((f) => [f.id, f]));
  const out: string[] = [];
  for (const f of now) {
    const b = old.get(f.id);
    const dir = betterOf(f);
    if (!b || !dir || !(b.value > 0) || !Number.isFinite(f.value)) continue;
    const worse = dir === 'lower' ? f.value / b.value : b.value / f.value;
    if (worse >= REGRESSION_FACTOR)
      out.push(
        `${f.id}: ${f.value} ${f.unit} vs committed ${b.value} ${f.unit} (${worse.toFixed(1)}× worse)`,
      );
  }
  return out;
}

async function main(argv: readonly string[]): Promise<number> {
  const { values, tokens } = parseArgs({
    args: [...argv],
    options: { quick: { type: 'boolean' }, check: { type: 'boolean' } },
    allowPositionals: true,
    strict: false,
    tokens: true,
  });
  const names: string[] = [];
  for (const t of tokens) {
    if (t.kind === 'option' && (t.name === 'quick' || t.name === 'check') && t.value === undefined) continue;
    if (t.kind === 'positional') names.push(t.value);
    else {
      console.error(`bench: unknown option ${argv[t.index]} (known: --quick, --check)`);
      return 2;
    }
  }
  for (const n of names)
    if (!BENCHES[n]) {
      console.error(`bench: unknown benchmark "${n}" (known: ${Object.keys(BENCHES).join(', ')})`);
      return 2;
    }
  const selected = names.length ? names : Object.keys(BENCHES);
  const options: BenchOptions = { quick: values.quick === true, facts: {} };
  const figures: Figure[] = [];
  const seconds: Record<string, number> = {};
  const failed: string[] = [];
  for (const name of selected) {
    console.error(`bench: ${name} …`);
    const t0 = performance.now();
    try {
      figures.push(...(await BENCHES[name]!(options)));
    } catch (err) {
      failed.push(`${name}: ${(err as Error).stack ?? String(err)}`);
      console.error(`bench: ${name} failed: ${(err as Error).message}`);
    }
    seconds[name] = Math.round((performance.now() - t0) / 100) / 10;
    console.error(`bench: ${name} took ${seconds[name]} s`);
  }
  console.log(table(figures));
  const previous: Results | null = existsSync(RESULTS)
    ? (JSON.parse(readFileSync(RESULTS, 'utf8')) as Results)
    : null;
  if (values.check === true) {
    const bad = regressions(figures, previous?.figures ?? []);
    console.log(
      bad.length
        ? `\nregressions (≥ ${REGRESSION_FACTOR}× worse than bench/results.json):\n  ${bad.join('\n  ')}`
        : `\nno figure is ${REGRESSION_FACTOR}× worse than bench/results.json`,
    );
    return bad.length || failed.length ? 1 : 0;
  }
  // A benchmark that failed keeps its previous figures.
  const ran = selected.filter((s) => !failed.some((f) => f.startsWith(`${s}:`)));
  const kept = (previous?.figures ?? []).filter((f) => !ran.some((s) => f.id.startsWith(`${s}.`)));
  const results: Results = {
    date: new Date().toISOString(),
    command: ['npm', 'run', 'bench', ...(argv.length ? ['--', ...argv] : [])].join(' '),
    machine: { ...(names.length ? previous?.machine : {}), ...machine(), ...options.facts },
    seconds: { ...(names.length ? previous?.seconds : {}), ...seconds },
    figures: [...kept, ...figures.map((f) => ({ ...f, ...(met(f) !== undefined ? { met: met(f)! } : {}) }))],
  };
  writeFileSync(RESULTS, await format(JSON.stringify(results), { parser: 'json', filepath: RESULTS }));
  console.error(`bench: wrote ${RESULTS}`);
  if (failed.length) console.error(`bench: failed:\n${failed.join('\n')}`);
  return failed.length ? 1 : 0;
}

main(process.argv.slice(2)).then(
  (code) => process.exit(code),
  (err: unknown) => {
    console.error(err);
    process.exit(1);
  },
);
