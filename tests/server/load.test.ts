import { Agent } from 'node:http';
import { afterAll, describe, expect, it } from 'vitest';
import { percentile } from '../../bench/lib/stats.js';
import { backToBack } from '../../bench/lib/back-to-back.js';
import {
  cpuMs,
  createSession,
  participant,
  send,
  spawnServer,
  tempDir,
  type ChildServer,
} from '../../src/server/harness.js';
import { exportAll, storeEnv } from './helpers.js';

/** 200 simulated participants, each writing its 61 trials one after another, all at once, on loopback. */
const PARTICIPANTS = 200;

const tmp = tempDir('emoface-load-');
let child: ChildServer | undefined;
afterAll(() => {
  child?.proc.kill('SIGKILL');
  tmp.cleanup();
});

describe('load on loopback', () => {
  it(`${PARTICIPANTS} concurrent participants: every trial stored, latency reported`, async () => {
    child = await spawnServer(tmp.dir, await storeEnv(tmp.dir));
    const base = child.url;
    const url = new URL(base);
    const agent = new Agent({ keepAlive: true, maxSockets: PARTICIPANTS + 10 });
    const people = Array.from({ length: PARTICIPANTS }, (_, i) => participant(`load-${i}`));
    const sessions = await Promise.all(people.map((p) => createSession(base, p.body)));
    const t0 = performance.now();
    const cpu0 = cpuMs(child.proc.pid);
    const { latencies, failures } = await backToBack(url, agent, people, sessions, async (s) => {
      const done = await send(agent, url, 'POST', `/api/sessions/${s.sessionId}/complete`, s.token);
      return done === 200 ? undefined : `${s.sessionId} complete: ${done}`;
    });
    const seconds = (performance.now() - t0) / 1000;
    agent.destroy();
    const serverCpu = cpuMs(child.proc.pid) - cpu0;
    const n = latencies.length;
    console.log(
      `load: ${PARTICIPANTS} participants × ${people[0]!.trials.length} trials = ${n} PUTs in ${seconds.toFixed(1)} s ` +
        `(${Math.round(n / seconds)}/s); latency p50 ${percentile(latencies, 50).toFixed(1)} ms, ` +
        `p99 ${percentile(latencies, 99).toFixed(1)} ms, max ${percentile(latencies, 100).toFixed(1)} ms; server CPU ${(serverCpu / n).toFixed(2)} ms per request`,
    );
    expect(failures).toEqual([]);

    const exp = await exportAll(base);
    expect(exp.results.length).toBe(PARTICIPANTS);
    const byParticipant = new Map(people.map((p) => [p.body.participant.id, p]));
    let stored = 0;
    for (const doc of exp.results) {
      const p = byParticipant.get(doc.participant.id)!;
      expect(doc.trials).toEqual(p.trials);
      expect(doc.session.completedAt).not.toBeNull();
      stored += doc.trials.length;
    }
    expect(stored).toBe(n); // zero loss
  }, 120_000);
});
