/**
 * The benchmark's lean load client (src/server/raw-client.ts) against the real server: statuses as
 * the server answers them, one keep-alive connection for many requests, and clear failures.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { createSession, participant } from '../../src/server/harness.js';
import { RawConnection, rawRequest } from '../../src/server/raw-client.js';
import { exportAll, startTest } from './helpers.js';

let server: Awaited<ReturnType<typeof startTest>>;
beforeAll(async () => {
  server = await startTest();
});
afterAll(() => server.cleanup());

describe('RawConnection', { timeout: 30_000 }, () => {
  it('sends prepared PUTs one after another on one connection and reads each status', async () => {
    const url = new URL(server.url);
    const p = participant('raw-1');
    const s = await createSession(server.url, p.body);
    const conn = await RawConnection.open(url);
    try {
      const path = (i: number) => `/api/sessions/${s.sessionId}/trials/${i}`;
      const first = p.trials.slice(0, 5);
      const statuses: number[] = [];
      for (const t of first)
        statuses.push(await conn.request(rawRequest('PUT', url, path(t.index), s.token, t)));
      expect(statuses).toEqual([201, 201, 201, 201, 201]);
      // the same trial again: stored already (200); a wrong token: 403 with its JSON body read past
      const again = await conn.request(rawRequest('PUT', url, path(first[0]!.index), s.token, first[0]));
      expect(again).toBe(200);
      const t5 = p.trials[5]!;
      expect(await conn.request(rawRequest('PUT', url, path(t5.index), 'x'.repeat(43), t5))).toBe(403);
      expect(await conn.request(rawRequest('PUT', url, path(t5.index), s.token, t5))).toBe(201);
    } finally {
      conn.close();
    }
    const stored = (await exportAll(server.url)).results.find((d) => d.trials.length > 0)!;
    expect(stored.trials.map((t) => t.index)).toEqual(p.trials.slice(0, 6).map((t) => t.index));
  });

  it('refuses a second request before the first is answered, and fails when the connection closes', async () => {
    const url = new URL(server.url);
    const conn = await RawConnection.open(url);
    const health = rawRequest('GET', url, '/api/health', 'none');
    const first = conn.request(health);
    await expect(conn.request(health)).rejects.toThrow(/one request at a time/);
    expect(await first).toBe(200);
    conn.close();
    await expect(conn.request(health)).rejects.toThrow(/closed/);
  });
});
