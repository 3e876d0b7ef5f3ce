/**
 * §6 Server: trial-write (PUT) latency p50/p99 and throughput with 200 concurrent simulated participants
 * on loopback, against the real server as `npm start` runs it (a child process), each participant
 * writing its trials one after another — the scenario of tests/server/load.test.ts (both drive it with
 * src/server/harness.ts), timed here instead of asserted.
 */
import { Agent } from 'node:http';
import { cpuMs, createSession, participant, send, spawnServer, tempDir } from '../src/server/harness.js';
import type { Figure } from './lib/figures.js';
import type { BenchOptions } from './lib/context.js';
import { percentile } from './lib/stats.js';
import { benchServerExport } from './server-export.js';

export async function benchServer(o: BenchOptions): Promise<Figure[]> {
  return [...(await benchServerPuts()), ...(await benchServerExport(o))];
}

async function benchServerPuts(): Promise<Figure[]> {
  const participants = 200; // also in --quick: the figures stay comparable with the committed ones
  const tmp = tempDir('emoface-bench-server-');
  const child = await spawnServer(tmp.dir);
  try {
    const url = new URL(child.url);
    const agent = new Agent({ keepAlive: true, maxSockets: participants + 10 });
    const people = Array.from({ length: participants }, (_, i) => participant(`bench-${i}`));
    // Warm-up: one participant's session, not measured.
    const warm = participant('bench-warmup');
    const w = await createSession(child.url, warm.body);
    for (const t of warm.trials.slice(0, 10))
      await send(agent, url, 'PUT', `/api/sessions/${w.sessionId}/trials/${t.index}`, w.token, t);
    const sessions = await Promise.all(people.map((p) => createSession(child.url, p.body)));
    const latencies: number[] = [];
    let failures = 0;
    const cpu0 = cpuMs(child.proc.pid);
    const t0 = performance.now();
    await Promise.all(
      people.map(async (p, i) => {
        const { sessionId, token } = sessions[i]!;
        for (const t of p.trials) {
          const start = performance.now();
          const status = await send(
            agent,
            url,
            'PUT',
            `/api/sessions/${sessionId}/trials/${t.index}`,
            token,
            t,
          );
          latencies.push(performance.now() - start);
          if (status !== 201) failures++;
        }
      }),
    );
    const seconds = (performance.now() - t0) / 1000;
    const cpu = (cpuMs(child.proc.pid) - cpu0) / latencies.length;
    agent.destroy();
    if (failures) throw new Error(`${failures} of ${latencies.length} trial PUTs failed`);
    const n = latencies.length;
    const what = `${participants} concurrent participants × ${people[0]!.trials.length} trials = ${n} PUTs in ${seconds.toFixed(1)} s, keep-alive node:http client in the same machine`;
    return [
      {
        id: 'server.putP50',
        section: '6 server',
        label: `trial PUT latency p50, ${participants} concurrent`,
        value: percentile(latencies, 50),
        unit: 'ms',
        better: 'lower',
        detail: what,
        digits: 1,
      },
      {
        id: 'server.putP99',
        section: '6 server',
        label: `trial PUT latency p99, ${participants} concurrent`,
        value: percentile(latencies, 99),
        unit: 'ms',
        better: 'lower',
        detail: `max ${percentile(latencies, 100).toFixed(1)} ms`,
        digits: 1,
      },
      {
        id: 'server.throughput',
        section: '6 server',
        label: 'trial PUT throughput',
        value: n / seconds,
        unit: 'PUT/s',
        better: 'higher',
        detail: `server CPU ${cpu.toFixed(2)} ms per PUT (/proc, 10 ms ticks)`,
        digits: 0,
      },
    ];
  } finally {
    child.proc.kill('SIGKILL');
    await child.exited;
    tmp.cleanup();
  }
}
