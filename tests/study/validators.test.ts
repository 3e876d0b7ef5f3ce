import { mkdtempSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, expectTypeOf, it } from 'vitest';
import { writeGenerated } from '../../scripts/gen-validators.js';
import { SchemaPrinter } from '../../scripts/schema-to-ts.js';
import type { Protocol, ResultsDocument, TrialRecord } from '../../src/generated/schema-types.js';
import { validateProtocol, validateResults, validateTrial } from '../../src/generated/validators.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import { simulateParticipant } from '../../src/study/simulate.js';

const GENERATED = new URL('../../src/generated/', import.meta.url).pathname;

describe('generated types and validators', () => {
  it('src/generated/ is up to date with schemas/ (run npm run gen:validators)', () => {
    const dir = mkdtempSync(join(tmpdir(), 'emoface-gen-'));
    try {
      writeGenerated(dir);
      const fresh = readdirSync(dir).sort();
      expect(readdirSync(GENERATED).sort()).toEqual(fresh);
      for (const f of fresh) {
        const same = readFileSync(join(dir, f), 'utf8') === readFileSync(join(GENERATED, f), 'utf8');
        expect(same, `src/generated/${f} is stale: run npm run gen:validators`).toBe(true);
      }
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('the validators are type guards with their errors', () => {
    const x: unknown = structuredClone(DEFAULT_PROTOCOL);
    expect(validateProtocol(x)).toBe(true);
    if (validateProtocol(x)) expectTypeOf(x).toEqualTypeOf<Protocol>();
    expectTypeOf(validateResults).guards.toEqualTypeOf<ResultsDocument>();
    expectTypeOf(validateTrial).guards.toEqualTypeOf<TrialRecord>();
    const doc = simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: 'p1' });
    const trial: unknown = { ...doc.trials[3], nrShows: 0 };
    expect(validateTrial(trial)).toBe(false);
    expect(validateTrial.errors).toEqual([
      expect.objectContaining({ instancePath: '/nrShows', keyword: 'minimum', message: 'must be >= 1' }),
    ]);
  });

  it('Protocol.texts has every required text as a string (no non-null assertions needed)', () => {
    expectTypeOf(DEFAULT_PROTOCOL.texts.welcome).toEqualTypeOf<string>();
    expectTypeOf(DEFAULT_PROTOCOL.texts.thanks).toEqualTypeOf<string>();
  });
});

describe('schema-to-ts', () => {
  const print = (schema: Record<string, unknown>, readonly = false) =>
    new SchemaPrinter(() => {
      throw new Error('no refs here');
    }).print([{ name: 'T', schema, readonly }]);

  it('prints required, optional, nullable, enum, const, maps, tuples and empty arrays', () => {
    expect(
      print({
        type: 'object',
        description: 'A thing.',
        additionalProperties: false,
        required: ['a', 'kind'],
        properties: {
          a: { type: 'integer', description: 'metres' },
          b: { type: ['string', 'null'] },
          kind: { const: 'x/1' },
          view: { enum: ['frontal', 'lateral'] },
          map: { type: 'object', additionalProperties: { type: 'number' } },
          v: { type: 'array', items: { type: 'number' }, minItems: 3, maxItems: 3 },
          none: { type: 'array', maxItems: 0 },
          list: { type: 'array', items: { enum: [1, 2] } },
        },
      }),
    ).toBe(`/** A thing. */
export interface T {
  /** metres */
  a: number;
  b?: string | null;
  kind: "x/1";
  view?: "frontal" | "lateral";
  map?: {
    [k: string]: number;
  };
  v?: [number, number, number];
  none?: [];
  list?: (1 | 2)[];
}
`);
  });

  it('prints readonly types and anyOf of required keys as a union of branches', () => {
    expect(
      print(
        {
          type: 'object',
          properties: { p: { type: 'string' }, s: { type: 'array', items: { type: 'string' } } },
          anyOf: [{ required: ['p'] }, { required: ['s'] }],
        },
        true,
      ),
    ).toBe(`export type T = {
  readonly p?: string;
  readonly s?: readonly string[];
} & ({ readonly p: string } | { readonly s: readonly string[] });
`);
  });
});
