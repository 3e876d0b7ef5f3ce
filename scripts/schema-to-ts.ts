/**
 * A small JSON Schema (draft 2020-12) → TypeScript declaration printer for the schemas in schemas/,
 * used by scripts/gen-validators.ts. It covers the keywords those schemas use and types them exactly
 * where TypeScript can say it:
 *
 * - `type` (also lists such as `["number", "null"]`), `const`, `enum`; `integer` is `number`;
 * - `properties` + `required` (optional keys get `?`), `additionalProperties` as a string index
 *   signature (an object with `properties` and no `additionalProperties` is typed by its properties);
 * - `items` as `T[]`, `maxItems: 0` as `[]`, and `minItems === maxItems ≤ 4` as a tuple;
 * - `$ref` (local `#/$defs/…` and other schema files by `$id` or relative name) and `allOf` as
 *   intersections, `anyOf`/`oneOf` as unions; an `anyOf` whose branches only list `required` keys
 *   makes those keys required in each branch (`T & ({ a: A } | { b: B })`); `if`/`then`/`else` with
 *   both branches as the union `Then | Else` (the `if` itself is left to the validators);
 * - `description` as TSDoc.
 *
 * Keywords that constrain values but not shapes (`minimum`, `pattern`, `format`, `if`/`then`, …) are
 * left to the validators. Named schemas (a root, its `$defs`, or any subschema given a name) are
 * emitted once and referred to by name, recognised by object identity wherever they occur.
 */

/** A JSON Schema node as parsed JSON. */
export type SchemaNode = boolean | { readonly [k: string]: unknown };

/** One schema to emit as a named type. */
export interface NamedSchema {
  /** TypeScript name of the type. */
  readonly name: string;
  /** The schema object (identity matters: other schemas refer to it by object). */
  readonly schema: Record<string, unknown>;
  /** The schema document it is part of, against which its local `$ref`s resolve (default: itself). */
  readonly base?: object;
  /** Emit properties and arrays readonly (default false). */
  readonly readonly?: boolean;
}

/** A resolved `$ref`: the target schema and the document it is part of. */
export interface Resolved {
  readonly schema: object | boolean;
  readonly base: object;
}

const IDENT = /^[A-Za-z_$][A-Za-z0-9_$]*$/;

/** `t` in parentheses when it is a union or intersection at its top level (outside braces). */
function wrap(t: string): string {
  let depth = 0;
  for (let i = 0; i < t.length; i++) {
    const c = t[i]!;
    if (c === '{' || c === '(' || c === '[') depth++;
    else if (c === '}' || c === ')' || c === ']') depth--;
    else if (depth === 0 && (c === '|' || c === '&') && t[i - 1] === ' ') return `(${t})`;
  }
  return t;
}

/** `foo bar-baz` → `FooBarBaz`. */
export function pascalCase(s: string): string {
  return s
    .split(/[^A-Za-z0-9]+/)
    .filter(Boolean)
    .map((w) => w[0]!.toUpperCase() + w.slice(1))
    .join('');
}

function tsdoc(description: unknown, indent: string): string {
  if (typeof description !== 'string' || !description) return '';
  const lines = description.replace(/\*\//g, '*\\/').split('\n');
  if (lines.length === 1) return `${indent}/** ${lines[0]} */\n`;
  return `${indent}/**\n${lines.map((l) => `${indent} * ${l}`.trimEnd()).join('\n')}\n${indent} */\n`;
}

/** Prints TypeScript declarations for named JSON Schemas; `$ref`s resolve through `resolve`. */
export class SchemaPrinter {
  readonly #names = new Map<object, string>();
  readonly #resolve: (ref: string, base: object) => Resolved;

  /**
   * @param resolve Resolves a `$ref` value seen inside schema document `base` to its target.
   * @throws Error for a ref it cannot resolve.
   */
  constructor(resolve: (ref: string, base: object) => Resolved) {
    this.#resolve = resolve;
  }

  /** Declares names before printing, so that every occurrence of these schemas prints as the name. */
  name(schema: object, name: string): void {
    const prior = this.#names.get(schema);
    if (prior && prior !== name) throw new Error(`schema named twice: ${prior} and ${name}`);
    this.#names.set(schema, name);
  }

  /** The declarations of `schemas`, in order. */
  print(schemas: readonly NamedSchema[]): string {
    for (const s of schemas) this.name(s.schema, s.name);
    const out: string[] = [];
    for (const s of schemas) {
      this.#root = s.base ?? s.schema;
      this.#ro = s.readonly ?? false;
      const body = this.#type(s.schema, '', true);
      const doc = tsdoc(s.schema.description ?? s.schema.title, '');
      out.push(
        body.startsWith('{') && this.#isPlainObject(s.schema)
          ? `${doc}export interface ${s.name} ${body}\n`
          : `${doc}export type ${s.name} = ${body};\n`,
      );
    }
    return out.join('\n');
  }

  #root: object = {};
  #ro = false;

  #isPlainObject(s: Record<string, unknown>): boolean {
    return (
      this.#isObjectType(s) &&
      s.$ref === undefined &&
      s.allOf === undefined &&
      s.anyOf === undefined &&
      s.oneOf === undefined &&
      s.then === undefined
    );
  }

  #isObjectType(s: Record<string, unknown>): boolean {
    return (
      s.type === 'object' ||
      (s.type === undefined && (s.properties !== undefined || s.required !== undefined))
    );
  }

  /** The type of schema `s` at indentation `indent`; `top` when `s` is the named schema being printed. */
  #type(s: SchemaNode, indent: string, top = false): string {
    if (s === true) return 'unknown';
    if (s === false) return 'never';
    if (!top) {
      const name = this.#names.get(s);
      if (name) return name;
    }
    const parts: string[] = [];
    if (typeof s.$ref === 'string') parts.push(this.#ref(s.$ref, indent));
    for (const sub of (s.allOf as SchemaNode[] | undefined) ?? []) parts.push(this.#type(sub, indent));
    const branched = s.then !== undefined && s.else !== undefined;
    const own = branched && s.properties === undefined ? null : this.#own(s, indent);
    if (own !== null && !(own === '{}' && parts.length > 0)) parts.push(own);
    if (branched) {
      const [yes, no] = [s.then, s.else].map((b) => wrap(this.#type(b as SchemaNode, indent)));
      parts.push(`${yes} | ${no}`);
    }
    const union = (s.anyOf ?? s.oneOf) as SchemaNode[] | undefined;
    if (union) {
      const requiredOnly = union.every(
        (b) => typeof b === 'object' && Object.keys(b).every((k) => k === 'required'),
      );
      const branches = requiredOnly
        ? union.map((b) => this.#requiredBranch(s, (b as { required: string[] }).required, indent))
        : union.map((b) => this.#type(b, indent));
      parts.push(branches.map((b) => (branches.length > 1 ? wrap(b) : b)).join(' | '));
    }
    if (parts.length === 0) return 'unknown';
    return parts.length === 1 ? parts[0]! : parts.map(wrap).join(' & ');
  }

  #ref(ref: string, indent: string): string {
    const target = this.#resolve(ref, this.#root);
    const prior = this.#root;
    this.#root = target.base;
    try {
      return this.#type(target.schema as SchemaNode, indent);
    } finally {
      this.#root = prior;
    }
  }

  /** `{ k: T }` for each required key of an anyOf branch, typed from the parent's properties. */
  #requiredBranch(parent: Record<string, unknown>, keys: readonly string[], indent: string): string {
    const props = (parent.properties ?? {}) as Record<string, SchemaNode>;
    const ro = this.#ro ? 'readonly ' : '';
    return `{ ${keys.map((k) => `${ro}${this.#key(k)}: ${props[k] === undefined ? 'unknown' : this.#type(props[k], indent)}`).join('; ')} }`;
  }

  #key(k: string): string {
    return IDENT.test(k) ? k : JSON.stringify(k);
  }

  /** The type from `s`'s own keywords (not $ref / allOf / anyOf), or null when they say nothing. */
  #own(s: Record<string, unknown>, indent: string): string | null {
    if (s.const !== undefined) return JSON.stringify(s.const);
    if (Array.isArray(s.enum)) return s.enum.map((v) => JSON.stringify(v)).join(' | ');
    const types = Array.isArray(s.type) ? (s.type as string[]) : typeof s.type === 'string' ? [s.type] : [];
    if (types.length === 0) {
      if (s.properties !== undefined || s.additionalProperties !== undefined || s.required !== undefined)
        return this.#object(s, indent);
      if (s.items !== undefined) return this.#array(s, indent);
      return null;
    }
    return types
      .map((t) => {
        switch (t) {
          case 'string':
            return 'string';
          case 'number':
          case 'integer':
            return 'number';
          case 'boolean':
            return 'boolean';
          case 'null':
            return 'null';
          case 'array':
            return this.#array(s, indent);
          case 'object':
            return this.#object(s, indent);
          default:
            throw new Error(`schema-to-ts: unknown type ${JSON.stringify(t)}`);
        }
      })
      .join(' | ');
  }

  #array(s: Record<string, unknown>, indent: string): string {
    const ro = this.#ro ? 'readonly ' : '';
    if (s.maxItems === 0) return `${ro}[]`;
    const item = s.items === undefined ? 'unknown' : this.#type(s.items as SchemaNode, indent);
    const n = s.minItems;
    if (typeof n === 'number' && n === s.maxItems && n >= 1 && n <= 4)
      return `${ro}[${Array.from({ length: n }, () => item).join(', ')}]`;
    return `${ro}${wrap(item)}[]`;
  }

  #object(s: Record<string, unknown>, indent: string): string {
    const props = (s.properties ?? {}) as Record<string, SchemaNode>;
    const required = new Set((s.required as string[] | undefined) ?? []);
    const inner = `${indent}  `;
    const ro = this.#ro ? 'readonly ' : '';
    const lines: string[] = [];
    for (const [k, v] of Object.entries(props)) {
      const doc = typeof v === 'object' ? tsdoc(v.description, inner) : '';
      lines.push(`${doc}${inner}${ro}${this.#key(k)}${required.has(k) ? '' : '?'}: ${this.#type(v, inner)};`);
    }
    // Required keys declared only by a sibling $ref / allOf are typed there; required keys without
    // any declaration are unknown.
    const ap = s.additionalProperties;
    if (ap !== undefined && ap !== false) {
      lines.push(`${inner}${ro}[k: string]: ${this.#type(ap as SchemaNode, inner)};`);
    } else if (
      ap === undefined &&
      s.properties === undefined &&
      s.$ref === undefined &&
      s.allOf === undefined
    ) {
      lines.push(`${inner}${ro}[k: string]: unknown;`);
    }
    if (lines.length === 0) return '{}';
    return `{\n${lines.join('\n')}\n${indent}}`;
  }
}
