/**
 * The server as child processes, for the tests that start, kill -9 and restart it (crash.test.ts,
 * cluster.test.ts, production.test.ts): each file's children are killed after it, a kill -9 fires from
 * a timer of its own once enough trials are acknowledged, and what the store kept is read back keyed
 * by server session id and trial index. Starting one is src/server/harness.ts's spawnServer.
 */
import { afterAll, expect } from 'vitest';
import { ADMIN, call, spawnServer, type ChildServer, type SpawnOptions } from '../../src/server/harness.js';
import type { ResultsDocument, TrialRecord } from '../../src/study/session.js';
import { exportAll } from './helpers.js';

/**
 * Starts child servers for one test file; every one still running when the file ends is killed
 * (SIGKILL), so a failed test leaves no process behind. Call at the top level of the file.
 */
export function childServers(): (
  dataDir: string,
  env?: Record<string, string>,
  options?: SpawnOptions,
) => Promise<ChildServer> {
  const children: ChildServer[] = [];
  afterAll(() => {
    for (const c of children)
      if (c.proc.exitCode === null && c.proc.signalCode === null) c.proc.kill('SIGKILL');
  });
  return async (dataDir, env, options) => {
    const child = await spawnServer(dataDir, env, options);
    children.push(child);
    return child;
  };
}

/** A kill -9 armed by {@link killWhen}. */
export interface Killer {
  /** Whether the signal has been sent. */
  readonly killed: boolean;
  /** Disarms it (when the work ended first). */
  stop(): void;
}

/**
 * Sends SIGKILL to `child` from a timer of its own (every 3 ms) as soon as `count()` reaches `after`,
 * so the kill lands while clients have requests on the wire, not between two of them.
 */
export function killWhen(child: ChildServer, count: () => number, after: number): Killer {
  let killed = false;
  const timer = setInterval(() => {
    if (killed || count() < after) return;
    killed = true;
    clearInterval(timer);
    child.proc.kill('SIGKILL');
  }, 3);
  return {
    get killed() {
      return killed;
    },
    stop: () => clearInterval(timer),
  };
}

/** Waits until `child` is gone and checks that the {@link killWhen} kill is what ended it. */
export async function expectKilled(child: ChildServer, killer: Killer): Promise<void> {
  killer.stop();
  await child.exited;
  expect(killer.killed).toBe(true);
  expect(child.proc.signalCode).toBe('SIGKILL');
}

/** What the store kept, read through the admin API: the export's documents and their trials. */
export interface Stored {
  readonly docs: ResultsDocument[];
  /** Server session id of each document's client session id (`session.id`). */
  readonly serverIdOf: ReadonlyMap<string, string>;
  /** Every stored trial, keyed `${serverSessionId}/${index}`; `copies` counts each key's occurrences. */
  readonly trials: ReadonlyMap<string, TrialRecord>;
  readonly copies: ReadonlyMap<string, number>;
  /** Rows of the admin session list. */
  readonly sessions: readonly { sessionId: string; clientSessionId: string; trials: number }[];
}

/** Reads back {@link Stored} from the server at `base` (the JSON export and the admin session list). */
export async function readStored(base: string): Promise<Stored> {
  const list = await call(base, 'GET', '/api/admin/sessions?limit=1000', { token: ADMIN });
  if (list.status !== 200) throw new Error(`admin sessions: ${list.status} ${list.text}`);
  const sessions = list.json.sessions as Stored['sessions'];
  const serverIdOf = new Map(sessions.map((l) => [l.clientSessionId, l.sessionId]));
  const docs = (await exportAll(base)).results;
  const trials = new Map<string, TrialRecord>();
  const copies = new Map<string, number>();
  for (const doc of docs) {
    const sid = serverIdOf.get(doc.session.id);
    if (sid === undefined) throw new Error(`exported session ${doc.session.id} is not in the admin list`);
    for (const t of doc.trials) {
      const key = `${sid}/${t.index}`;
      trials.set(key, t);
      copies.set(key, (copies.get(key) ?? 0) + 1);
    }
  }
  return { docs, serverIdOf, trials, copies, sessions };
}
