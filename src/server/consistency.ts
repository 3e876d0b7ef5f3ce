/**
 * Checks that go beyond the JSON Schemas: a session-create body must be consistent with the protocol
 * it carries, and every trial must be consistent with its session's stored protocol and orders. Each
 * check throws a 400 {@link HttpError} naming the field (JSON Pointer) and what is allowed, before
 * anything is stored.
 */
import type { SessionCreateBody, TrialRecord } from '../generated/schema-types.js';
import { parseProtocol, ProtocolError, type Protocol } from '../study/protocol.js';
import { planTrials, trialCondition, type TrialPlan } from '../study/session.js';
import {
  conditionIdentity,
  resolveHeadSamples,
  sampledHeadNames,
  type HeadQuery,
  type Heads,
} from '../study/head-sample.js';
import { balancedLatinSquare } from '../study/order.js';
import { canonicalJson } from '../study/canonical.js';
import { HttpError } from './http.js';

/** The part of a stored session the trial checks need (the create body without trials). */
export type SessionDoc = Omit<SessionCreateBody, 'trials'>;

function invalid(what: string, field: string, message: string): never {
  throw new HttpError(400, 'validation', `${what}: ${field} ${message}`, [{ field, message }]);
}

/** A key as a JSON Pointer segment (RFC 6901: ~ → ~0, / → ~1). */
const seg = (k: string): string => k.replace(/~/g, '~0').replace(/\//g, '~1');

const list = (xs: readonly (string | number)[], max = 12): string =>
  xs.length <= max
    ? xs.map((x) => JSON.stringify(x)).join(', ')
    : `${xs
        .slice(0, max)
        .map((x) => JSON.stringify(x))
        .join(', ')}, … (${xs.length} in all)`;

/**
 * Checks a schema-valid session-create body against its own protocol: the protocol's consistency
 * ({@link parseProtocol}: known heads, gains and expressions, unique ids), the label order a
 * permutation of the protocol's label ids, the trial order every condition × expression pair exactly
 * once, and the block order (when present) a permutation of the condition ids. With the server's head
 * `catalogue`, a protocol head that samples it must resolve there (every listed id or alias a head of
 * the catalogue, every query matching one; {@link resolveHeadSamples}) and the session's head samples
 * must be exactly those heads (id, sex, age, ancestry), in the catalogue's order.
 * @throws HttpError 400 naming the field.
 */
export function checkSessionCreate(body: SessionCreateBody, catalogue?: Heads): void {
  const what = 'session';
  try {
    parseProtocol(body.protocol, { source: 'protocol' });
  } catch (err) {
    protocolInvalid(what, err);
  }
  const p = body.protocol;
  const s = body.session;
  const labelIds = p.labels.map((l) => l.id);
  checkPermutation(what, '/session/labelOrder', s.labelOrder, labelIds, 'the protocol’s label ids');
  const pairs = new Set(p.conditions.flatMap((c) => p.expressions.map((e) => `${c.id}/${e}`)));
  if (s.trialOrder.length !== pairs.size)
    invalid(
      what,
      '/session/trialOrder',
      `has ${s.trialOrder.length} trials; the protocol plans ${pairs.size} (${p.conditions.length} conditions × ${p.expressions.length} expressions)`,
    );
  const seen = new Set<string>();
  s.trialOrder.forEach((t, i) => {
    const key = `${t.conditionId}/${t.expression}`;
    if (!pairs.has(key))
      invalid(
        what,
        `/session/trialOrder/${i}`,
        `(condition ${t.conditionId}, expression ${JSON.stringify(t.expression)}) is not in the protocol; conditions: ${list(p.conditions.map((c) => c.id))}; expressions: ${list(p.expressions)}`,
      );
    if (seen.has(key))
      invalid(
        what,
        `/session/trialOrder/${i}`,
        `(condition ${t.conditionId}, ${t.expression}) is planned twice`,
      );
    seen.add(key);
  });
  if (s.blockOrder !== undefined)
    checkPermutation(
      what,
      '/session/blockOrder',
      s.blockOrder,
      p.conditions.map((c) => c.id),
      'the protocol’s condition ids',
    );
  // The protocol's sampled heads must exist in the server's catalogue before the samples are compared.
  const resolved = catalogue ? resolveOnServer(body, catalogue) : null;
  checkHeadSamples(body);
  if (resolved) checkCatalogueSamples(body, resolved);
}

/** A {@link ProtocolError}'s first problem as a 400 on its /protocol field; other errors rethrown. */
function protocolInvalid(what: string, err: unknown): never {
  if (!(err instanceof ProtocolError)) throw err;
  const first = err.problems[0] ?? 'is invalid';
  const m = /^([A-Za-z0-9_.[\]-]+): (.*)$/.exec(first);
  const field = m ? '/protocol/' + m[1]!.replace(/\[(\d+)\]/g, '/$1').replace(/\./g, '/') : '/protocol';
  invalid(what, field, m ? m[2]! : first);
}

/** The protocol's sampled heads resolved against the server's catalogue; a 400 on the protocol's field when one does not resolve. */
function resolveOnServer(body: SessionCreateBody, catalogue: Heads): ReturnType<typeof resolveHeadSamples> {
  try {
    return resolveHeadSamples(body.protocol, catalogue, 'the server’s head catalogue');
  } catch (err) {
    protocolInvalid('session', err);
  }
}

/**
 * The session's head samples equal to the heads the server's catalogue resolves: the same heads, in
 * the same order, with the catalogue's sex, age and ancestry.
 */
function checkCatalogueSamples(
  body: SessionCreateBody,
  resolved: ReturnType<typeof resolveHeadSamples>,
): void {
  const what = 'session';
  const identity = (h: { id: string; sex: string; age: string; ancestry: string }) =>
    canonicalJson({ id: h.id, sex: h.sex, age: h.age, ancestry: h.ancestry });
  for (const [name, want] of Object.entries(resolved)) {
    const field = `/session/headSamples/${seg(name)}/heads`;
    const got = body.session.headSamples![name]!.heads;
    if (got.length !== want.length)
      invalid(
        what,
        field,
        `has ${got.length} heads; the server’s head catalogue resolves heads.${name} to ${want.length} (${list(want.map((h) => h.id))})`,
      );
    got.forEach((h, i) => {
      if (identity(h) !== identity(want[i]!))
        invalid(
          what,
          `${field}/${i}`,
          `is ${identity(h)}; the server’s head catalogue has ${identity(want[i]!)} there (heads.${name}, in the catalogue’s order)`,
        );
    });
  }
}

/**
 * The session's head samples against its protocol: one per head that samples the catalogue (none
 * otherwise); a list's heads as many as the list names, a query's each matching the query; no head
 * twice; the square row `seed mod rows`.
 */
function checkHeadSamples(body: SessionCreateBody): void {
  const what = 'session';
  const p = body.protocol;
  const samples = body.session.headSamples;
  const names = sampledHeadNames(p);
  if (!names.length) {
    if (samples !== undefined)
      invalid(what, '/session/headSamples', 'must be absent: no head of the protocol samples the catalogue');
    return;
  }
  if (samples === undefined)
    invalid(what, '/session/headSamples', `is required: protocol heads ${list(names)} sample the catalogue`);
  checkPermutation(what, '/session/headSamples', Object.keys(samples), names, 'the protocol’s sampled heads');
  for (const name of names) {
    const field = `/session/headSamples/${seg(name)}`;
    const { heads, squareRow } = samples[name]!;
    const source = p.heads[name]!;
    if (Array.isArray(source)) {
      if (heads.length !== source.length)
        invalid(
          what,
          `${field}/heads`,
          `has ${heads.length} heads; the protocol lists ${source.length} (${list(source)})`,
        );
    } else {
      const q = source as HeadQuery;
      heads.forEach((h, i) => {
        for (const f of ['sex', 'age', 'ancestry'] as const)
          if (q[f] !== undefined && ![q[f]].flat().includes(h[f] as never))
            invalid(
              what,
              `${field}/heads/${i}/${f}`,
              `is ${JSON.stringify(h[f])}; the query allows ${list([q[f]].flat())}`,
            );
      });
    }
    const ids = new Set<string>();
    heads.forEach((h, i) => {
      if (ids.has(h.id)) invalid(what, `${field}/heads/${i}/id`, `${JSON.stringify(h.id)} appears twice`);
      ids.add(h.id);
    });
    const rows = balancedLatinSquare(heads.length).length;
    const want = (body.session.seed >>> 0) % rows;
    if (squareRow !== want)
      invalid(what, `${field}/squareRow`, `must be ${want}: the seed ${body.session.seed} mod ${rows} rows`);
  }
}

function checkPermutation<T extends string | number>(
  what: string,
  field: string,
  got: readonly T[],
  want: readonly T[],
  name: string,
): void {
  const allowed = new Set(want);
  const seen = new Set<T>();
  got.forEach((x, i) => {
    if (!allowed.has(x))
      invalid(what, `${field}/${i}`, `${JSON.stringify(x)} is not one of ${name}: ${list(want)}`);
    if (seen.has(x)) invalid(what, `${field}/${i}`, `${JSON.stringify(x)} appears twice`);
    seen.add(x);
  });
  if (seen.size !== allowed.size)
    invalid(what, field, `must hold each of ${name} once; missing ${list(want.filter((x) => !seen.has(x)))}`);
}

/** Trials a session plans: practice first, then its trial order (valid indices are 0 … n−1). */
export function plannedTrials(doc: SessionDoc): number {
  return doc.protocol.practice.length + doc.session.trialOrder.length;
}

/** What {@link checkTrial} compares a session's trials with: derived from its document once. */
interface Expected {
  /** {@link plannedTrials}. */
  readonly planned: number;
  /** The session's plan, by trial index. */
  readonly plans: readonly TrialPlan[];
  /** The session's label order as a set. */
  readonly labels: ReadonlySet<string>;
  /** A condition's recorded fields and the identity the session's head samples give it (memoised). */
  condition(conditionId: number): {
    readonly condition: ReturnType<typeof trialCondition>;
    readonly identity: ReturnType<typeof conditionIdentity>;
    /** canonicalJson of the identity, or of null when the condition has none. */
    readonly identityJson: string;
  };
}

/**
 * Per stored session document (a document is never changed in place: an update stores a new one), so
 * that a session's trials are not each checked by planning its whole session again.
 */
const EXPECTED = new WeakMap<SessionDoc, Expected>();

function expected(doc: SessionDoc): Expected {
  let e = EXPECTED.get(doc);
  if (e !== undefined) return e;
  const protocol = doc.protocol as Protocol;
  const bare = { ...doc, trials: [] };
  const conditions = new Map<number, ReturnType<Expected['condition']>>();
  e = {
    planned: plannedTrials(doc),
    plans: planTrials(bare),
    labels: new Set(doc.session.labelOrder),
    condition: (id) => {
      let c = conditions.get(id);
      if (c === undefined) {
        const identity = conditionIdentity(protocol, doc.session.headSamples, id);
        c = { condition: trialCondition(bare, id), identity, identityJson: canonicalJson(identity ?? null) };
        conditions.set(id, c);
      }
      return c;
    },
  };
  EXPECTED.set(doc, e);
  return e;
}

/**
 * Checks a schema-valid trial against its session: the index within the plan; practice, condition
 * id and expression equal to the plan at that index; the recorded condition (head, distance, view,
 * intensity) the protocol's; the identity (catalogue head) the one the session's head samples
 * assign to the condition, absent when its head is a .glb URL; the ratings' keys exactly the session's label order (each once), each an
 * integer on the protocol's scale; naturalness on the naturalness scale; `nrShows` the number of
 * shows; `labelOrder` (when present) the session's.
 * @throws HttpError 400 naming the field.
 */
export function checkTrial(doc: SessionDoc, trial: TrialRecord): void {
  const what = 'trial';
  const e = expected(doc);
  if (trial.index >= e.planned)
    invalid(
      what,
      '/index',
      `${trial.index} is out of range: this session plans ${e.planned} trials (0 … ${e.planned - 1})`,
    );
  const plan = e.plans[trial.index]!;
  if (trial.practice !== plan.practice)
    invalid(
      what,
      '/practice',
      `must be ${plan.practice}: trial ${trial.index} is ${plan.practice ? '' : 'not '}a practice trial`,
    );
  if (trial.conditionId !== plan.conditionId)
    invalid(
      what,
      '/conditionId',
      `must be ${plan.conditionId}, the session's condition at index ${trial.index}`,
    );
  if (trial.expression !== plan.expression)
    invalid(
      what,
      '/expression',
      `must be ${JSON.stringify(plan.expression)}, the session's expression at index ${trial.index}`,
    );
  const { condition: c, identity, identityJson } = e.condition(plan.conditionId);
  for (const k of ['head', 'distance', 'view', 'intensity'] as const)
    if (trial.condition[k] !== c[k])
      invalid(
        what,
        `/condition/${k}`,
        `must be ${JSON.stringify(c[k])}, condition ${plan.conditionId}'s in the protocol`,
      );
  if (canonicalJson(trial.identity ?? null) !== identityJson)
    invalid(
      what,
      '/identity',
      identity
        ? `must be ${JSON.stringify(identity)}, the head this session shows in condition ${plan.conditionId} (session.headSamples.${c.head})`
        : `must be absent: condition ${plan.conditionId}'s head "${c.head}" does not sample the catalogue`,
    );
  const p = doc.protocol as Protocol;
  const labels = doc.session.labelOrder;
  const want = e.labels;
  const keys = Object.keys(trial.ratings);
  for (const k of keys)
    if (!want.has(k))
      invalid(what, `/ratings/${seg(k)}`, `is not a label of this session; labels: ${list(labels)}`);
  for (const l of labels) {
    if (!Object.hasOwn(trial.ratings, l))
      invalid(what, `/ratings/${seg(l)}`, 'is required (every label is rated once)');
    const v = trial.ratings[l]!;
    if (!Number.isInteger(v) || v < 1 || v > p.scale.points)
      invalid(what, `/ratings/${seg(l)}`, `is ${v}; the scale has points 1 … ${p.scale.points}`);
  }
  const nat = trial.naturalness;
  if (!Number.isInteger(nat) || nat < 1 || nat > p.naturalness.points)
    invalid(what, '/naturalness', `is ${nat}; the naturalness scale has points 1 … ${p.naturalness.points}`);
  if (trial.nrShows !== trial.shows.length)
    invalid(what, '/nrShows', `is ${trial.nrShows} but ${trial.shows.length} shows are recorded`);
  if (trial.labelOrder !== undefined) {
    if (trial.labelOrder.length !== labels.length || trial.labelOrder.some((l, i) => l !== labels[i]))
      invalid(what, '/labelOrder', `must equal the session's label order (${list(labels)})`);
  }
}

/** Session fields a client may fill in after the session started (the environment the trials run in). */
const UPDATABLE_SESSION = ['userAgent', 'viewport', 'devicePixelRatio', 'webglRenderer'] as const;

/**
 * Checks that `next` (a schema-valid session-create body) only fills in what a client learns after
 * consent: the participant's answers (same participant id) and the session's environment
 * (userAgent, viewport, devicePixelRatio, webglRenderer). Everything else — protocol, orders, seed,
 * ids, start time — must equal the stored document.
 * @throws HttpError 400 naming the first field that differs.
 */
export function checkSessionUpdate(stored: SessionDoc, next: SessionCreateBody): void {
  const what = 'session update';
  if (next.participant.id !== stored.participant.id)
    invalid(what, '/participant/id', `must stay ${JSON.stringify(stored.participant.id)}`);
  const fixed = (d: SessionDoc | SessionCreateBody) => {
    const session: Record<string, unknown> = { ...d.session };
    for (const k of UPDATABLE_SESSION) delete session[k];
    const rest: Record<string, unknown> = { ...d };
    delete rest.trials;
    delete rest.participant;
    return { ...rest, session };
  };
  const a = fixed(stored) as Record<string, unknown>;
  const b = fixed(next) as Record<string, unknown>;
  for (const k of new Set([...Object.keys(a), ...Object.keys(b)])) {
    if (k === 'session') {
      const sa = a.session as Record<string, unknown>;
      const sb = b.session as Record<string, unknown>;
      for (const f of new Set([...Object.keys(sa), ...Object.keys(sb)]))
        if (canonicalJson(sa[f]) !== canonicalJson(sb[f]))
          invalid(what, `/session/${seg(f)}`, 'cannot change after the session started');
    } else if (canonicalJson(a[k]) !== canonicalJson(b[k]))
      invalid(what, `/${seg(k)}`, 'cannot change after the session started');
  }
}
