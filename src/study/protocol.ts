import { defaultExpressions, type ExpressionSet } from '../engine/index.js';
import { validateProtocol } from '../generated/validators.js';
import defaultProtocolJson from './protocols/broekens2010.json' with { type: 'json' };
import type { Protocol, ProtocolCondition } from '../generated/schema-types.js';
import { formatSchemaErrors } from './schema-errors.js';

export type {
  NaturalnessScale,
  PracticeTrial,
  Protocol,
  ProtocolCondition,
  ProtocolLabel,
  ProtocolTexts,
  Scale,
} from '../generated/schema-types.js';

/** Thrown for an invalid protocol; `problems` lists every problem found, one readable line each. */
export class ProtocolError extends Error {
  readonly problems: readonly string[];
  constructor(problems: readonly string[], source = 'protocol') {
    super(`${source} is invalid:\n${problems.map((p) => `  - ${p}`).join('\n')}`);
    this.name = 'ProtocolError';
    this.problems = problems;
  }
}

/**
 * Validates a protocol document (its type, {@link Protocol}, is generated from
 * schemas/protocol.schema.json): the JSON Schema first, then consistency (conditions name known heads
 * and gains, expressions are known to the engine, ids are unique, practice trials name real conditions).
 * @throws ProtocolError listing every problem.
 */
export function parseProtocol(
  doc: unknown,
  options: { expressions?: ExpressionSet; source?: string } = {},
): Protocol {
  const source = options.source ?? 'protocol';
  if (!validateProtocol(doc))
    throw new ProtocolError(formatSchemaErrors(validateProtocol.errors, doc), source);
  const p = doc;
  const set = options.expressions ?? defaultExpressions;
  const problems: string[] = [];
  const conditionIds = new Set<number>();
  p.conditions.forEach((c, i) => {
    if (conditionIds.has(c.id)) problems.push(`conditions[${i}].id: ${c.id} is used twice`);
    conditionIds.add(c.id);
    if (!(c.gain in p.gains))
      problems.push(
        `conditions[${i}].gain: "${c.gain}" is not one of the gains: ${Object.keys(p.gains).join(', ')}`,
      );
    if (!(c.head in p.heads))
      problems.push(
        `conditions[${i}].head: "${c.head}" is not one of the heads: ${Object.keys(p.heads).join(', ')}`,
      );
  });
  p.expressions.forEach((e, i) => {
    if (!set.has(e))
      problems.push(`expressions[${i}]: unknown expression "${e}"; known: ${set.ids.join(', ')}`);
    else if (set.normalise(e) !== e)
      problems.push(`expressions[${i}]: use the canonical id "${set.normalise(e)}" instead of "${e}"`);
  });
  const labelIds = new Set<string>();
  p.labels.forEach((l, i) => {
    if (labelIds.has(l.id)) problems.push(`labels[${i}].id: "${l.id}" is used twice`);
    labelIds.add(l.id);
  });
  if (labelIds.has('naturalness'))
    problems.push('labels: "naturalness" is reserved for the naturalness item');
  p.practice.forEach((t, i) => {
    if (!conditionIds.has(t.conditionId))
      problems.push(`practice[${i}].conditionId: ${t.conditionId} is not a condition id`);
    if (!set.has(t.expression))
      problems.push(`practice[${i}].expression: unknown expression "${t.expression}"`);
  });
  for (const [name, s] of [['scale', p.scale] as const, ['naturalness', p.naturalness] as const]) {
    for (const k of Object.keys(s.anchors)) {
      if (Number(k) > s.points) problems.push(`${name}.anchors.${k}: the scale has only ${s.points} points`);
    }
  }
  const timing = p.timing;
  if (timing.onset + timing.hold + timing.decay <= 0)
    problems.push('timing: onset + hold + decay must be > 0 s');
  if (problems.length) throw new ProtocolError(problems, source);
  return p;
}

/** The paper's protocol (6 conditions × 10 expressions), validated. */
export const DEFAULT_PROTOCOL: Protocol = parseProtocol(defaultProtocolJson, { source: 'broekens2010.json' });

/** Bundled protocols by name, for `?protocol=<name>`. */
export const BUNDLED_PROTOCOLS: Readonly<Record<string, Protocol>> = Object.freeze({
  broekens2010: DEFAULT_PROTOCOL,
});

/** The gain (intensity) of a condition. */
export function conditionGain(p: Protocol, conditionId: number): number {
  const c = findCondition(p, conditionId);
  return p.gains[c.gain]!;
}

/** The condition with an id. @throws Error naming the id and the ids that exist. */
export function findCondition(p: Protocol, conditionId: number): ProtocolCondition {
  const c = p.conditions.find((x) => x.id === conditionId);
  if (!c)
    throw new Error(
      `condition ${conditionId} is not in protocol ${p.id}; ids: ${p.conditions.map((x) => x.id).join(', ')}`,
    );
  return c;
}
