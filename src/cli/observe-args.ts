/**
 * Arguments of `npm run -s observe`: parsing and validation with one-line messages. Pure.
 */
import { UsageError } from './render-args.js';

/** The tfjs backends the observer can run on; `wasm` is the default (fastest here, same numbers as cpu). */
export const OBSERVER_BACKENDS = Object.freeze(['wasm', 'cpu', 'webgl'] as const);
/** A tfjs backend. */
export type ObserverBackend = (typeof OBSERVER_BACKENDS)[number];

/** Parsed command line. */
export interface ObserveArgs {
  /** Images (or directories of PNGs) to observe; empty with `batch`. */
  readonly files: readonly string[];
  /** A render batch spec to render into `out` and then observe, or null. */
  readonly batch: string | null;
  /** The output directory. */
  readonly out: string;
  /** tfjs backend (default `wasm`). */
  readonly backend: ObserverBackend;
  /** Minimum face detection score, 0–1 exclusive (default 0.5, face-api's default). */
  readonly minConfidence: number;
}

export const OBSERVE_USAGE = `usage: npm run -s observe -- <image.png|dir…> --out <dir> [--backend wasm|cpu|webgl] [--min-confidence 0.5]
       npm run -s observe -- --batch <spec.json> --out <dir> [--backend …] [--min-confidence …]`;

export { UsageError };

/** Parses the observe command line. @throws UsageError naming the bad argument and what is allowed. */
export function parseObserveArgs(argv: readonly string[]): ObserveArgs {
  const files: string[] = [];
  let batch: string | null = null;
  let out: string | null = null;
  let backend: ObserverBackend = 'wasm';
  let minConfidence = 0.5;
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i]!;
    if (!arg.startsWith('--')) {
      files.push(arg);
      continue;
    }
    const eq = arg.indexOf('=');
    const name = eq > 0 ? arg.slice(2, eq) : arg.slice(2);
    const inline = eq > 0 ? arg.slice(eq + 1) : undefined;
    const value = (what: string): string => {
      const v = inline ?? argv[++i];
      if (v === undefined || (inline === undefined && v.startsWith('--')))
        throw new UsageError(`--${name} needs a value (${what})`);
      return v;
    };
    switch (name) {
      case 'help':
        throw new UsageError(OBSERVE_USAGE);
      case 'out':
        out = value('an output directory');
        break;
      case 'batch':
        batch = value('a render batch spec .json');
        break;
      case 'backend': {
        const b = value(OBSERVER_BACKENDS.join(', '));
        if (!(OBSERVER_BACKENDS as readonly string[]).includes(b))
          throw new UsageError(
            `--backend must be one of ${OBSERVER_BACKENDS.join(', ')}, got ${JSON.stringify(b)}`,
          );
        backend = b as ObserverBackend;
        break;
      }
      case 'min-confidence': {
        const raw = value('a number between 0 and 1');
        const x = Number(raw);
        if (raw.trim() === '' || !Number.isFinite(x) || x <= 0 || x >= 1)
          throw new UsageError(
            `--min-confidence must be a number between 0 and 1 (exclusive), got ${JSON.stringify(raw)}`,
          );
        minConfidence = x;
        break;
      }
      default:
        throw new UsageError(
          `unknown option ${JSON.stringify(arg)}; allowed: --out, --batch, --backend, --min-confidence\n${OBSERVE_USAGE}`,
        );
    }
  }
  if (out === null) throw new UsageError(`--out <dir> is required\n${OBSERVE_USAGE}`);
  if (batch !== null && files.length)
    throw new UsageError(
      `give either image files or --batch, not both (got --batch and ${JSON.stringify(files[0])})`,
    );
  if (batch === null && files.length === 0)
    throw new UsageError(
      `no images given: name PNG files or directories, or --batch <spec.json>\n${OBSERVE_USAGE}`,
    );
  return { files, batch, out, backend, minConfidence };
}
