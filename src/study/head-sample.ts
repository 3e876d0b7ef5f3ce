/**
 * Heads that sample the head catalogue (`heads/heads.json`, schemas/heads.schema.json): a protocol's
 * head may be a list of catalogue ids (or aliases) or a query over the catalogue's sex, age and
 * ancestry. {@link resolveHeadSamples} resolves them against the catalogue; {@link sampleRows} picks
 * each participant's row of a balanced Latin square over a sample's heads, the same machinery (and
 * the same `seed mod rows`) as the blocked trial order; {@link conditionIdentity} says which head a
 * condition shows.
 */
import type {
  HeadIdentity,
  HeadQuery,
  Heads,
  HeadsHead,
  Protocol,
  ResultsSession,
  SampledHead,
} from '../generated/schema-types.js';
import { validateHeads } from '../generated/validators.js';
import { balancedLatinSquare } from './order.js';
import { ProtocolError } from './protocol.js';
import { formatSchemaErrors } from './schema-errors.js';

export type { HeadIdentity, HeadQuery, Heads, HeadsHead, SampledHead } from '../generated/schema-types.js';

/** Where the study finds the catalogue: the app's heads folder, same origin. */
export const HEAD_CATALOGUE_URL = 'heads/heads.json';

/** The fields a query may filter, in the order errors list them. */
const QUERY_FIELDS = ['sex', 'age', 'ancestry'] as const;

/** Session field: sampled head name → its resolved heads and the participant's square row. */
export type HeadSamples = NonNullable<ResultsSession['headSamples']>;

/** Head names of `p` that sample the catalogue (a list or a query, not a .glb URL), in protocol order. */
export function sampledHeadNames(p: Protocol): string[] {
  return Object.entries(p.heads)
    .filter(([, v]) => typeof v !== 'string')
    .map(([k]) => k);
}

/**
 * Validates a head catalogue document (schemas/heads.schema.json) and its aliases.
 * @throws ProtocolError listing every problem, with `source` (e.g. its URL) as the document's name.
 */
export function parseHeadCatalogue(doc: unknown, source = HEAD_CATALOGUE_URL): Heads {
  if (!validateHeads(doc)) throw new ProtocolError(formatSchemaErrors(validateHeads.errors, doc), source);
  const ids = new Set(doc.heads.map((h) => h.id));
  const problems: string[] = [];
  if (ids.size !== doc.heads.length) problems.push('heads: an id is used twice');
  for (const [alias, id] of Object.entries(doc.aliases))
    if (!ids.has(id)) problems.push(`aliases.${alias}: "${id}" is not a head id of the catalogue`);
  if (problems.length) throw new ProtocolError(problems, source);
  return doc;
}

const joinList = (xs: Iterable<string>): string => [...xs].join(', ');

/**
 * Resolves every sampled head of `p` against `catalogue`: a list to its heads in the list's order
 * (aliases replaced by their ids), a query to the matching heads in id order. URLs are the catalogue's
 * `file` resolved against `catalogueUrl` (a path relative to the app stays relative).
 * @throws ProtocolError naming the head, the bad value and what the catalogue allows: an id that is
 *   not in the catalogue, a list that names a head twice, a query that matches no head.
 */
export function resolveHeadSamples(
  p: Protocol,
  catalogue: Heads,
  catalogueUrl: string = HEAD_CATALOGUE_URL,
): Record<string, SampledHead[]> {
  const byId = new Map(catalogue.heads.map((h) => [h.id, h]));
  const dir = catalogueUrl.slice(0, catalogueUrl.lastIndexOf('/') + 1);
  const sampled = (h: HeadsHead): SampledHead => ({
    id: h.id,
    sex: h.sex,
    age: h.age,
    ancestry: h.ancestry,
    url: /^[a-z][a-z0-9+.-]*:|^\//i.test(h.file) ? h.file : dir + h.file,
  });
  const problems: string[] = [];
  const out: Record<string, SampledHead[]> = {};
  for (const name of sampledHeadNames(p)) {
    const source = p.heads[name]!;
    if (Array.isArray(source)) {
      const ids = source as readonly string[];
      const heads: SampledHead[] = [];
      ids.forEach((ref, i) => {
        const h = byId.get(catalogue.aliases[ref] ?? ref);
        if (!h)
          problems.push(
            `heads.${name}[${i}]: "${ref}" is not a head of the catalogue (${catalogueUrl}); ids: ${joinList(byId.keys())}; aliases: ${joinList(Object.keys(catalogue.aliases)) || 'none'}`,
          );
        else if (heads.some((x) => x.id === h.id))
          problems.push(`heads.${name}[${i}]: "${ref}" names head ${h.id} a second time`);
        else heads.push(sampled(h));
      });
      out[name] = heads;
    } else {
      const q = source as HeadQuery;
      const match = catalogue.heads
        .filter((h) => QUERY_FIELDS.every((f) => q[f] === undefined || [q[f]].flat().includes(h[f] as never)))
        .sort((a, b) => (a.id < b.id ? -1 : a.id > b.id ? 1 : 0));
      if (!match.length) {
        const has = QUERY_FIELDS.map(
          (f) => `${f} ${joinList(new Set(catalogue.heads.map((h) => h[f])))}`,
        ).join('; ');
        problems.push(
          `heads.${name}: the query ${JSON.stringify(q)} matches none of the catalogue's ${catalogue.heads.length} heads (${catalogueUrl}); the catalogue has ${has}`,
        );
      }
      out[name] = match.map(sampled);
    }
  }
  if (problems.length) throw new ProtocolError(problems, 'protocol');
  return out;
}

/**
 * The session's head samples: each resolved sample with this participant's row of a balanced Latin
 * square over its heads, `seed mod rows` (rows: n heads, 2n for odd n; {@link balancedLatinSquare}).
 */
export function sampleRows(
  resolved: Readonly<Record<string, readonly SampledHead[]>>,
  seed: number,
): HeadSamples {
  const out: HeadSamples = {};
  for (const [name, heads] of Object.entries(resolved))
    out[name] = { heads: [...heads], squareRow: (seed >>> 0) % balancedLatinSquare(heads.length).length };
  return out;
}

/**
 * The catalogue head a condition shows: for a condition whose head samples the catalogue, the
 * conditions naming that head (in protocol order) take the columns of the participant's square row
 * in turn (the i-th such condition: column i mod n). Each participant thus sees different heads in
 * up to n conditions, and across the square's rows every condition shows every head equally often.
 * Undefined when the condition's head is a .glb URL.
 * @throws Error when the head samples the catalogue but `samples` lacks it.
 */
export function conditionHead(
  p: Protocol,
  samples: HeadSamples | undefined,
  conditionId: number,
): SampledHead | undefined {
  const c = p.conditions.find((x) => x.id === conditionId);
  if (!c || typeof p.heads[c.head] === 'string') return undefined;
  const sample = samples?.[c.head];
  if (!sample)
    throw new Error(`head "${c.head}" samples the catalogue but the session has no headSamples for it`);
  const n = sample.heads.length;
  const square = balancedLatinSquare(n);
  const column = p.conditions.filter((x) => x.head === c.head).findIndex((x) => x.id === conditionId);
  return sample.heads[square[sample.squareRow % square.length]![column % n]!];
}

/** The identity (id, sex, age, ancestry) of {@link conditionHead}, as recorded in a trial. */
export function conditionIdentity(
  p: Protocol,
  samples: HeadSamples | undefined,
  conditionId: number,
): HeadIdentity | undefined {
  const h = conditionHead(p, samples, conditionId);
  return h && { id: h.id, sex: h.sex, age: h.age, ancestry: h.ancestry };
}

/**
 * The .glb URL of a protocol head given as a URL.
 * @throws Error naming the head when it samples the catalogue (use {@link conditionHead} per session).
 */
export function headUrl(p: Protocol, name: string): string {
  const v = p.heads[name];
  if (typeof v === 'string') return v;
  throw new Error(
    v === undefined
      ? `head "${name}" is not one of the heads of protocol ${p.id}: ${Object.keys(p.heads).join(', ')}`
      : `head "${name}" of protocol ${p.id} samples the head catalogue (${JSON.stringify(v)}); which head a participant sees is decided per session (session.headSamples)`,
  );
}

/**
 * Condition id → URL of the .glb it shows: the protocol's URL, or for a sampled head the catalogue
 * head {@link conditionHead} picks. Only these files need loading for one participant.
 */
export function conditionHeadUrls(p: Protocol, samples: HeadSamples | undefined): Map<number, string> {
  return new Map(
    p.conditions.map((c) => [c.id, conditionHead(p, samples, c.id)?.url ?? headUrl(p, c.head)] as const),
  );
}
