/**
 * Batch specs and heads of the render command: resolves head options to files and expands a
 * `--batch spec.json` (schemas/render-batch.schema.json, type {@link RenderBatchSpec}) into named jobs.
 */
import { existsSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, resolve, basename } from 'node:path';
import { validateRenderBatch } from '../generated/render-batch-validator.js';
import type { RenderBatchSpec, RenderOptions, RenderStimulus } from '../generated/schema-types.js';
import { headUrl } from '../study/head-sample.js';
import { BUNDLED_PROTOCOLS, ProtocolError, parseProtocol, type Protocol } from '../study/protocol.js';
import { UsageError, applyOption, type StimulusJob } from './render-args.js';

export type { RenderBatchSpec, RenderOptions, RenderStimulus } from '../generated/schema-types.js';

const ROOT = resolve(import.meta.dirname, '../..');
const BUILT_IN_HEADS = new Set(['male', 'female']);

/** A named job with its resolved head file. */
export interface NamedJob {
  readonly name: string;
  readonly job: StimulusJob;
  readonly headFile: string;
}

/** The .glb file of a head option: a built-in head name, or a path (relative to `base`). */
export function resolveHeadFile(head: string, base = process.cwd()): string {
  const file = BUILT_IN_HEADS.has(head) ? join(ROOT, 'public/heads', `${head}.glb`) : resolve(base, head);
  if (!existsSync(file) || !statSync(file).isFile()) {
    throw new UsageError(
      BUILT_IN_HEADS.has(head)
        ? `head "${head}" is missing at ${file}; run npm run heads`
        : `--head: no such file ${JSON.stringify(head)} (use male, female or a path to a rigged .glb)`,
    );
  }
  if (!/\.(glb|vrm)$/i.test(file))
    throw new UsageError(`--head must be a .glb or .vrm file, got ${JSON.stringify(head)}`);
  return file;
}

/** The sculpted companion file beside a head file (`male.glb` → `male.sculpted.glb`). */
export function sculptedFile(headFile: string): string {
  return headFile.replace(/(\.glb)?$/i, '.sculpted.glb');
}

/**
 * Checks that a job with `deformation: sculpted` has its head's companion file.
 * @throws UsageError naming the head and the missing file
 */
export function checkDeformation(job: NamedJob): void {
  if (job.job.deformation !== 'sculpted') return;
  const file = sculptedFile(job.headFile);
  if (!existsSync(file))
    throw new UsageError(
      `deformation sculpted: head ${JSON.stringify(job.job.head)} has no sculpted companion ${file}; the bundled heads get theirs from npm run heads, other heads use deformation regions`,
    );
}

const CAMEL_TO_FLAG: Record<string, string> = { moodIntensity: 'mood-intensity' };

/** Applies a batch spec's options object (camelCase) onto a job. */
function applyObject(job: StimulusJob, options: RenderOptions | RenderStimulus, where: string): void {
  for (const [key, value] of Object.entries(options) as [string, unknown][]) {
    if (key === 'name') continue;
    try {
      if (key === 'idle') job.idle = value as boolean;
      else if (key === 'mood' && value === null) job.mood = null;
      else applyOption(job, CAMEL_TO_FLAG[key] ?? key, String(value));
    } catch (err) {
      throw new UsageError(`${where}.${key}: ${(err as Error).message.replace(/^--[a-z-]+:? ?/, '')}`);
    }
  }
}

/**
 * Reads and expands a batch spec into named jobs. A protocol's stimuli are lit with the protocol's
 * `light`, and deformed by its `deformation`, unless the command line (`given`) or the spec's
 * `defaults` name one.
 * @throws UsageError naming the bad field.
 */
export function expandBatch(
  specPath: string,
  cli: StimulusJob,
  given: ReadonlySet<string> = new Set(),
): NamedJob[] {
  if (!existsSync(specPath)) throw new UsageError(`--batch: no such file ${JSON.stringify(specPath)}`);
  let json: unknown;
  try {
    json = JSON.parse(readFileSync(specPath, 'utf8'));
  } catch (err) {
    throw new UsageError(`--batch: ${specPath} is not valid JSON: ${(err as Error).message}`);
  }
  if (!validateRenderBatch(json)) {
    const e = validateRenderBatch.errors![0]!;
    const extra =
      e.params && 'unevaluatedProperty' in e.params
        ? ` "${String(e.params.unevaluatedProperty)}"`
        : e.params && 'additionalProperty' in e.params
          ? ` "${String(e.params.additionalProperty)}"`
          : e.params && 'allowedValues' in e.params
            ? ` (${(e.params.allowedValues as unknown[]).map((v) => JSON.stringify(v)).join(', ')})`
            : '';
    throw new UsageError(`--batch: ${specPath}${e.instancePath || ''}: ${e.message}${extra}`);
  }
  const spec: RenderBatchSpec = json;
  const base = dirname(resolve(specPath));
  const defaults = { ...cli };
  applyObject(defaults, spec.defaults ?? {}, 'defaults');
  const jobs: NamedJob[] = [];
  if (spec.protocol) {
    const protocol = loadProtocol(spec.protocol, base);
    for (const c of protocol.conditions) {
      for (const expression of protocol.expressions) {
        const keepLight = given.has('light') || spec.defaults?.light !== undefined;
        const keepDeformation = given.has('deformation') || spec.defaults?.deformation !== undefined;
        const job = {
          ...defaults,
          light: keepLight ? defaults.light : (protocol.light ?? defaults.light),
          deformation: keepDeformation
            ? defaults.deformation
            : (protocol.deformation ?? defaults.deformation),
          expression,
          intensity: protocol.gains[c.gain]!,
          distance: c.distance,
          view: c.view,
          yaw: c.view === 'lateral' ? 90 : 0,
        };
        const url = headUrl(protocol, c.head);
        const headFile = /^heads\/[a-z]+\.glb$/.test(url)
          ? resolveHeadFile(basename(url, '.glb'))
          : resolveHeadFile(url, base);
        job.head = c.head;
        jobs.push({ name: `c${c.id}-${expression}`, job, headFile });
      }
    }
  }
  for (const [i, s] of (spec.stimuli ?? []).entries()) {
    const job = { ...defaults };
    applyObject(job, s, `stimuli[${i}]`);
    jobs.push({ name: s.name, job, headFile: resolveHeadFile(job.head, base) });
  }
  const seen = new Set<string>();
  for (const j of jobs) {
    checkDeformation(j);
    if (seen.has(j.name)) throw new UsageError(`--batch: the stimulus name "${j.name}" is used twice`);
    seen.add(j.name);
  }
  return jobs;
}

function loadProtocol(name: string, base: string): Protocol {
  const bundled = BUNDLED_PROTOCOLS[name];
  if (bundled) return bundled;
  const file = resolve(base, name);
  if (!existsSync(file))
    throw new UsageError(
      `--batch: protocol ${JSON.stringify(name)} is neither bundled (${Object.keys(BUNDLED_PROTOCOLS).join(', ')}) nor a file`,
    );
  try {
    return parseProtocol(JSON.parse(readFileSync(file, 'utf8')), { source: file });
  } catch (err) {
    throw new UsageError(
      err instanceof ProtocolError
        ? err.message.replace(/\n\s*/g, ' ')
        : `--batch: protocol ${file}: ${(err as Error).message}`,
    );
  }
}
