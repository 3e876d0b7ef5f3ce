import type { SessionCompleteBody, SessionCreateBody, TrialRecord } from '../generated/schema-types.js';
import { validateSessionComplete, validateSessionCreate } from '../generated/server-validators.js';
import { validateTrial, type SchemaError, type Validator } from '../generated/validators.js';
import { HttpError, type FieldError } from './http.js';

export { COMPLETE_SCHEMA, readSchema, sessionCreateSchema } from './schemas.js';

/** Field errors of a validator run, each naming the offending field by JSON Pointer. */
export function fieldErrors(errors: readonly SchemaError[] | null | undefined): FieldError[] {
  return (errors ?? []).slice(0, 20).map((e) => {
    const p = e.params;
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

/** The type-guard validators of every request body the API accepts. */
export interface BodyValidators {
  readonly sessionCreate: Validator<SessionCreateBody>;
  readonly trial: Validator<TrialRecord>;
  readonly complete: Validator<SessionCompleteBody>;
}

/**
 * The validators, generated from the repo's JSON Schemas by scripts/gen-validators.ts (ajv, draft
 * 2020-12, formats): the session-create body's schema is derived from the results schema
 * ({@link sessionCreateSchema}), a trial is results.schema.json `$defs/trial`.
 */
export function createValidators(): BodyValidators {
  return { sessionCreate: validateSessionCreate, trial: validateTrial, complete: validateSessionComplete };
}

/** Throws a 400 naming the fields when `body` fails `validate`; `what` names the body in the message. */
export function check<T>(validate: Validator<T>, body: unknown, what: string): T {
  if (body === undefined)
    throw new HttpError(400, 'validation', `${what}: a JSON body is required`, [
      { field: '/', message: 'is required' },
    ]);
  if (!validate(body)) {
    const details = fieldErrors(validate.errors);
    const first = details[0]!;
    throw new HttpError(400, 'validation', `${what}: ${first.field} ${first.message}`, details);
  }
  return body;
}
