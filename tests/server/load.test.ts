import { afterAll, describe, expect, it } from 'vitest';
import { spawnServer, type ChildServer } from './child.js';
import { call, createSession, exportAll, participant, percentile, tempDir } from './helpers.js';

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
    child = await spawnServer(tmp.dir);
    const base = child.url;
    const people = Array.from({ length: PARTICIPANTS }, (_, i) => participant(`load-${i}`));
    const latencies: number[] = [];
    const failures: string[] = [];
    const t0 = performance.now();
    await Promise.all(
      people.map(async (p) => {
        const { sessionId, token } = await createSession(base, p.body);
        for (const t of p.trials) {
          const start = performance.now();
          const r = await call(base, 'PUT', `/api/sessions/${sessionId}/trials/${t.index}`, {
            token,
            body: t,
          });
          latencies.push(performance.now() - start);
          if (r.status !== 201) failures.push(`${sessionId}/${t.index}: ${r.status} ${r.text}`);
        }
        const done = await call(base, 'POST', `/api/sessions/${sessionId}/complete`, { token });
        if (done.status !== 200) failures.push(`${sessionId} complete: ${done.status}`);
      }),
    );
    const seconds = (performance.now() - t0) / 1000;
    const n = latencies.length;
    console.log(
      `load: ${PARTICIPANTS} participants × ${people[0]!.trials.length} trials = ${n} PUTs in ${seconds.toFixed(1)} s ` +
        `(${Math.round(n / seconds)}/s); latency p50 ${percentile(latencies, 50).toFixed(1)} ms, ` +
        `p99 ${percentile(latencies, 99).toFixed(1)} ms, max ${percentile(latencies, 100).toFixed(1)} ms`,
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
