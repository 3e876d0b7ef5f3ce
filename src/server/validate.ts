import { readFileSync } from 'node:fs';
import Ajv2020, { type ErrorObject, type ValidateFunction } from 'ajv/dist/2020.js';
import addFormats from 'ajv-formats';
import { HttpError, type FieldError } from './http.js';

const SCHEMA_DIR = new URL('../../schemas/', import.meta.url);
const BASE = 'https://emoface.dev/schemas/';

/** A schema of the repo's schemas/ directory, parsed. */
export function readSchema(name: string): Record<string, unknown> {
  return JSON.parse(readFileSync(new URL(name, SCHEMA_DIR), 'utf8')) as Record<string, unknown>;
}

/**
 * The session-create body: a results document (schemas/results.schema.json) before its first trial,
 * i.e. `trials` absent or empty. Derived from the results schema so the two cannot drift apart.
 */
export function sessionCreateSchema(): Record<string, unknown> {
  const results = readSchema('results.schema.json');
  const properties = { ...(results.properties as Record<string, unknown>) };
  properties.trials = {
    type: 'array',
    maxItems: 0,
    description: 'Absent or empty: trials are PUT one by one.',
  };
  return {
    ...results,
    $id: `${BASE}session-create.schema.json`,
    title: 'emoface session-create body: a results document without trials',
    properties,
    required: (results.required as string[]).filter((k) => k !== 'trials'),
  };
}

/** The complete-session body. */
export const COMPLETE_SCHEMA = {
  $id: `${BASE}session-complete.schema.json`,
  type: 'object',
  additionalProperties: false,
  properties: { completedAt: { type: 'string', format: 'date-time' } },
} as const;

/** Field errors of an ajv run, each naming the offending field by JSON Pointer. */
export function fieldErrors(errors: readonly ErrorObject[] | null | undefined): FieldError[] {
  return (errors ?? []).slice(0, 20).map((e) => {
    const p = e.params as Record<string, unknown>;
    let field = e.instancePath || '/';
    let message = e.message ?? e.keyword;
    if (e.keyword === 'required') {
      field = `${e.instancePath}/${String(p.missingProperty)}`;
      message = 'is required';
    } else if (e.keyword === 'additionalProperties') {
      field = `${e.instancePath}/${String(p.additionalProperty)}`;
      message = 'is not allowed here';
    } else if (e.keyword === 'enum') {
      message = `must be one of ${JSON.stringify(p.allowedValues)}`;
    } else if (e.keyword === 'const') {
      message = `must be ${JSON.stringify(p.allowedValue)}`;
    }
    return { field, message };
  });
}

/** Compiled validators of every request body the API accepts. */
export interface BodyValidators {
  readonly sessionCreate: ValidateFunction;
  readonly trial: ValidateFunction;
  readonly complete: ValidateFunction;
}

/** Compiles the validators (ajv, draft 2020-12, formats) from the repo's JSON Schemas. */
export function createValidators(): BodyValidators {
  const ajv = new Ajv2020({ allErrors: true, strict: true });
  addFormats(ajv);
  ajv.addSchema(readSchema('protocol.schema.json'));
  ajv.addSchema(readSchema('results.schema.json'));
  return {
    sessionCreate: ajv.compile(sessionCreateSchema()),
    trial: ajv.getSchema(`${BASE}results.schema.json#/$defs/trial`)!,
    complete: ajv.compile(COMPLETE_SCHEMA),
  };
}

/** Throws a 400 naming the fields when `body` fails `validate`; `what` names the body in the message. */
export function check<T>(validate: ValidateFunction, body: unknown, what: string): T {
  if (body === undefined)
    throw new HttpError(400, 'validation', `${what}: a JSON body is required`, [
      { field: '/', message: 'is required' },
    ]);
  if (!validate(body)) {
    const details = fieldErrors(validate.errors);
    const first = details[0]!;
    throw new HttpError(400, 'validation', `${what}: ${first.field} ${first.message}`, details);
  }
  return body as T;
}
