/**
 * The saturation scenario's clients (bench/server.ts, tests/server/load.test.ts): every participant at
 * once, each sending its trials one after another — over node:http's client, or over the lean client
 * of src/server/raw-client.ts.
 */
import type { Agent } from 'node:http';
import { send } from '../../src/server/harness.js';
import { RawConnection } from '../../src/server/raw-client.js';
import type { TrialRecord } from '../../src/study/session.js';

/** A session on the server: its id and write token. */
export interface SessionKey {
  readonly sessionId: string;
  readonly token: string;
}

/**
 * The stress scenario's client (here and in tests/server/load.test.ts): every participant at once,
 * each PUTting its trials one after another over `agent`, then `finish` (e.g. completing the
 * session), which returns a failure's description or undefined.
 * @returns each PUT's latency (ms, from its start to the end of its answer) and every failure
 */
export async function backToBack(
  url: URL,
  agent: Agent,
  people: readonly { readonly trials: readonly TrialRecord[] }[],
  sessions: readonly SessionKey[],
  finish?: (s: SessionKey) => Promise<string | undefined>,
): Promise<{ latencies: number[]; failures: string[] }> {
  const latencies: number[] = [];
  const failures: string[] = [];
  await Promise.all(
    people.map(async (p, i) => {
      const s = sessions[i]!;
      for (const t of p.trials) {
        const start = performance.now();
        const path = `/api/sessions/${s.sessionId}/trials/${t.index}`;
        const status = await send(agent, url, 'PUT', path, s.token, t);
        latencies.push(performance.now() - start);
        if (status !== 201) failures.push(`${s.sessionId}/${t.index}: ${status}`);
      }
      const failed = await finish?.(s);
      if (failed !== undefined) failures.push(failed);
    }),
  );
  return { latencies, failures };
}

/** User + system CPU of a `process.cpuUsage()` difference, ms. */
export const cpuOf = (u: NodeJS.CpuUsage) => (u.user + u.system) / 1000;

/**
 * The saturation scenario over the lean client: each participant's prepared trial PUTs
 * ({@link rawRequest}) one after another on a connection of its own, every participant at once.
 * @returns each PUT's latency (ms) and every answer other than 201
 */
export async function backToBackRaw(
  url: URL,
  participants: readonly (readonly Buffer[])[],
): Promise<{ latencies: number[]; failures: string[] }> {
  const latencies: number[] = [];
  const failures: string[] = [];
  await Promise.all(
    participants.map(async (requests, i) => {
      const conn = await RawConnection.open(url);
      try {
        for (const [k, r] of requests.entries()) {
          const start = performance.now();
          const status = await conn.request(r);
          latencies.push(performance.now() - start);
          if (status !== 201) failures.push(`participant ${i} trial ${k}: ${status}`);
        }
      } finally {
        conn.close();
      }
    }),
  );
  return { latencies, failures };
}
