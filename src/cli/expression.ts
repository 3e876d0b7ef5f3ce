/**
 * `npm run -s expression -- <id> [--intensity X] [--mood]`
 *
 * Prints an expression's 18 feature displacements as JSON, in Table 1's frame and units
 * (`[z, x, y]`, metres). Numbers are rounded to 12 significant digits, which removes binary floating-point
 * noise (0.005999999999999999 → 0.006) and nothing else: Table 1 has at most 4 significant digits.
 * Exit 2 with a message on stderr for bad input.
 */
import { parseArgs } from 'node:util';
import { EmofaceError, TABLE1_FRAME, blend, defaultExpressions, fieldToRecord } from '../engine/index.js';

const USAGE = 'usage: npm run -s expression -- <id> [--intensity X] [--mood]';

/** Parses argv and returns the JSON document to print. Throws EmofaceError for bad input. */
export function expressionCommand(argv: readonly string[]): object {
  const { tokens } = parseArgs({
    args: [...argv],
    options: { intensity: { type: 'string' }, mood: { type: 'boolean' } },
    allowPositionals: true,
    strict: false,
    tokens: true,
  });
  let id: string | undefined;
  let intensity = 1;
  let mood = false;
  let last = -1;
  for (const t of tokens) {
    if (t.index === last) continue; // the rest of a group of short options (-ab)
    last = t.index;
    const arg = argv[t.index]!;
    if (t.kind === 'option' && t.name === 'intensity' && t.rawName === '--intensity') {
      const raw = t.value;
      if (raw === undefined)
        throw new EmofaceError('intensity', raw, '--intensity needs a value, e.g. --intensity 2.4');
      intensity = raw.trim() === '' ? NaN : Number(raw);
      if (!Number.isFinite(intensity) || intensity < 0) {
        throw new EmofaceError(
          'intensity',
          raw,
          `--intensity must be a finite number ≥ 0, got ${JSON.stringify(raw)}`,
        );
      }
    } else if (t.kind === 'option' && t.name === 'mood' && arg === '--mood') mood = true;
    else if (arg.startsWith('--')) throw new EmofaceError('option', arg, `unknown option ${arg}; ${USAGE}`);
    else if (id === undefined) id = arg;
    else
      throw new EmofaceError(
        'expression',
        arg,
        `only one expression id is allowed, got a second: ${JSON.stringify(arg)}`,
      );
  }
  if (id === undefined)
    throw new EmofaceError(
      'expression',
      id,
      `missing expression id; allowed: ${defaultExpressions.ids.join(', ')}. ${USAGE}`,
    );
  const canonical = defaultExpressions.normalise(id);
  const field = blend({ [canonical]: intensity }, { mood });
  const features = fieldToRecord(field);
  for (const v of Object.values(features)) v.forEach((c, k) => (v[k] = roundSignificant(c)));
  return { expression: canonical, intensity, mood, frame: TABLE1_FRAME, features };
}

/** Rounds to 12 significant digits; -0 becomes 0. */
export function roundSignificant(x: number): number {
  return x === 0 ? 0 : Number(x.toPrecision(12));
}

const isMain = process.argv[1] && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (isMain) {
  try {
    process.stdout.write(JSON.stringify(expressionCommand(process.argv.slice(2))) + '\n');
  } catch (err) {
    process.stderr.write(`emoface expression: ${err instanceof Error ? err.message : String(err)}\n`);
    process.exit(2);
  }
}
