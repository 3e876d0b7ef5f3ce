import { readFileSync } from 'node:fs';

/**
 * The repository's schemas/ directory, which the server reads at run time (served under /api/schemas/).
 * Resolved against this module: src/server/ from source, dist-server/server/ compiled
 * (vite.server.config.ts keeps the bundle at the same depth below the root).
 */
export const SCHEMA_DIR = new URL('../../schemas/', import.meta.url);

/** Base of every emoface schema `$id`. */
export const SCHEMA_BASE = 'https://emoface.dev/schemas/';

/** A schema of the repo's schemas/ directory, parsed. */
export function readSchema(name: string): Record<string, unknown> {
  return JSON.parse(readFileSync(new URL(name, SCHEMA_DIR), 'utf8')) as Record<string, unknown>;
}

/**
 * The session-create body: a results document (schemas/results.schema.json) before its first trial,
 * i.e. `trials` absent or empty. Derived from the results schema so the two cannot drift apart; its
 * subschemas are the results schema's own objects (scripts/gen-validators.ts relies on that to
 * name their types).
 * @param results The parsed results schema; default read from schemas/.
 */
export function sessionCreateSchema(
  results: Record<string, unknown> = readSchema('results.schema.json'),
): Record<string, unknown> {
  const properties = { ...(results.properties as Record<string, unknown>) };
  properties.trials = {
    type: 'array',
    maxItems: 0,
    description: 'Absent or empty: trials are PUT one by one.',
  };
  return {
    ...results,
    $id: `${SCHEMA_BASE}session-create.schema.json`,
    title: 'emoface session-create body: a results document without trials',
    description: 'A results document (schemas/results.schema.json) before its first trial.',
    properties,
    required: (results.required as string[]).filter((k) => k !== 'trials'),
  };
}

/** The complete-session body. */
export const COMPLETE_SCHEMA = {
  $id: `${SCHEMA_BASE}session-complete.schema.json`,
  title: 'emoface session-complete body',
  type: 'object',
  additionalProperties: false,
  properties: { completedAt: { type: 'string', format: 'date-time' } },
} as const;
