/**
 * The observer's confusion table and per-expression quality: mean probabilities of the seven observer
 * labels for each stimulus expression, top-1 counts, the paper's recognition coefficient, and the
 * markdown table of both. Pure.
 */
import {
  OBSERVER_LABELS,
  OBSERVER_TARGETS,
  STIMULUS_EXPRESSIONS,
  type ObserverLabel,
  type StimulusExpression,
} from './observe-labels.js';
import { recognitionCoefficient } from './observe-quality.js';

/** The observer's probabilities of the seven labels (summing to 1). */
export type Probabilities = Record<ObserverLabel, number>;

/** One observed image. */
export interface Observation {
  /** The file as given (or as named in the render manifest). */
  readonly file: string;
  /** What the stimulus shows, when known (manifest or file name); null otherwise. */
  readonly expression: StimulusExpression | null;
  readonly probabilities: Probabilities;
  /** The most probable label. */
  readonly top: ObserverLabel;
}

/** Confusion table: rows are the stimulus expressions seen, columns the observer labels. */
export interface Confusion {
  /** Column labels (the observer's seven, in its order). */
  readonly labels: readonly ObserverLabel[];
  /** Row expressions, in the paper's order (neutral first); only those with at least one image. */
  readonly expressions: readonly StimulusExpression[];
  /** Images per row. */
  readonly n: readonly number[];
  /** Mean probability of each label per row; each row sums to 1. */
  readonly probabilities: readonly (readonly number[])[];
  /** How many images of each row had each label as their top label. */
  readonly top: readonly (readonly number[])[];
}

/** The quality of one stimulus expression as seen by the observer. */
export interface Quality {
  readonly n: number;
  /** The observer labels counted as recognising it (a blend: its components). */
  readonly targets: readonly ObserverLabel[];
  /** Summed mean probability of the target labels. */
  readonly target: number;
  /** Mean probability over the seven labels (1/7 for probabilities that sum to 1). */
  readonly average: number;
  /** The paper's recognition coefficient, target / (average × 7). */
  readonly quality: number;
  /** Fraction of its images whose top label is a target label. */
  readonly top1: number;
}

/** The most probable label (the first in label order on ties). */
export function topLabel(p: Probabilities): ObserverLabel {
  let best: ObserverLabel = OBSERVER_LABELS[0];
  for (const l of OBSERVER_LABELS) if (p[l] > p[best]) best = l;
  return best;
}

/** The confusion table of the observations whose expression is known. */
export function confusionOf(observations: readonly Observation[]): Confusion {
  const known = observations.filter((o) => o.expression !== null);
  const expressions = STIMULUS_EXPRESSIONS.filter((e) => known.some((o) => o.expression === e));
  const rows = expressions.map((e) => known.filter((o) => o.expression === e));
  return {
    labels: OBSERVER_LABELS,
    expressions,
    n: rows.map((r) => r.length),
    probabilities: rows.map((r) =>
      OBSERVER_LABELS.map((l) => r.reduce((s, o) => s + o.probabilities[l], 0) / r.length),
    ),
    top: rows.map((r) => OBSERVER_LABELS.map((l) => r.filter((o) => o.top === l).length)),
  };
}

/** Quality per stimulus expression (the rows of the confusion table). */
export function qualityOf(confusion: Confusion): Partial<Record<StimulusExpression, Quality>> {
  const out: Partial<Record<StimulusExpression, Quality>> = {};
  for (const [i, e] of confusion.expressions.entries()) {
    const row = confusion.probabilities[i]!;
    const targets = OBSERVER_TARGETS[e];
    const idx = targets.map((t) => confusion.labels.indexOf(t));
    const hits = idx.reduce((s, k) => s + confusion.top[i]![k]!, 0);
    out[e] = {
      n: confusion.n[i]!,
      targets,
      target: idx.reduce((s, k) => s + row[k]!, 0),
      average: row.reduce((s, x) => s + x, 0) / row.length,
      quality: recognitionCoefficient(row, idx),
      top1: hits / confusion.n[i]!,
    };
  }
  return out;
}

const f3 = (x: number) => x.toFixed(3);

/**
 * The confusion table and quality as markdown: one row per stimulus expression, the mean probability of
 * each observer label (the target labels in bold), then n, top-1 and quality.
 */
export function markdownTable(confusion: Confusion, quality: Partial<Record<StimulusExpression, Quality>>) {
  const head = ['expression', ...confusion.labels, 'n', 'top-1', 'quality'];
  const lines = [`| ${head.join(' | ')} |`, `|${head.map((_, i) => (i ? '---:' : '---')).join('|')}|`];
  for (const [i, e] of confusion.expressions.entries()) {
    const q = quality[e]!;
    const cells = confusion.probabilities[i]!.map((p, k) =>
      q.targets.includes(confusion.labels[k]!) ? `**${f3(p)}**` : f3(p),
    );
    lines.push(`| ${[e, ...cells, String(q.n), f3(q.top1), f3(q.quality)].join(' | ')} |`);
  }
  return lines.join('\n') + '\n';
}
