/**
 * `npm run -s observe -- <PNG files…> --out <dir>` and `npm run -s observe -- --batch <spec.json> --out <dir>`:
 * a machine observer for stimuli, before paying participants. Runs the face-api expression network in
 * headless Chromium on each image and writes <dir>/observations.json, observations.md and confusion.png.
 * See docs/observer.md. Exit codes: 0 when at least one face was observed; 1 when none was (nothing
 * written) or Chromium is missing; 2 for bad arguments.
 */
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { UsageError, parseObserveArgs, type ObserveArgs } from './observe-args.js';
import {
  confusionOf,
  markdownTable,
  qualityOf,
  topLabel,
  type Observation,
  type Probabilities,
} from './observe-confusion.js';
import { resolveInputs, type Skipped } from './observe-input.js';
import { OBSERVER_LABELS, OBSERVER_TARGETS } from './observe-labels.js';
import { openObserverSession, type ObserverModel, type ObserverSession } from './observe-session.js';
import { main as renderMain } from './render.js';

const log = (msg: string) => process.stderr.write(`${msg}\n`);
const say = (msg: string) => log(`emoface observe: ${msg}`);
const seconds = (from: bigint, to: bigint) => Number(to - from) / 1e9;

/** One observed image as written to observations.json. */
interface ObservedImage extends Observation {
  /** Face detection score, 0–1. */
  readonly score: number;
  /** Face box, pixels. */
  readonly box: { x: number; y: number; width: number; height: number };
}

/** Scales the seven probabilities to sum to 1 (the network's softmax is off by float rounding). */
function normalised(p: Probabilities): Probabilities {
  const sum = OBSERVER_LABELS.reduce((s, l) => s + p[l], 0);
  return Object.fromEntries(OBSERVER_LABELS.map((l) => [l, p[l] / sum])) as Probabilities;
}

/** The images a render batch wrote, from its manifest. */
function renderedImages(out: string): string[] {
  const manifest = JSON.parse(readFileSync(join(out, 'manifest.json'), 'utf8')) as {
    stimuli: { file: string }[];
  };
  return manifest.stimuli.map((s) => join(out, s.file));
}

/** Observes every image of the session; sets aside non-images and images without a face. */
async function observeImages(
  session: ObserverSession,
  inputs: ReturnType<typeof resolveInputs>['inputs'],
  minConfidence: number,
  skipped: Skipped[],
): Promise<ObservedImage[]> {
  const observed: ObservedImage[] = [];
  for (const [k, input] of inputs.entries()) {
    const r = await session.observe(k);
    if (r.kind !== 'face') {
      const reason =
        r.kind === 'not-image'
          ? 'not an image (the browser cannot decode it)'
          : `no face detected (${r.width}×${r.height} px, min confidence ${minConfidence})`;
      skipped.push({ file: input.file, reason });
      say(`${input.file}: ${reason}`);
      continue;
    }
    const probabilities = normalised(r.probabilities);
    const top = topLabel(probabilities);
    observed.push({
      file: input.file,
      expression: input.expression,
      probabilities,
      top,
      score: r.score,
      box: r.box,
    });
    log(
      `[${k + 1}/${inputs.length}] ${input.file}: ${top} ${probabilities[top].toFixed(2)}` +
        ` (shows ${input.expression ?? 'unknown'})`,
    );
  }
  return observed;
}

/** The markdown report: the model, the table and the files set aside. */
function report(model: ObserverModel, table: string, n: number, skipped: readonly Skipped[]): string {
  const lines = [
    '# Machine observer',
    '',
    `${model.name} ${model.version}; ${model.detector}; tfjs ${model.tfjs} (${model.backend}); Chromium ${model.chromium}.`,
    '',
    `${n} image(s) observed. Cells: mean probability of each observer label; **bold**: the target label(s)`,
    '(a blend is read as its components). quality = target / (average × 7), the paper’s recognition coefficient.',
    '',
    table,
    '![confusion heat-map](confusion.png)',
  ];
  if (skipped.length)
    lines.push('', '## Not observed', '', ...skipped.map((s) => `- ${s.file}: ${s.reason}`));
  return lines.join('\n') + '\n';
}

/** Observes the given paths and writes the outputs into `args.out`. Returns the exit code. */
async function observe(
  args: ObserveArgs,
  paths: readonly string[],
  argv: readonly string[],
): Promise<number> {
  const { inputs, skipped } = resolveInputs(paths, say);
  for (const s of skipped) say(`${s.file}: ${s.reason}`);
  if (!inputs.length) {
    say('nothing could be read; nothing written');
    return 1;
  }
  const t0 = process.hrtime.bigint();
  let session: ObserverSession;
  try {
    session = await openObserverSession(
      inputs.map((i) => i.path),
      args,
    );
  } catch (err) {
    say((err as Error).message.split('\n')[0]!);
    return 1;
  }
  const t1 = process.hrtime.bigint();
  try {
    const observed = await observeImages(session, inputs, args.minConfidence, skipped);
    const t2 = process.hrtime.bigint();
    if (!observed.length) {
      say('no face was found in any image; nothing written');
      return 1;
    }
    const model = session.model;
    const confusion = confusionOf(observed);
    const quality = qualityOf(confusion);
    const out = resolve(args.out);
    mkdirSync(out, { recursive: true });
    const perImage = seconds(t1, t2) / inputs.length;
    const json = {
      model,
      command: ['npm', 'run', '-s', 'observe', '--', ...argv],
      timing: { setupSeconds: seconds(t0, t1), secondsPerImage: perImage },
      images: observed.map(({ file, expression, ...o }) =>
        expression ? { file, expression, ...o } : { file, ...o },
      ),
      skipped,
      confusion,
      quality,
    };
    writeFileSync(join(out, 'observations.json'), JSON.stringify(json, null, 2) + '\n');
    const table = confusion.expressions.length
      ? markdownTable(confusion, quality)
      : '(no image of a known expression)\n';
    writeFileSync(join(out, 'observations.md'), report(model, table, observed.length, skipped));
    if (confusion.expressions.length)
      writeFileSync(
        join(out, 'confusion.png'),
        await session.heatmap({
          title: `Machine observer: ${model.name} ${model.version} (${observed.length} images)`,
          labels: confusion.labels,
          expressions: confusion.expressions,
          probabilities: confusion.probabilities,
          targets: confusion.expressions.map((e) =>
            OBSERVER_TARGETS[e].map((t) => confusion.labels.indexOf(t)),
          ),
          quality: confusion.expressions.map((e) => quality[e]!.quality),
        }),
      );
    log(
      `observed ${observed.length} of ${inputs.length} image(s) in ${seconds(t0, t2).toFixed(1)} s` +
        ` (${perImage.toFixed(2)} s per image on ${model.backend}) → ${out}`,
    );
    return 0;
  } finally {
    await session.close();
  }
}

/** Runs the command. Returns the exit code. */
export async function main(argv: readonly string[]): Promise<number> {
  let args: ObserveArgs;
  try {
    args = parseObserveArgs(argv);
  } catch (err) {
    if (err instanceof UsageError) {
      say(err.message);
      return 2;
    }
    throw err;
  }
  let paths = args.files;
  if (args.batch) {
    const code = await renderMain(['--batch', args.batch, '--out', args.out]);
    if (code !== 0) return code;
    paths = renderedImages(resolve(args.out));
  }
  return observe(args, paths, argv);
}

const isMain = process.argv[1] && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (isMain) {
  main(process.argv.slice(2)).then(
    (code) => process.exit(code),
    (err: unknown) => {
      say(err instanceof Error ? err.message : String(err));
      process.exit(1);
    },
  );
}
