/**
 * The machine observer's labels and how they map to emoface's expressions: the seven labels of the
 * face-api expression network, the ten emoface ids (plus neutral) each counts as recognised by, and the
 * expression a stimulus file shows, read from its name. Pure data and string handling.
 */
import { EXPRESSION_ALIASES, EXPRESSION_IDS, type ExpressionId } from '../engine/index.js';

/** The observer model's seven labels, in the order of its output. */
export const OBSERVER_LABELS = Object.freeze([
  'neutral',
  'happy',
  'sad',
  'angry',
  'fearful',
  'disgusted',
  'surprised',
] as const);

/** One of the observer model's seven labels. */
export type ObserverLabel = (typeof OBSERVER_LABELS)[number];

/** What a stimulus shows: one of the paper's ten expressions, or neutral (no expression). */
export type StimulusExpression = ExpressionId | 'neutral';

/** Neutral and the ten expressions, in the paper's order: the rows of the observer's confusion table. */
export const STIMULUS_EXPRESSIONS: readonly StimulusExpression[] = Object.freeze([
  'neutral',
  ...EXPRESSION_IDS,
]);

/**
 * The observer labels that count as recognising each stimulus expression. A basic expression is its one
 * label; a blend (src/engine/expressions.ts `BLEND_WEIGHTS`) has no label of its own and is read as its
 * components, e.g. evil = joy + angry → happy and angry.
 */
export const OBSERVER_TARGETS: Readonly<Record<StimulusExpression, readonly ObserverLabel[]>> = Object.freeze(
  {
    neutral: Object.freeze(['neutral'] as const),
    joy: Object.freeze(['happy'] as const),
    sad: Object.freeze(['sad'] as const),
    angry: Object.freeze(['angry'] as const),
    surprised: Object.freeze(['surprised'] as const),
    disgusted: Object.freeze(['disgusted'] as const),
    afraid: Object.freeze(['fearful'] as const),
    enthusiastic: Object.freeze(['happy', 'surprised'] as const),
    furious: Object.freeze(['angry', 'surprised'] as const),
    frustrated: Object.freeze(['sad', 'angry'] as const),
    evil: Object.freeze(['happy', 'angry'] as const),
  },
);

/**
 * The stimulus expression of a name: an expression id, one of its aliases (`happy`, `fear`, …) or
 * `neutral`, case-insensitive; null when it is none of these.
 */
export function stimulusExpression(name: string): StimulusExpression | null {
  const key = name.trim().toLowerCase();
  if (key === 'neutral') return 'neutral';
  if ((EXPRESSION_IDS as readonly string[]).includes(key)) return key as ExpressionId;
  return EXPRESSION_ALIASES[key] ?? null;
}

/**
 * The expression a stimulus file shows, read from its name: the first `-` or `_` separated part of the
 * base name that names an expression (see {@link stimulusExpression}), as in the render command's
 * `<head>-<expression>-…` and `c<condition>-<expression>` names. Null when no part does.
 * @param file a path or base name, with or without extension
 */
export function expressionFromFileName(file: string): StimulusExpression | null {
  const base = (file.split(/[/\\]/).pop() ?? '').replace(/\.[a-z0-9]+$/i, '');
  for (const part of base.split(/[-_\s]+/)) {
    const e = stimulusExpression(part);
    if (e) return e;
  }
  return null;
}
