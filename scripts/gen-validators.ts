/**
 * Generates src/generated/ from the JSON Schemas in schemas/ (the data contract, written once):
 *
 * - `schema-types.ts`: a TypeScript type for every schema (protocol, results and its trial, export,
 *   render batch, rigs) and for the server's request bodies derived from them (src/server/schemas.ts);
 * - `validators.js`, `server-validators.js`, `render-batch-validator.js` (+ `.d.ts`): ajv "standalone"
 *   validators, so the browser validates without compiling code at run time (no `unsafe-eval` under
 *   a strict CSP); each is a type guard (`(x: unknown) => x is ResultsDocument`) whose `errors` say
 *   what failed. One module per consumer ({@link MODULES}), so the study's bundle holds only its own.
 *
 * Run `npm run gen:validators` after editing a schema (`-- --out <dir>` writes elsewhere); a unit test
 * regenerates into a temporary folder and fails when src/generated/ is stale.
 */
import Ajv2020 from 'ajv/dist/2020.js';
import addFormats from 'ajv-formats';
import standaloneCode from 'ajv/dist/standalone/index.js';
import { mkdirSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { COMPLETE_SCHEMA, SCHEMA_BASE, sessionCreateSchema } from '../src/server/schemas.js';
import { SchemaPrinter, pascalCase, type NamedSchema } from './schema-to-ts.js';

type Json = Record<string, unknown>;

const root = new URL('..', import.meta.url);
const read = (p: string): Json => JSON.parse(readFileSync(new URL(p, root), 'utf8')) as Json;

/** How one schema file's types are named: the root, and subschemas by JSON Pointer. */
interface TypeNames {
  readonly file: string;
  readonly name: string;
  /** Prefix of the names of `$defs` not named in `names`. */
  readonly prefix: string;
  readonly names?: Readonly<Record<string, string>>;
  readonly readonly?: boolean;
}

/** Names of the generated types. Schemas not listed here get `pascalCase(file)` and their $defs a prefix. */
const TYPE_NAMES: readonly TypeNames[] = [
  {
    file: 'protocol.schema.json',
    name: 'Protocol',
    prefix: 'Protocol',
    readonly: true,
    names: {
      '/$defs/condition': 'ProtocolCondition',
      '/$defs/scale': 'Scale',
      '/properties/timing': 'ProtocolTiming',
      '/properties/labels/items': 'ProtocolLabel',
      '/properties/naturalness': 'NaturalnessScale',
      '/properties/order': 'ProtocolOrder',
      '/properties/practice/items': 'PracticeTrial',
      '/properties/screen': 'ProtocolScreen',
      '/properties/completion': 'ProtocolCompletion',
      '/properties/texts': 'ProtocolTexts',
      '/$defs/headSource': 'HeadSource',
      '/$defs/headQuery': 'HeadQuery',
    },
  },
  {
    file: 'results.schema.json',
    name: 'ResultsDocument',
    prefix: 'Results',
    names: {
      '/properties/participant': 'Participant',
      '/properties/session': 'ResultsSession',
      '/$defs/trial': 'TrialRecord',
      '/$defs/trial/properties/condition': 'TrialCondition',
      '/$defs/show': 'ShowRecord',
      '/$defs/identity': 'HeadIdentity',
      '/$defs/sampledHead': 'SampledHead',
    },
  },
  { file: 'results-export.schema.json', name: 'ResultsExport', prefix: 'Export' },
  {
    file: 'render-batch.schema.json',
    name: 'RenderBatchSpec',
    prefix: 'Render',
    names: { '/$defs/options': 'RenderOptions', '/properties/stimuli/items': 'RenderStimulus' },
  },
  { file: 'rig.schema.json', name: 'RigFile', prefix: 'Rig' },
];

/** One generated validator module: its file name (without .js), ajv options and exports. */
interface ValidatorModule {
  readonly file: string;
  /** What imports it (for the header comment). */
  readonly for: string;
  /** Schemas (files of schemas/ or derived ones) to add to ajv. */
  readonly schemas: readonly string[];
  /** ajv's strictRequired: off for schemas whose `anyOf` branches only list `required` keys. */
  readonly strictRequired?: boolean;
  /** Export name → schema (relative to SCHEMA_BASE) and the type it guards. */
  readonly exports: readonly { name: string; ref: string; type: string }[];
}

/** The validator modules of src/generated/ (one per consumer, so that a bundle holds only its own). */
const MODULES: readonly ValidatorModule[] = [
  {
    file: 'validators',
    for: 'the study, the CLI, the heads build and the tests',
    schemas: [
      'heads.schema.json',
      'protocol.schema.json',
      'results.schema.json',
      'results-export.schema.json',
    ],
    exports: [
      { name: 'validateProtocol', ref: 'protocol.schema.json', type: 'Protocol' },
      { name: 'validateHeads', ref: 'heads.schema.json', type: 'Heads' },
      { name: 'validateResults', ref: 'results.schema.json', type: 'ResultsDocument' },
      { name: 'validateTrial', ref: 'results.schema.json#/$defs/trial', type: 'TrialRecord' },
      { name: 'validateExport', ref: 'results-export.schema.json', type: 'ResultsExport' },
    ],
  },
  {
    file: 'server-validators',
    for: 'the results server (src/server/validate.ts)',
    schemas: [
      'heads.schema.json',
      'protocol.schema.json',
      'session-create.schema.json',
      'session-complete.schema.json',
    ],
    exports: [
      { name: 'validateSessionCreate', ref: 'session-create.schema.json', type: 'SessionCreateBody' },
      { name: 'validateSessionComplete', ref: 'session-complete.schema.json', type: 'SessionCompleteBody' },
    ],
  },
  {
    file: 'render-batch-validator',
    for: 'the render CLI (src/cli/render-batch.ts)',
    schemas: ['render-batch.schema.json'],
    strictRequired: false,
    exports: [{ name: 'validateRenderBatch', ref: 'render-batch.schema.json', type: 'RenderBatchSpec' }],
  },
];

const HEADER = '// Generated by scripts/gen-validators.ts from schemas/*.json. Do not edit.';

function pointer(doc: Json, ptr: string): Json {
  let node: unknown = doc;
  for (const raw of ptr.split('/').slice(1)) {
    const part = raw.replace(/~1/g, '/').replace(/~0/g, '~');
    node = (node as Json | undefined)?.[part];
  }
  if (!node || typeof node !== 'object') throw new Error(`gen-validators: no schema at ${ptr}`);
  return node as Json;
}

/** Every schema file of schemas/, parsed, by file name. */
function readSchemas(): Map<string, Json> {
  const files = readdirSync(new URL('schemas/', root))
    .filter((f) => f.endsWith('.schema.json'))
    .sort();
  return new Map(files.map((f) => [f, read(`schemas/${f}`)]));
}

/** The source of src/generated/schema-types.ts. */
export function generateTypes(schemas = readSchemas()): string {
  const all = withDerived(schemas);
  const byId = new Map([...all.values()].map((s) => [String(s.$id), s]));
  const printer = new SchemaPrinter((ref, from) => {
    const [file, fragment = ''] = ref.split('#');
    const base = file
      ? (byId.get(file) ?? all.get(file) ?? byId.get(`${SCHEMA_BASE}${file}`))
      : (from as Json);
    if (!base) throw new Error(`gen-validators: cannot resolve $ref ${JSON.stringify(ref)}`);
    return { schema: fragment ? pointer(base, fragment) : base, base };
  });
  const roots: NamedSchema[] = [];
  const named = (schema: Json, name: string, base: Json, ro?: boolean) => {
    roots.push({ name, schema, base, ...(ro ? { readonly: true } : {}) });
  };
  for (const [file, schema] of schemas) {
    const cfg = TYPE_NAMES.find((t) => t.file === file);
    const prefix = cfg?.prefix ?? pascalCase(file.replace(/\.schema\.json$/, ''));
    named(schema, cfg?.name ?? prefix, schema, cfg?.readonly);
    for (const [ptr, name] of Object.entries(cfg?.names ?? {}))
      named(pointer(schema, ptr), name, schema, cfg?.readonly);
    for (const [def, sub] of Object.entries((schema.$defs ?? {}) as Record<string, Json>)) {
      if (!roots.some((r) => r.schema === sub))
        named(sub, `${prefix}${pascalCase(def)}`, schema, cfg?.readonly);
    }
  }
  for (const [file, name] of [
    ['session-create.schema.json', 'SessionCreateBody'],
    ['session-complete.schema.json', 'SessionCompleteBody'],
  ] as const)
    named(all.get(file)!, name, all.get(file)!);
  return `${HEADER}\n/* eslint-disable */\n\n${printer.print(roots)}`;
}

/** ajv's standalone code for `exports`, rewritten as an ES module (Vite and Node load it natively). */
function standalone(ajv: Ajv2020, exports: Record<string, string>): string {
  const code = standaloneCode(ajv, exports);
  const esm = code
    .replace(
      /const (func\d+) = require\("ajv\/dist\/runtime\/ucs2length"\)\.default;/,
      'const $1 = (s) => { let n = 0; for (const _ of s) n++; return n; };',
    )
    .replace(/require\("ajv-formats\/dist\/formats"\)\.fullFormats/g, 'fullFormats');
  if (/require\(/.test(esm))
    throw new Error('gen-validators: unexpected require() left in the standalone code');
  return [
    HEADER,
    '// @ts-nocheck',
    '/* eslint-disable */',
    ...(esm.includes('fullFormats') ? ['import { fullFormats } from "ajv-formats/dist/formats.js";'] : []),
    esm.replace('"use strict";', ''),
  ].join('\n');
}

/** The schemas of schemas/ plus those the server derives from them, by file name. */
function withDerived(schemas: Map<string, Json>): Map<string, Json> {
  return new Map([
    ...schemas,
    ['session-create.schema.json', sessionCreateSchema(schemas.get('results.schema.json')!)],
    ['session-complete.schema.json', COMPLETE_SCHEMA as unknown as Json],
  ]);
}

/** The source of a validator module (`m.file`.js). */
export function generateValidators(m: ValidatorModule, schemas = readSchemas()): string {
  const all = withDerived(schemas);
  const ajv = new Ajv2020({
    allErrors: true,
    strict: true,
    ...(m.strictRequired === false ? { strictRequired: false } : {}),
    code: { source: true, esm: true, lines: true },
  });
  addFormats(ajv);
  for (const f of m.schemas) ajv.addSchema(all.get(f)!);
  return standalone(ajv, Object.fromEntries(m.exports.map((v) => [v.name, `${SCHEMA_BASE}${v.ref}`])));
}

const ERROR_TYPES = `/** One validation error (ajv's ErrorObject). */
export interface SchemaError {
  /** JSON Pointer of the bad value, e.g. "/trials/3/ratings/joy"; "" for the document. */
  instancePath: string;
  schemaPath: string;
  keyword: string;
  params: Record<string, unknown>;
  message?: string;
}
/** A type guard for T; after a false result, \`errors\` lists every problem found (else null). */
export interface Validator<T> {
  (data: unknown): data is T;
  errors?: SchemaError[] | null;
}`;

/** The source of a validator module's declarations (`m.file`.d.ts). */
export function generateValidatorTypes(m: ValidatorModule): string {
  const types = [...new Set(m.exports.map((v) => v.type))].join(', ');
  return [
    HEADER,
    `// Type guards for ${m.for}.`,
    `import type { ${types} } from './schema-types.js';`,
    m.file === 'validators' ? ERROR_TYPES : "import type { Validator } from './validators.js';",
    ...m.exports.map(
      (v) => `/** Validates against schemas/${v.ref}. */\nexport const ${v.name}: Validator<${v.type}>;`,
    ),
    '',
  ].join('\n');
}

/** Every generated file: name in src/generated/ → contents. */
export function generateAll(): Record<string, string> {
  const schemas = readSchemas();
  const out: Record<string, string> = { 'schema-types.ts': generateTypes(schemas) };
  for (const m of MODULES) {
    out[`${m.file}.js`] = generateValidators(m, schemas);
    out[`${m.file}.d.ts`] = generateValidatorTypes(m);
  }
  return out;
}

/** Writes every generated file into `dir`. */
export function writeGenerated(dir: string): string[] {
  mkdirSync(dir, { recursive: true });
  return Object.entries(generateAll()).map(([name, text]) => {
    writeFileSync(join(dir, name), text);
    return join(dir, name);
  });
}

const isMain = process.argv[1] && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (isMain) {
  const i = process.argv.indexOf('--out');
  const dir = i > 0 ? resolve(process.argv[i + 1] ?? '.') : fileURLToPath(new URL('src/generated/', root));
  for (const f of writeGenerated(dir)) console.error(`wrote ${f}`);
}
