import { createRng, type Rng } from '../engine/index.js';

/** One planned trial: a condition id and an expression id. */
export interface PlannedTrial {
  readonly conditionId: number;
  readonly expression: string;
}

/** Fisher–Yates shuffle of a copy of `items` with a seeded generator. */
export function shuffle<T>(items: readonly T[], rng: Rng): T[] {
  const out = [...items];
  for (let i = out.length - 1; i > 0; i--) {
    const j = Math.floor(rng() * (i + 1));
    [out[i], out[j]] = [out[j]!, out[i]!];
  }
  return out;
}

/** Separate random streams for the two orders, so changing one scheme never changes the other. */
const LABEL_STREAM = 0x5bd1e995;
const TRIAL_STREAM = 0x27d4eb2f;

/**
 * The participant's label order: a seeded shuffle (scheme `random`) or the protocol's order (`fixed`).
 * The same order is used for all of that participant's trials.
 */
export function labelOrder(
  labels: readonly string[],
  seed: number,
  scheme: 'random' | 'fixed' = 'random',
): string[] {
  return scheme === 'fixed' ? [...labels] : shuffle(labels, createRng((seed ^ LABEL_STREAM) >>> 0));
}

/**
 * A balanced Latin square (Williams design) over `n` treatments, as rows of indices 0…n−1.
 * Every treatment appears once in each row and each column, and for even `n` every treatment
 * immediately follows every other exactly once. For odd `n` the square is followed by its mirror
 * image (2n rows), which restores that balance.
 */
export function balancedLatinSquare(n: number): number[][] {
  if (!Number.isInteger(n) || n < 1)
    throw new RangeError(`balancedLatinSquare: n must be a positive integer, got ${n}`);
  const rows: number[][] = [];
  for (let r = 0; r < n; r++) {
    const row: number[] = [];
    for (let c = 0, j = 0, h = 0; c < n; c++) {
      let v: number;
      if (c < 2 || c % 2 !== 0) v = j++;
      else v = n - ++h;
      row.push((v + r) % n);
    }
    rows.push(row);
  }
  if (n % 2 === 1) for (let r = 0; r < n; r++) rows.push([...rows[r]!].reverse());
  return rows;
}

/** Result of {@link trialOrder}. */
export interface TrialOrder {
  readonly trials: PlannedTrial[];
  /** Condition ids in block order (blocked scheme only). */
  readonly blockOrder?: number[];
  /** Which row of the balanced Latin square was used (blocked scheme only). */
  readonly squareRow?: number;
}

/**
 * The participant's trial order over every condition × expression pair, exactly once each.
 * - `random` (default): a seeded shuffle of all pairs;
 * - `blocked-latin-square`: one block per condition; the block order is row `seed mod rows` of a balanced
 *   Latin square over the conditions; expressions are shuffled within each block;
 * - `fixed`: conditions in protocol order, expressions in protocol order.
 */
export function trialOrder(
  conditionIds: readonly number[],
  expressions: readonly string[],
  seed: number,
  scheme: 'random' | 'blocked-latin-square' | 'fixed' = 'random',
): TrialOrder {
  const rng = createRng((seed ^ TRIAL_STREAM) >>> 0);
  const pairs = (ids: readonly number[], exprs: readonly string[]) =>
    ids.flatMap((conditionId) => exprs.map((expression) => ({ conditionId, expression })));
  if (scheme === 'fixed') return { trials: pairs(conditionIds, expressions) };
  if (scheme === 'random') return { trials: shuffle(pairs(conditionIds, expressions), rng) };
  const square = balancedLatinSquare(conditionIds.length);
  const squareRow = (seed >>> 0) % square.length;
  const blockOrder = square[squareRow]!.map((i) => conditionIds[i]!);
  const trials = blockOrder.flatMap((conditionId) =>
    shuffle(expressions, rng).map((expression) => ({ conditionId, expression })),
  );
  return { trials, blockOrder, squareRow };
}
