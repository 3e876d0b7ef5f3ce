/**
 * A stateless app tier (PostgreSQL only, vitest.config.ts): two `npm start` processes on one
 * database, each with a data directory of its own, behind a round-robin proxy. Tokens issued by one
 * process are verified by the other (the secret is the database's), resends are idempotent across
 * processes (the database's unique keys), and kill -9 of one process mid-write loses no acknowledged
 * trial and stores none twice.
 */
import { createServer, request, type Server } from 'node:http';
import { Agent } from 'node:http';
import { afterAll, describe, expect, it } from 'vitest';
import { ADMIN, call, participant, tempDir } from '../../src/server/harness.js';
import type { TrialRecord } from '../../src/study/session.js';
import { childServers, expectKilled, killWhen, readStored } from './children.js';
import { freshDatabase } from './helpers.js';

const CLIENTS = 24;
const KILL_AFTER_ACKS = 300;

const dirs = [tempDir('emoface-cluster-a-'), tempDir('emoface-cluster-b-')];
const spawnServer = childServers();
let proxy: Server | undefined;
afterAll(async () => {
  await new Promise((r) => (proxy ? proxy.close(r) : r(undefined)));
  for (const d of dirs) d.cleanup();
});

/**
 * A round-robin reverse proxy over `upstreams`: each request to the next live one; a request whose
 * upstream fails is answered 502 and that upstream is taken out of the rotation (a health check's job).
 */
function roundRobin(upstreams: URL[]): Promise<{ server: Server; url: string; routed: number[] }> {
  const agent = new Agent({ keepAlive: true, maxSockets: 64 });
  const routed = upstreams.map(() => 0);
  const dead = new Set<number>();
  let next = 0;
  const server = createServer((req, res) => {
    let i = next++ % upstreams.length;
    if (dead.has(i)) i = upstreams.findIndex((_, k) => !dead.has(k));
    routed[i]!++;
    const up = upstreams[i]!;
    const fwd = request(
      { agent, host: up.hostname, port: up.port, method: req.method, path: req.url, headers: req.headers },
      (r) => {
        res.writeHead(r.statusCode ?? 502, r.headers);
        r.pipe(res);
      },
    );
    fwd.on('error', () => {
      dead.add(i);
      if (!res.headersSent) res.writeHead(502, { 'content-type': 'application/json' });
      res.end('{"error":"bad_gateway"}');
    });
    req.pipe(fwd);
  });
  return new Promise((resolve) =>
    server.listen(0, '127.0.0.1', () =>
      resolve({ server, url: `http://127.0.0.1:${(server.address() as { port: number }).port}`, routed }),
    ),
  );
}

/** Sends until a 2xx, as the study's uploader does (5xx and lost connections are retried). */
async function until2xx(send: () => Promise<{ status: number; text: string }>): Promise<number> {
  for (let attempt = 0; ; attempt++) {
    try {
      const r = await send();
      if (r.status < 300) return r.status;
      if (r.status < 500 || attempt > 200) throw new Error(`refused: ${r.status} ${r.text}`);
    } catch (err) {
      if (attempt > 200 || /refused/.test((err as Error).message)) throw err;
    }
    await new Promise((r) => setTimeout(r, 20));
  }
}

describe('two app processes on one PostgreSQL behind a round-robin proxy', () => {
  it('behave as one server; kill -9 of one mid-write loses no acknowledged trial and stores none twice', async () => {
    const env = { EMOFACE_DATABASE_URL: await freshDatabase() };
    // Both start at once: the schema is migrated once, under the database's advisory lock.
    const [a, b] = await Promise.all(dirs.map((d) => spawnServer(d.dir, env)));
    const rr = await roundRobin([new URL(a!.url), new URL(b!.url)]);
    proxy = rr.server;
    const base = rr.url;

    // A session created through one process is written through the other: one secret, one database.
    const sessions = await Promise.all(
      Array.from({ length: CLIENTS }, async (_, c) => {
        const p = participant(`cluster-${c}`);
        const key = `cluster-key-${c}-0123456789`;
        const headers = { 'idempotency-key': key };
        const first = await call(base, 'POST', '/api/sessions', { body: p.body, headers });
        expect(first.status).toBe(201);
        const replay = await call(base, 'POST', '/api/sessions', { body: p.body, headers });
        expect(replay.status).toBe(200); // the other process: the database's unique key
        expect(replay.json.sessionId).toBe(first.json.sessionId);
        return { ...(first.json as { sessionId: string; token: string }), trials: p.trials };
      }),
    );

    const acked = new Map<string, number>(); // "sessionId/index" → acknowledgements received
    const killer = killWhen(a!, () => acked.size, KILL_AFTER_ACKS);
    let resentStored = 0;
    await Promise.all(
      sessions.map(async (s) => {
        for (const t of s.trials as TrialRecord[]) {
          const key = `${s.sessionId}/${t.index}`;
          const status = await until2xx(() =>
            call(base, 'PUT', `/api/sessions/${s.sessionId}/trials/${t.index}`, { token: s.token, body: t }),
          );
          if (status === 200) resentStored++; // committed by a process whose answer was lost
          acked.set(key, (acked.get(key) ?? 0) + 1);
        }
        await until2xx(() => call(base, 'POST', `/api/sessions/${s.sessionId}/complete`, { token: s.token }));
      }),
    );
    await expectKilled(a!, killer);
    expect(rr.routed[0]).toBeGreaterThan(KILL_AFTER_ACKS / 4); // both processes served writes
    console.log(
      `cluster: ${acked.size} trials acknowledged, ${resentStored} resends found their trial already stored; routed ${rr.routed.join(' / ')}`,
    );

    const exp = await until2xx(async () => call(b!.url, 'GET', '/api/admin/export.json', { token: ADMIN }));
    expect(exp).toBe(200);
    const { docs, serverIdOf, copies, sessions: list } = await readStored(b!.url);
    expect(docs.length).toBe(CLIENTS);
    for (const doc of docs) {
      const sid = serverIdOf.get(doc.session.id)!;
      expect(doc.session.completedAt).not.toBeNull();
      const s = sessions.find((x) => x.sessionId === sid)!;
      expect(doc.trials).toEqual(s.trials); // every trial, in order, each once, exactly as sent
    }
    for (const key of acked.keys()) expect(copies.get(key), key).toBe(1);
    expect(copies.size).toBe(acked.size);
    expect(list.every((l) => l.trials === sessions[0]!.trials.length)).toBe(true);
  }, 180_000);
});
