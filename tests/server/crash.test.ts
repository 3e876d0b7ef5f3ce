import { afterAll, describe, expect, it } from 'vitest';
import { call, createSession, participant, tempDir } from '../../src/server/harness.js';
import type { TrialRecord } from '../../src/study/session.js';
import { childServers, expectKilled, killWhen, readStored } from './children.js';
import { exportAll, storeEnv } from './helpers.js';

const CLIENTS = 24;
const LANES = 3;
const KILL_AFTER_ACKS = 400;

const tmp = tempDir('emoface-crash-');
const spawnServer = childServers();
afterAll(() => tmp.cleanup());

describe('kill -9 of the server', () => {
  it('loses no acknowledged trial and stores nothing that was not sent; it restarts on the same data', async () => {
    const first = await spawnServer(tmp.dir, await storeEnv(tmp.dir));
    const sessions = await Promise.all(
      Array.from({ length: CLIENTS }, async (_, c) => {
        const p = participant(`crash-${c}`);
        return { ...(await createSession(first.url, p.body)), trials: p.trials };
      }),
    );
    const acked = new Map<string, TrialRecord>(); // "sessionId/index" → trial, 2xx received
    const sent = new Map<string, TrialRecord>(); // every request started
    // The kill comes from a timer of its own, while every client has a request on the wire.
    const killer = killWhen(first, () => acked.size, KILL_AFTER_ACKS);
    const lane = async (s: (typeof sessions)[number], trials: TrialRecord[]) => {
      for (const t of trials) {
        if (killer.killed) return;
        const key = `${s.sessionId}/${t.index}`;
        sent.set(key, t);
        try {
          const r = await call(first.url, 'PUT', `/api/sessions/${s.sessionId}/trials/${t.index}`, {
            token: s.token,
            body: t,
          });
          if (r.status === 201) acked.set(key, t);
          else throw new Error(`unexpected ${r.status} ${r.text}`);
        } catch (err) {
          if (killer.killed) return; // the connection died with the server: not acknowledged
          throw err;
        }
      }
    };
    // Each client writes over LANES connections at once, so the server has requests queued when it dies.
    await Promise.all(
      sessions.flatMap((s) =>
        Array.from({ length: LANES }, (_, l) =>
          lane(
            s,
            s.trials.filter((t) => t.index % LANES === l),
          ),
        ),
      ),
    );
    await expectKilled(first, killer);
    const inFlight = [...sent.keys()].filter((k) => !acked.has(k));
    console.log(`kill -9 after ${acked.size} acknowledged trials; ${inFlight.length} were in flight`);

    const second = await spawnServer(tmp.dir, await storeEnv(tmp.dir));
    const { docs, serverIdOf, trials: stored } = await readStored(second.url);
    const bySession = new Map(sessions.map((s) => [s.sessionId, s]));
    for (const doc of docs) expect(bySession.has(serverIdOf.get(doc.session.id)!)).toBe(true);
    expect(docs.length).toBe(CLIENTS);
    for (const [key, t] of acked) expect(stored.get(key), `acknowledged ${key} is missing`).toEqual(t);
    for (const [key, t] of stored) {
      expect(sent.has(key), `${key} was stored but never sent`).toBe(true);
      expect(t).toEqual(sent.get(key));
    }
    console.log(
      `after restart: ${stored.size} stored = ${acked.size} acknowledged + ${stored.size - acked.size} of the in-flight`,
    );

    // The clients resume: resending everything not acknowledged completes every session.
    await Promise.all(
      sessions.map(async (s) => {
        for (const t of s.trials) {
          if (acked.has(`${s.sessionId}/${t.index}`)) continue;
          const r = await call(second.url, 'PUT', `/api/sessions/${s.sessionId}/trials/${t.index}`, {
            token: s.token,
            body: t,
          });
          expect([200, 201]).toContain(r.status);
        }
      }),
    );
    const after = await exportAll(second.url);
    expect(after.results.reduce((n, d) => n + d.trials.length, 0)).toBe(CLIENTS * sessions[0]!.trials.length);
    second.proc.kill('SIGTERM');
    await second.exited;
    expect(second.proc.exitCode).toBe(0);
  }, 90_000);
});
