/**
 * The statements of a PostgreSQL write batch (store-pg.ts): prepared statements on the batch's
 * connection, queued one after another, and the trials of a batch gathered into one statement.
 */
import type pg from 'pg';
import type { SessionRow, StoreTrialResult, WriteTx } from './store-backend.js';

/** A batch's transaction on one pooled connection. */
export interface PgTx extends WriteTx {
  readonly client: pg.PoolClient;
  /** A job without a savepoint met a database error: the transaction can only roll back. */
  aborted: boolean;
}

/**
 * One prepared statement on `client`. The statements of a batch's jobs, which run at once, queue
 * here one after another (node-postgres runs one query at a time per connection and will refuse to
 * queue them itself in pg 9).
 */
const q = (client: pg.PoolClient, name: string, text: string, values: unknown[]): Promise<pg.QueryResult> => {
  const prior = queued.get(client) ?? Promise.resolve();
  const r = prior.then(() => client.query({ name, text, values }));
  const tail = r.then(
    () => undefined,
    () => undefined,
  );
  queued.set(client, tail);
  void tail.then(() => {
    if (queued.get(client) === tail) queued.delete(client);
  });
  return r;
};
const queued = new WeakMap<pg.PoolClient, Promise<void>>();

/** A trial waiting in {@link tx} for the statement that stores a batch's trials together. */
interface GatheredTrial {
  readonly sessionId: string;
  readonly index: number;
  readonly body: string;
  readonly receivedAt: string;
  readonly mayInsert: boolean;
  readonly resolve: (r: StoreTrialResult) => void;
  readonly reject: (err: unknown) => void;
}

/**
 * Stores trials in one statement, each as {@link WriteTx.storeTrial} says: the sessions' rows locked
 * FOR SHARE (in id order, so that concurrent batches of other processes cannot deadlock on them; a
 * completion waits for this commit), the insert where the session and the quota allow it (a trial
 * already stored conflicts on the unique key and stays as it is; the key also decides between
 * concurrent transactions), and the stored body of each trial not inserted, from the statement's
 * snapshot: only those are looked up (a batch of new trials probes the key once per trial, in its
 * insert). No two of `trials` have the same session and index. One row per trial, in the order given.
 *
 * The bodies come as one text parameter, joined by U+001E ({@link BODY_SEPARATOR}) and split by
 * the database, so they travel as they are, not escaped element by element into a `text[]` literal.
 */
const STORE_TRIALS = `
WITH i AS (SELECT * FROM unnest($1::text[], $2::integer[], string_to_array($3::text, chr(30)), $4::text[], $5::boolean[])
             WITH ORDINALITY AS i(session_id, idx, body, received_at, may, n)),
     s AS (SELECT id, completed_at FROM sessions WHERE id IN (SELECT session_id FROM i) ORDER BY id FOR SHARE),
     ins AS (INSERT INTO trials (session_id, idx, body, received_at)
             SELECT i.session_id, i.idx, i.body, i.received_at FROM i JOIN s ON s.id = i.session_id
             WHERE s.completed_at IS NULL AND i.may
             ON CONFLICT DO NOTHING RETURNING session_id, idx),
     old AS (SELECT t.session_id, t.idx, t.body FROM i JOIN trials t ON t.session_id = i.session_id AND t.idx = i.idx
             WHERE NOT EXISTS (SELECT 1 FROM ins WHERE ins.session_id = i.session_id AND ins.idx = i.idx))
SELECT s.id IS NOT NULL AS found, s.completed_at, old.body AS stored, ins.idx IS NOT NULL AS inserted
FROM i LEFT JOIN s ON s.id = i.session_id
       LEFT JOIN old ON old.session_id = i.session_id AND old.idx = i.idx
       LEFT JOIN ins ON ins.session_id = i.session_id AND ins.idx = i.idx
ORDER BY i.n`;

/**
 * What joins the bodies in {@link STORE_TRIALS}' third parameter (chr(30) there): a control character,
 * which JSON text never holds unescaped, so no trial's JSON can contain it.
 */
export const BODY_SEPARATOR = '\u001e';

/** {@link STORE_TRIALS}' bodies parameter; refuses a body that is not JSON text (it holds the separator). */
export function joinBodies(bodies: readonly string[]): string {
  for (const b of bodies)
    if (b.includes(BODY_SEPARATOR))
      throw new Error(
        `a trial body holds U+001E unescaped, so it is not JSON text: ${JSON.stringify(b.slice(0, 80))}`,
      );
  return bodies.join(BODY_SEPARATOR);
}

async function storeTrials(
  client: pg.PoolClient,
  trials: readonly GatheredTrial[],
): Promise<StoreTrialResult[]> {
  const r = await q(client, 'store_trials', STORE_TRIALS, [
    trials.map((t) => t.sessionId),
    trials.map((t) => t.index),
    joinBodies(trials.map((t) => t.body)),
    trials.map((t) => t.receivedAt),
    trials.map((t) => t.mayInsert),
  ]);
  return (
    r.rows as { found: boolean; completed_at: string | null; stored: string | null; inserted: boolean }[]
  ).map((row) => ({
    found: row.found,
    completedAt: row.completed_at,
    stored: row.stored ?? undefined,
    inserted: row.inserted,
  }));
}

/**
 * The write statements of a batch on `client` (BEGIN already sent); `usedBytes` computes the quota's
 * base ({@link WriteTx.usedBytes}) at each check.
 */
export function tx(client: pg.PoolClient, usedBytes: () => number): PgTx {
  const one = async (name: string, text: string, values: unknown[]) =>
    (await q(client, name, text, values)).rows[0] as SessionRow | undefined;
  // storeTrial calls of this turn of the event loop, sent together by flush()
  let gathered: GatheredTrial[] = [];
  let keys = new Set<string>();
  let scheduled = false;
  const flush = () => {
    const these = gathered;
    gathered = [];
    keys = new Set();
    scheduled = false;
    if (these.length === 0) return;
    storeTrials(client, these).then(
      (rows) => these.forEach((t, k) => t.resolve(rows[k]!)),
      (err: unknown) => these.forEach((t) => t.reject(err)),
    );
  };
  return {
    client,
    get usedBytes() {
      return usedBytes();
    },
    reservedBytes: 0,
    aborted: false,
    session: (id, lock) =>
      one(
        `session_${lock}`,
        `SELECT * FROM sessions WHERE id = $1 FOR ${lock === 'share' ? 'SHARE' : 'UPDATE'}`,
        [id],
      ),
    sessionByKey: (h) => one('session_by_key', 'SELECT * FROM sessions WHERE idem_key_hash = $1', [h]),
    insertSession: async (r) =>
      (
        await q(
          client,
          'insert_session',
          `INSERT INTO sessions (id, idem_key_hash, create_body, doc, protocol_id, participant_id, planned_trials, created_at)
           VALUES ($1, $2, $3, $4, $5, $6, $7, $8) ON CONFLICT DO NOTHING`,
          [
            r.id,
            r.idem_key_hash,
            r.create_body,
            r.doc,
            r.protocol_id,
            r.participant_id,
            r.planned_trials,
            r.created_at,
          ],
        )
      ).rowCount === 1,
    trial: async (id, i) =>
      (await q(client, 'trial', 'SELECT body FROM trials WHERE session_id = $1 AND idx = $2', [id, i]))
        .rows[0]?.body as string | undefined,
    storeTrial: (sessionId, index, body, receivedAt, mayInsert) =>
      new Promise<StoreTrialResult>((resolve, reject) => {
        const key = `${sessionId}/${index}`;
        // The same index twice in one statement would look inserted twice: the second goes in the next.
        if (keys.has(key)) flush();
        gathered.push({ sessionId, index, body, receivedAt, mayInsert, resolve, reject });
        keys.add(key);
        if (!scheduled) {
          scheduled = true;
          // after this turn of the event loop: the batch's jobs have all reached their storeTrial
          setImmediate(flush);
        }
      }),
    complete: async (id, at) =>
      void (await q(
        client,
        'complete',
        'UPDATE sessions SET completed_at = $1 WHERE id = $2 AND completed_at IS NULL',
        [at, id],
      )),
    countTrials: async (id) =>
      (
        await q(client, 'count_trials', 'SELECT count(*)::integer AS n FROM trials WHERE session_id = $1', [
          id,
        ])
      ).rows[0].n as number,
    updateDoc: async (id, doc, participant) =>
      void (await q(client, 'update_doc', 'UPDATE sessions SET doc = $1, participant_id = $2 WHERE id = $3', [
        doc,
        participant,
        id,
      ])),
  };
}
