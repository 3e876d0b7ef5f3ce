/**
 * Arguments of `npm run -s render`: parsing and validation, with one-line messages for bad input.
 * Pure (no I/O except the optional file-existence check passed in), so it is unit-tested.
 */
import { parseArgs } from 'node:util';
import { PAPER_TIMING, defaultExpressions } from '../engine/index.js';
import { DEFORMATIONS, isDeformation, type Deformation } from '../render/sculpted-format.js';
import { DEFAULT_LIGHT, LIGHT_PRESETS, isLightPreset, type LightPresetName } from '../render/light-preset.js';
import { midHold } from '../study/stimulus.js';

/** Thrown for bad arguments; the CLI prints the message and exits with 2. */
export class UsageError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'UsageError';
  }
}

/** Shard `index` (1-based) of `count`. */
export interface Shard {
  readonly index: number;
  readonly count: number;
}

/** Most shards one set may be split into. */
export const MAX_SHARDS = 1000;

/** Parses `i/n` (1 ≤ i ≤ n ≤ {@link MAX_SHARDS}). @throws UsageError naming the value. */
export function parseShard(text: string | undefined): Shard {
  if (text === undefined || text.startsWith('--'))
    throw new UsageError('--shard needs a value i/n (shard i of n, 1 ≤ i ≤ n), e.g. --shard 1/3');
  const m = /^([0-9]+)\/([0-9]+)$/.exec(text.trim());
  const index = m ? Number(m[1]) : NaN;
  const count = m ? Number(m[2]) : NaN;
  if (!m || count < 1 || count > MAX_SHARDS || index < 1 || index > count)
    throw new UsageError(
      `--shard must be i/n with 1 ≤ i ≤ n ≤ ${MAX_SHARDS} (shard i of n, counted from 1), got ${JSON.stringify(text)}`,
    );
  return { index, count };
}

/** One stimulus to render. Angles in degrees, distances in metres, time in seconds since the trigger. */
export interface StimulusJob {
  /** male | female | a path to a rigged .glb */
  head: string;
  /** Canonical expression id, or null for neutral. */
  expression: string | null;
  /** Gain (default 2.4). */
  intensity: number;
  /** Mood expression id (shown with a closed jaw), or null. */
  mood: string | null;
  /** Mood intensity (default 1). */
  moodIntensity: number;
  distance: number;
  /** Camera yaw in degrees: frontal 0, lateral 90 (the character's left side). */
  yaw: number;
  /** The view name when given as one, for the manifest. */
  view: 'frontal' | 'lateral' | null;
  /** Seconds since the trigger (default: the middle of the hold, 0.55 s). */
  time: number;
  /** Image size in px (square). */
  size: number;
  seed: number;
  idle: boolean;
  /** Background colour as 0xRRGGBB. */
  background: number;
  /** Light preset (default 'studio'; 'flat' is the original look). */
  light: LightPresetName;
  /** How the head realises the field: its falloff regions (default) or its sculpted face units. */
  deformation: Deformation;
}

/** Parsed command line. */
export interface RenderArgs {
  readonly job: StimulusJob;
  readonly out: string | null;
  readonly fps: number | null;
  readonly duration: number | null;
  readonly frames: number | null;
  readonly batch: string | null;
  readonly sheet: boolean;
  readonly webm: boolean;
  /** `--shard i/n`: render only shard i of n of the batch (render-shard.ts); null renders it all. */
  readonly shard: Shard | null;
  /** Names of the stimulus options given on the command line (e.g. `light`), so a batch knows what to keep. */
  readonly given: ReadonlySet<string>;
}

export const USAGE = `usage: npm run -s render -- [--head male|female|file.glb] [--expression <id>|neutral] [--intensity 2.4]
  [--mood <id>] [--mood-intensity 1] [--distance 1] [--view frontal|lateral | --yaw <deg>] [--time <s>]
  [--size 512] [--seed 1] [--no-idle] [--background <colour>] [--light studio|flat]
  [--deformation regions|sculpted] --out <file.png>
  sequences: --fps <n> (--duration <s> | --frames <n>) [--webm]   batches: --batch spec.json --out <dir> [--sheet | --shard i/n]
  merging shards: --merge <dir> <dir> … --out <dir>`;

const NAMED_COLOURS: Readonly<Record<string, number>> = {
  black: 0x000000,
  white: 0xffffff,
  grey: 0x808080,
  gray: 0x808080,
};

/** Parses a colour: #rgb, #rrggbb, rrggbb, 0xrrggbb or black/white/grey. */
export function parseColour(text: string): number {
  const t = text.trim().toLowerCase();
  if (t in NAMED_COLOURS) return NAMED_COLOURS[t]!;
  let m = /^(?:#|0x)?([0-9a-f]{6})$/.exec(t);
  if (m) return parseInt(m[1]!, 16);
  m = /^#([0-9a-f])([0-9a-f])([0-9a-f])$/.exec(t);
  if (m) return parseInt(`${m[1]}${m[1]}${m[2]}${m[2]}${m[3]}${m[3]}`, 16);
  throw new UsageError(
    `--background must be a colour like #808080, 808080 or grey, got ${JSON.stringify(text)}`,
  );
}

function number(name: string, raw: string | undefined, check: (x: number) => boolean, what: string): number {
  if (raw === undefined || raw.startsWith('--')) throw new UsageError(`--${name} needs a value (${what})`);
  const x = raw.trim() === '' ? NaN : Number(raw);
  if (!Number.isFinite(x) || !check(x))
    throw new UsageError(`--${name} must be ${what}, got ${JSON.stringify(raw)}`);
  return x;
}

/** Normalises an expression name (or "neutral") to a canonical id or null. */
export function parseExpression(name: string, option = 'expression'): string | null {
  if (name.trim().toLowerCase() === 'neutral') return null;
  if (!defaultExpressions.has(name)) {
    throw new UsageError(
      `--${option}: unknown expression ${JSON.stringify(name)}; allowed: neutral, ${defaultExpressions.ids.join(', ')}`,
    );
  }
  return defaultExpressions.normalise(name);
}

/** Default values of a stimulus job. */
export function defaultJob(): StimulusJob {
  return {
    head: 'male',
    expression: null,
    intensity: 2.4,
    mood: null,
    moodIntensity: 1,
    distance: 1,
    yaw: 0,
    view: 'frontal',
    time: midHold(PAPER_TIMING),
    size: 512,
    seed: 1,
    idle: true,
    background: 0x808080,
    light: DEFAULT_LIGHT,
    deformation: 'regions',
  };
}

/** Applies one option to a job (shared by the command line and batch specs). Returns false when unknown. */
export function applyOption(job: StimulusJob, name: string, value: string | undefined): boolean {
  switch (name) {
    case 'head':
      if (!value || value.startsWith('--'))
        throw new UsageError('--head needs a value: male, female or a path to a .glb');
      job.head = value;
      return true;
    case 'expression':
      if (!value || value.startsWith('--'))
        throw new UsageError('--expression needs a value: neutral or an expression id');
      job.expression = parseExpression(value);
      return true;
    case 'intensity':
      job.intensity = number(name, value, (x) => x >= 0 && x <= 10, 'a number from 0 to 10');
      return true;
    case 'mood':
      if (!value || value.startsWith('--')) throw new UsageError('--mood needs an expression id');
      job.mood = parseExpression(value, 'mood');
      return true;
    case 'mood-intensity':
      job.moodIntensity = number(name, value, (x) => x >= 0 && x <= 10, 'a number from 0 to 10');
      return true;
    case 'distance':
      job.distance = number(name, value, (x) => x > 0 && x <= 20, 'a distance in metres, > 0 and ≤ 20');
      return true;
    case 'view':
      if (value !== 'frontal' && value !== 'lateral')
        throw new UsageError(`--view must be frontal or lateral, got ${JSON.stringify(value ?? '')}`);
      job.view = value;
      job.yaw = value === 'frontal' ? 0 : 90;
      return true;
    case 'yaw':
      job.yaw = number(name, value, (x) => x >= -360 && x <= 360, 'an angle in degrees from -360 to 360');
      job.view = job.yaw === 0 ? 'frontal' : job.yaw === 90 ? 'lateral' : null;
      return true;
    case 'time':
      job.time = number(name, value, (x) => x >= 0 && x <= 3600, 'seconds since the trigger, from 0 to 3600');
      return true;
    case 'size':
      job.size = number(
        name,
        value,
        (x) => Number.isInteger(x) && x >= 16 && x <= 4096,
        'an integer number of pixels from 16 to 4096',
      );
      return true;
    case 'seed':
      job.seed = number(
        name,
        value,
        (x) => Number.isInteger(x) && x >= 0 && x <= 0xffffffff,
        'an integer from 0 to 4294967295',
      );
      return true;
    case 'background':
      if (value === undefined) throw new UsageError('--background needs a colour');
      job.background = parseColour(value);
      return true;
    case 'light':
      if (!isLightPreset(value))
        throw new UsageError(
          `--light must be ${LIGHT_PRESETS.join(' or ')}, got ${JSON.stringify(value ?? '')}`,
        );
      job.light = value;
      return true;
    case 'deformation':
      if (!isDeformation(value))
        throw new UsageError(
          `--deformation must be ${DEFORMATIONS.join(' or ')}, got ${JSON.stringify(value ?? '')}`,
        );
      job.deformation = value;
      return true;
    default:
      return false;
  }
}

/** Options that take a value (`--name value` or `--name=value`); every other option is a flag. */
const FLAGS_WITH_VALUE = [
  'head',
  'expression',
  'intensity',
  'mood',
  'mood-intensity',
  'distance',
  'view',
  'yaw',
  'time',
  'size',
  'seed',
  'background',
  'light',
  'deformation',
  'out',
  'fps',
  'duration',
  'frames',
  'batch',
  'shard',
] as const;

/**
 * The command line as node:util's parseArgs tokens. Not strict: a missing or misplaced value reaches the
 * checks below, which name the option and what it needs.
 */
function tokens(argv: readonly string[]) {
  return parseArgs({
    args: [...argv],
    options: {
      ...Object.fromEntries(FLAGS_WITH_VALUE.map((name) => [name, { type: 'string' } as const])),
      'no-idle': { type: 'boolean' },
      sheet: { type: 'boolean' },
      webm: { type: 'boolean' },
      help: { type: 'boolean' },
    },
    allowPositionals: true,
    strict: false,
    tokens: true,
  }).tokens;
}

/** Parses argv (without node and script). @throws UsageError with a one-line message. */
export function parseRenderArgs(argv: readonly string[]): RenderArgs {
  const job = defaultJob();
  let out: string | null = null;
  let fps: number | null = null;
  let duration: number | null = null;
  let frames: number | null = null;
  let batch: string | null = null;
  let sheet = false;
  let webm = false;
  let shard: Shard | null = null;
  const given = new Set<string>();
  for (const t of tokens(argv)) {
    const arg = argv[t.index]!;
    if (t.kind === 'option-terminator') throw new UsageError(`unknown option --\n${USAGE}`);
    if (t.kind === 'positional' || !t.rawName.startsWith('--'))
      throw new UsageError(`unexpected argument ${JSON.stringify(arg)}; options start with --`);
    const { name, value } = t;
    if (name === 'no-idle') job.idle = false;
    else if (name === 'sheet') sheet = true;
    else if (name === 'webm') webm = true;
    else if (name === 'out') {
      if (!value || value.startsWith('--')) throw new UsageError('--out needs a path');
      out = value;
    } else if (name === 'fps')
      fps = number(name, value, (x) => x > 0 && x <= 240, 'frames per second, > 0 and ≤ 240');
    else if (name === 'duration')
      duration = number(name, value, (x) => x > 0 && x <= 600, 'seconds, > 0 and ≤ 600');
    else if (name === 'frames')
      frames = number(
        name,
        value,
        (x) => Number.isInteger(x) && x >= 1 && x <= 36000,
        'an integer from 1 to 36000',
      );
    else if (name === 'batch') {
      if (!value || value.startsWith('--')) throw new UsageError('--batch needs a spec.json path');
      batch = value;
    } else if (name === 'shard') shard = parseShard(value);
    else if (name === 'help') throw new UsageError(USAGE);
    else if (applyOption(job, name, value)) given.add(name);
    else throw new UsageError(`unknown option --${name}\n${USAGE}`);
  }
  if (!out)
    throw new UsageError(batch ? '--out <dir> is required with --batch' : '--out <file.png> is required');
  if ((duration !== null || frames !== null || webm) && fps === null)
    throw new UsageError('--duration, --frames and --webm need --fps');
  if (fps !== null && duration === null && frames === null)
    throw new UsageError('--fps needs --duration <s> or --frames <n>');
  if (duration !== null && frames !== null) throw new UsageError('give --duration or --frames, not both');
  if (batch && fps !== null) throw new UsageError('--batch renders stills; --fps is not supported with it');
  if (sheet && !batch) throw new UsageError('--sheet needs --batch');
  if (shard && !batch)
    throw new UsageError('--shard needs --batch (it renders shard i of n of a stimulus set)');
  if (shard && sheet)
    throw new UsageError(
      '--sheet needs the whole set; it cannot be used with --shard (render the sheet unsharded)',
    );
  if (!batch && fps === null && !/\.png$/i.test(out))
    throw new UsageError(`--out must end in .png, got ${JSON.stringify(out)}`);
  return { job, out, fps, duration, frames, batch, sheet, webm, shard, given };
}
