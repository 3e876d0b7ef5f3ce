import type { SchemaError } from '../generated/validators.js';

/**
 * Turns ajv errors into readable lines that name the field, e.g.
 * `conditions[0].view: "side" is not allowed; must be one of "frontal", "lateral"` or
 * `texts: missing required "welcome"`. With `data` (the validated document) an enum error names the
 * bad value. ajv's `if` errors ("must match "then" schema") are left out: the errors of the branch
 * taken say what is wrong.
 */
export function formatSchemaErrors(
  errors: readonly SchemaError[] | null | undefined,
  data?: unknown,
): string[] {
  return (errors ?? [])
    .filter((e) => e.keyword !== 'if')
    .map((e) => {
      const path = pointerToPath(e.instancePath) || '(document)';
      switch (e.keyword) {
        case 'required':
          return `${path}: missing required "${String(e.params.missingProperty)}"`;
        case 'additionalProperties':
          return `${path}: unknown property "${String(e.params.additionalProperty)}"`;
        case 'enum':
          return `${path}: ${data === undefined ? '' : `${JSON.stringify(valueAt(data, e.instancePath))} is not allowed; `}must be one of ${(e.params.allowedValues as unknown[]).map((v) => JSON.stringify(v)).join(', ')}`;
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

/** The value at a JSON Pointer of `data` (undefined when absent). */
function valueAt(data: unknown, pointer: string): unknown {
  let node = data;
  for (const raw of pointer.split('/').slice(1)) {
    const key = raw.replace(/~1/g, '/').replace(/~0/g, '~');
    node = node !== null && typeof node === 'object' ? (node as Record<string, unknown>)[key] : undefined;
  }
  return node;
}
