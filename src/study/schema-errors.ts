import type { SchemaError } from '../generated/validators.js';

/**
 * Turns ajv errors into readable lines that name the field, e.g.
 * `conditions[0].gain: must be one of the gains: high, low` or `texts: missing required "welcome"`.
 */
export function formatSchemaErrors(errors: readonly SchemaError[] | null | undefined): string[] {
  return (errors ?? []).map((e) => {
    const path = pointerToPath(e.instancePath) || '(document)';
    switch (e.keyword) {
      case 'required':
        return `${path}: missing required "${String(e.params.missingProperty)}"`;
      case 'additionalProperties':
        return `${path}: unknown property "${String(e.params.additionalProperty)}"`;
      case 'enum':
        return `${path}: must be one of ${(e.params.allowedValues as unknown[]).map((v) => JSON.stringify(v)).join(', ')}`;
      case 'const':
        return `${path}: must be ${JSON.stringify(e.params.allowedValue)}`;
      default:
        return `${path}: ${e.message ?? e.keyword}`;
    }
  });
}

/** `/conditions/0/gain` → `conditions[0].gain`. */
export function pointerToPath(pointer: string): string {
  return pointer
    .split('/')
    .slice(1)
    .map((p) => p.replace(/~1/g, '/').replace(/~0/g, '~'))
    .reduce((acc, part) => (/^\d+$/.test(part) ? `${acc}[${part}]` : acc ? `${acc}.${part}` : part), '');
}
