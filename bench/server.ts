/**
 * §6 Server, on each store (SQLite in a temp data directory; PostgreSQL on a throwaway cluster,
 * src/server/pg-cluster.ts, when installed), against the real server as `npm start` runs it (a child
 * process), driven by src/server/harness.ts like tests/server/load.test.ts:
 *
 * - open loop: 1,000 participants, each sending its next trial every 5–10 s (uniform, seeded), the
 *   arrivals fixed in advance whatever the answers (no coordinated omission: latency counts from the
 *   scheduled send time), for `OPEN_LOOP_S` seconds — p50/p99 trial PUT latency (goal p99 ≤ 20 ms);
 * - saturation: 200 participants each writing its 61 trials back to back (a stress figure, far
 *   beyond any real study: its latencies are queueing, measured over node:http's client), then three
 *   more such runs over the lean client of src/server/raw-client.ts (≈ 0.03 ms of CPU per PUT against
 *   node:http's ≈ 0.15: the client shares the two cores with the server and the database, and
 *   should not be what is measured); the median lean run's PUT/s, and that as a ratio to the raw commit
 *   rate of the same database measured in the same run (goal ≥ 50 %): single-row durable INSERT
 *   transactions of a trial's size, autocommit, as fast as the database takes them (SQLite: its one
 *   writer; PostgreSQL: as many connections as a server process's pool).
 *
 * The machine may be shared (two cores): the 1-minute load average at start and end, and
 * the latency of /api/health meanwhile (the machine's floor), go in the figures' details.
 */
import { Agent } from 'node:http';
import { loadavg } from 'node:os';
import { createRng } from '../src/engine/index.js';
import {
  ADMIN,
  call,
  cpuMs,
  createSession,
  participant,
  send,
  spawnServer,
  tempDir,
} from '../src/server/harness.js';
import type { MetricsWindow } from '../src/server/metrics.js';
import { pgBinDir, startPgCluster, type PgCluster } from '../src/server/pg-cluster.js';
import { rawRequest } from '../src/server/raw-client.js';
import { PgBackend, PG_POOL_SIZE } from '../src/server/store-pg.js';
import { SqliteBackend } from '../src/server/store-sqlite.js';
import { ResultsStore } from '../src/server/store.js';
import type { Figure } from './lib/figures.js';
import type { BenchOptions } from './lib/context.js';
import { percentile } from './lib/stats.js';
import { benchServerExport } from './server-export.js';

/** Participants of the open-loop run, and the interval between a participant's trials (s). */
const OPEN_LOOP = { participants: 1000, minS: 5, maxS: 10 };
/** Concurrent participants of the saturation (stress) run. */
const STRESS = 200;
/** Saturation runs over the lean client (their median is the figure; one with --quick). */
const LEAN_RUNS = 3;

import { backToBack, backToBackRaw, cpuOf } from './lib/back-to-back.js';
import { rawCommitRate, type Store } from './lib/raw-commits.js';

/** The server's own view of a window (GET /api/admin/metrics; a read starts the next window). */
async function serverMetrics(base: string): Promise<MetricsWindow> {
  const r = await call(base, 'GET', '/api/admin/metrics', { token: ADMIN });
  if (r.status !== 200) throw new Error(`metrics: ${r.status} ${r.text}`);
  return r.json as unknown as MetricsWindow;
}

/**
 * The store without HTTP: the saturation scenario's trials (STRESS participants back to back) written
 * through a ResultsStore in this process, on a fresh database of the same kind, with the server's
 * quota setting (on, 1 GiB): what the write path alone sustains, trials/s.
 */
async function storeAlone(store: Store, cluster?: PgCluster): Promise<number> {
  const tmp = tempDir('emoface-bench-alone-');
  const quota = 1024 * 1048576;
  const backend =
    store === 'postgres'
      ? await PgBackend.open(await cluster!.createDatabase(), quota)
      : new SqliteBackend(tmp.dir);
  const rs = new ResultsStore(backend, undefined, quota);
  try {
    const people = Array.from({ length: STRESS }, (_, i) => participant(`alone-${i}`));
    const ids = await Promise.all(people.map((p) => rs.createSession(p.body)));
    let n = 0;
    const t0 = performance.now();
    await Promise.all(
      people.map(async (p, i) => {
        for (const t of p.trials) {
          await rs.putTrial(ids[i]!.sessionId, t.index, t);
          n++;
        }
      }),
    );
    return n / ((performance.now() - t0) / 1000);
  } finally {
    await rs.close();
    tmp.cleanup();
  }
}

/** The service-time spread of trial PUTs in a metrics window. */
const TRIAL_ROUTE = 'PUT /api/sessions/{id}/trials/{index}';

const load = () => loadavg()[0]!.toFixed(1);

export async function benchServer(o: BenchOptions): Promise<Figure[]> {
  const figures: Figure[] = [];
  figures.push(...(await benchStore('sqlite', o)));
  if (pgBinDir()) {
    const cluster = await startPgCluster();
    try {
      figures.push(...(await benchStore('postgres', o, cluster)));
    } finally {
      cluster.stop();
    }
  } else
    console.error(
      'bench server: PostgreSQL is not installed (apt-get install postgresql): its figures are not measured',
    );
  return [...figures, ...(await benchServerExport(o))];
}

/** A fresh store for one server: its data directory and environment. */
async function freshStore(
  store: Store,
  cluster?: PgCluster,
): Promise<{ dir: string; env: Record<string, string>; cleanup: () => void }> {
  const tmp = tempDir(`emoface-bench-${store}-`);
  const env = store === 'postgres' ? { EMOFACE_DATABASE_URL: await cluster!.createDatabase() } : {};
  return { dir: tmp.dir, env, cleanup: tmp.cleanup };
}

async function benchStore(store: Store, o: BenchOptions, cluster?: PgCluster): Promise<Figure[]> {
  const section = '6 server';
  const name = store === 'sqlite' ? 'SQLite' : 'PostgreSQL';
  const id = (k: string) => (store === 'sqlite' ? `server.${k}` : `server.pg.${k}`);
  const sample = participant('bench-sample');
  const trialBytes = Buffer.byteLength(JSON.stringify(sample.trials[10]));
  const out: Figure[] = [];

  // (a) open loop
  {
    const s = await freshStore(store, cluster);
    const child = await spawnServer(s.dir, s.env);
    const load0 = load();
    try {
      const url = new URL(child.url);
      // One kept-alive connection per participant, as a browser keeps one between trials.
      const agent = new Agent({ keepAlive: true, maxSockets: OPEN_LOOP.participants });
      const people = Array.from({ length: OPEN_LOOP.participants }, (_, i) => participant(`open-${i}`));
      const sessions: { sessionId: string; token: string }[] = [];
      for (let i = 0; i < people.length; i += 50)
        sessions.push(
          ...(await Promise.all(people.slice(i, i + 50).map((p) => createSession(child.url, p.body)))),
        );
      const seconds = o.quick ? 20 : 60;
      const rng = createRng(2010);
      const gap = () => (OPEN_LOOP.minS + (OPEN_LOOP.maxS - OPEN_LOOP.minS) * rng()) * 1000;
      // The whole schedule, fixed in advance: participant p's k-th trial at time t (ms from start).
      const arrivals: { t: number; p: number; k: number }[] = [];
      people.forEach((p, i) => {
        for (let t = rng() * gap(), k = 0; t < seconds * 1000 && k < p.trials.length; t += gap(), k++)
          arrivals.push({ t, p: i, k });
      });
      arrivals.sort((a, b) => a.t - b.t);
      const latencies: number[] = []; // from the request's start to its answer
      const fromDue: number[] = []; // from the scheduled time to the answer
      const lags: number[] = []; // how late the client started each request (its own CPU share)
      let failures = 0;
      let resent = 0;
      const pending: Promise<void>[] = [];
      // The machine's floor: /api/health (no database) every 100 ms meanwhile, on its own connection.
      const health: number[] = [];
      const probeAgent = new Agent({ keepAlive: true, maxSockets: 1 });
      let probing = true;
      const probe = (async () => {
        while (probing) {
          const h0 = performance.now();
          if ((await send(probeAgent, url, 'GET', '/api/health', '').catch(() => 0)) === 200)
            health.push(performance.now() - h0);
          await new Promise((r) => setTimeout(r, 100));
        }
      })();
      await serverMetrics(child.url); // the window starts now (not with the sessions' creation)
      const cpu0 = cpuMs(child.proc.pid);
      const t0 = performance.now();
      let next = 0;
      while (next < arrivals.length) {
        const now = performance.now() - t0;
        while (next < arrivals.length && arrivals[next]!.t <= now) {
          const a = arrivals[next++]!;
          const trial = people[a.p]!.trials[a.k]!;
          const { sessionId, token } = sessions[a.p]!;
          const due = t0 + a.t;
          const sent = performance.now();
          lags.push(sent - due);
          const put = () =>
            send(agent, url, 'PUT', `/api/sessions/${sessionId}/trials/${trial.index}`, token, trial);
          pending.push(
            // a kept-alive connection the server closed meanwhile: resend once, as a browser does
            put()
              .catch(() => (resent++, put()))
              .then(
                (status) => {
                  const end = performance.now();
                  latencies.push(end - sent);
                  fromDue.push(end - due);
                  if (status !== 201) failures++;
                },
                () => void failures++,
              ),
          );
        }
        const wait = next < arrivals.length ? arrivals[next]!.t - (performance.now() - t0) : 0;
        if (wait > 0) await new Promise((r) => setTimeout(r, Math.min(wait, 50)));
      }
      await Promise.all(pending);
      probing = false;
      await probe;
      const inside = await serverMetrics(child.url);
      const served = inside.routes[TRIAL_ROUTE];
      if (!served) throw new Error(`${store}: the server counted no ${TRIAL_ROUTE}`);
      probeAgent.destroy();
      const cpu = (cpuMs(child.proc.pid) - cpu0) / latencies.length;
      agent.destroy();
      if (failures) throw new Error(`${store}: ${failures} of ${latencies.length} open-loop PUTs failed`);
      const rate = latencies.length / seconds;
      const ms = (xs: number[], p: number) => percentile(xs, p).toFixed(1);
      const what =
        `${name}: ${OPEN_LOOP.participants} participants each sending a trial every ${OPEN_LOOP.minS}–${OPEN_LOOP.maxS} s ` +
        `(open loop: a seeded schedule fixed in advance, requests not waiting for answers), ${latencies.length} PUTs in ${seconds} s (${rate.toFixed(0)}/s; ${resent} resent once after a closed connection); ` +
        `latency from the request's start; from the scheduled time p50 ${ms(fromDue, 50)} / p99 ${ms(fromDue, 99)} ms (the client started requests late by p50 ${ms(lags, 50)} / p99 ${ms(lags, 99)} ms); ` +
        `the machine's floor, /api/health every 100 ms meanwhile: p50 ${ms(health, 50)} / p99 ${ms(health, 99)} ms; ` +
        `inside the server (GET /api/admin/metrics): trial PUT service time p50 ${served.p50Ms.toFixed(1)} / p99 ${served.p99Ms.toFixed(1)} / max ${served.maxMs.toFixed(1)} ms, event-loop delay p50 ${inside.eventLoopDelay.p50Ms.toFixed(1)} / p99 ${inside.eventLoopDelay.p99Ms.toFixed(1)} / max ${inside.eventLoopDelay.maxMs.toFixed(1)} ms, ${inside.gc.count} GCs (${inside.gc.totalMs.toFixed(0)} ms, longest ${inside.gc.maxMs.toFixed(1)} ms); ` +
        `server CPU ${cpu.toFixed(2)} ms per PUT; the client is this process, the server a child process; ` +
        `2 cores, 1-minute load average ${load0} → ${load()} during the run`;
      out.push(
        {
          id: id('openLoopP50'),
          section,
          label: `${name}: trial PUT latency p50, 1,000 participants at one trial per 5–10 s`,
          value: percentile(latencies, 50),
          unit: 'ms',
          better: 'lower',
          detail: what,
          digits: 1,
        },
        {
          id: id('openLoopP99'),
          section,
          label: `${name}: trial PUT latency p99, 1,000 participants at one trial per 5–10 s`,
          value: percentile(latencies, 99),
          unit: 'ms',
          goal: { op: '<=', value: 20 },
          detail: `max ${percentile(latencies, 100).toFixed(1)} ms; ${what}`,
          digits: 1,
        },
        {
          id: id('openLoopServerP99'),
          section,
          label: `${name}: the server's part of it: trial PUT service time p99, measured inside the server`,
          value: served.p99Ms,
          unit: 'ms',
          better: 'lower',
          detail: `from the request's headers to the last byte of the answer (body, validation, the group commit), GET /api/admin/metrics over the run; p50 ${served.p50Ms.toFixed(1)} ms, max ${served.maxMs.toFixed(1)} ms, ${served.count} PUTs`,
          digits: 1,
        },
        {
          id: id('openLoopLoopDelayP99'),
          section,
          label: `${name}: the server's event-loop delay p99 during it`,
          value: inside.eventLoopDelay.p99Ms,
          unit: 'ms',
          better: 'lower',
          detail: `perf_hooks.monitorEventLoopDelay in the server (10 ms timer): p50 ${inside.eventLoopDelay.p50Ms.toFixed(1)} ms, max ${inside.eventLoopDelay.maxMs.toFixed(1)} ms; GC ${inside.gc.count} pauses, ${inside.gc.totalMs.toFixed(0)} ms in all, longest ${inside.gc.maxMs.toFixed(1)} ms`,
          digits: 1,
        },
      );
    } finally {
      child.proc.kill('SIGKILL');
      await child.exited;
      s.cleanup();
    }
  }

  // (b) raw commit rate, then saturation (the stress run)
  const rawS = o.quick ? 2 : 5;
  const raw = await rawCommitRate(store, rawS, trialBytes, store === 'postgres' ? PG_POOL_SIZE : 1, cluster);
  const rawOne = store === 'postgres' ? await rawCommitRate(store, rawS, trialBytes, 1, cluster) : raw;
  const alone = await storeAlone(store, cluster);
  {
    const s = await freshStore(store, cluster);
    const child = await spawnServer(s.dir, s.env);
    const load0 = load();
    try {
      const url = new URL(child.url);
      const agent = new Agent({ keepAlive: true, maxSockets: STRESS + 10 });
      const people = Array.from({ length: STRESS }, (_, i) => participant(`bench-${i}`));
      const warm = participant('bench-warmup');
      const w = await createSession(child.url, warm.body);
      for (const t of warm.trials.slice(0, 10))
        await send(agent, url, 'PUT', `/api/sessions/${w.sessionId}/trials/${t.index}`, w.token, t);
      const sessions = await Promise.all(people.map((p) => createSession(child.url, p.body)));
      // the node:http client: its latencies are the STRESS figures
      const cpu0 = cpuMs(child.proc.pid);
      const me0 = process.cpuUsage();
      const t0 = performance.now();
      const { latencies, failures } = await backToBack(url, agent, people, sessions);
      const seconds = (performance.now() - t0) / 1000;
      const cpu = (cpuMs(child.proc.pid) - cpu0) / latencies.length;
      const clientCpu = cpuOf(process.cpuUsage(me0)) / latencies.length;
      agent.destroy();
      if (failures.length)
        throw new Error(
          `${store}: ${failures.length} of ${latencies.length} trial PUTs failed: ${failures[0]}`,
        );
      // the lean client (src/server/raw-client.ts), other participants of the same server, LEAN_RUNS
      // times: saturation is the median run
      const leanRuns: { rate: number; seconds: number; n: number; server: number; client: number }[] = [];
      for (let run = 0; run < (o.quick ? 1 : LEAN_RUNS); run++) {
        const lean = Array.from({ length: STRESS }, (_, i) => participant(`bench-lean-${run}-${i}`));
        const keys = await Promise.all(lean.map((p) => createSession(child.url, p.body)));
        const prepared = lean.map((p, i) =>
          p.trials.map((t) =>
            rawRequest(
              'PUT',
              url,
              `/api/sessions/${keys[i]!.sessionId}/trials/${t.index}`,
              keys[i]!.token,
              t,
            ),
          ),
        );
        const server0 = cpuMs(child.proc.pid);
        const client0 = process.cpuUsage();
        const start = performance.now();
        const r = await backToBackRaw(url, prepared);
        const secs = (performance.now() - start) / 1000;
        const k = r.latencies.length;
        if (r.failures.length)
          throw new Error(`${store}: ${r.failures.length} of ${k} lean-client PUTs failed: ${r.failures[0]}`);
        leanRuns.push({
          rate: k / secs,
          seconds: secs,
          n: k,
          server: (cpuMs(child.proc.pid) - server0) / k,
          client: cpuOf(process.cpuUsage(client0)) / k,
        });
      }
      const median = [...leanRuns].sort((x, y) => x.rate - y.rate)[Math.floor(leanRuns.length / 2)]!;
      const n = latencies.length;
      const nodeThroughput = n / seconds;
      const throughput = median.rate;
      const what = `${name}, STRESS (not a study's load): ${STRESS} concurrent participants × ${people[0]!.trials.length} trials back to back = ${n} PUTs in ${seconds.toFixed(1)} s, keep-alive node:http client in the same machine (client CPU ${clientCpu.toFixed(2)} ms per PUT, server ${cpu.toFixed(2)}; ${nodeThroughput.toFixed(0)} PUT/s); 2 cores, 1-minute load average ${load0} → ${load()} during the run`;
      const leanWhat = `the median of ${leanRuns.length} runs (${leanRuns.map((r) => r.rate.toFixed(0)).join(', ')} PUT/s), each ${STRESS} other participants × ${people[0]!.trials.length} trials back to back = ${median.n} PUTs (median run ${median.seconds.toFixed(1)} s) on the same server right after the STRESS run, over the lean client (src/server/raw-client.ts: one keep-alive socket per participant, requests prepared before the run, only the status and Content-Length read); client CPU ${median.client.toFixed(2)} ms per PUT, server ${median.server.toFixed(2)} ms (/proc, 10 ms ticks); with node:http as the client (the STRESS run) ${nodeThroughput.toFixed(0)} PUT/s, its client ${clientCpu.toFixed(2)} ms per PUT`;
      const rawWhat =
        store === 'postgres'
          ? `raw: ${raw.toFixed(0)} single-row durable INSERT commits/s over ${PG_POOL_SIZE} connections (${rawOne.toFixed(0)}/s over one), ${trialBytes} B rows, ${rawS} s, same cluster, same run`
          : `raw: ${raw.toFixed(0)} single-row durable INSERT commits/s (WAL, synchronous=FULL, one connection), ${trialBytes} B rows, ${rawS} s, same file system, same run`;
      out.push(
        {
          id: id('putP50'),
          section,
          label: `${name}: STRESS trial PUT latency p50, ${STRESS} back to back`,
          value: percentile(latencies, 50),
          unit: 'ms',
          better: 'lower',
          detail: what,
          digits: 1,
        },
        {
          id: id('putP99'),
          section,
          label: `${name}: STRESS trial PUT latency p99, ${STRESS} back to back`,
          value: percentile(latencies, 99),
          unit: 'ms',
          better: 'lower',
          detail: `max ${percentile(latencies, 100).toFixed(1)} ms`,
          digits: 1,
        },
        {
          id: id('throughput'),
          section,
          label: `${name}: saturation throughput (trial PUTs, ${STRESS} back to back, lean client)`,
          value: throughput,
          unit: 'PUT/s',
          better: 'higher',
          detail: `${leanWhat}; 2 cores, 1-minute load average ${load()} at the end`,
          digits: 0,
        },
        {
          id: id('storeAlone'),
          section,
          label: `${name}: the store alone (no HTTP), ${STRESS} participants back to back`,
          value: alone,
          unit: 'trial/s',
          better: 'higher',
          detail: `the same trials through ResultsStore.putTrial in the bench's process (no HTTP, no client), fresh database, quota on; ${((100 * alone) / raw).toFixed(0)} % of the raw commit rate: what the write path sustains when the HTTP server and its client do not share the cores with it`,
          digits: 0,
        },
        {
          id: id('rawCommits'),
          section,
          label: `${name}: raw commit rate of the same database`,
          value: raw,
          unit: 'commit/s',
          better: 'higher',
          detail: rawWhat,
          digits: 0,
        },
        {
          id: id('throughputRatio'),
          section,
          label: `${name}: saturation throughput ÷ raw commit rate`,
          value: (100 * throughput) / raw,
          unit: '%',
          goal: { op: '>=', value: 50 },
          detail: `${throughput.toFixed(0)} PUT/s (lean client) ÷ ${raw.toFixed(0)} commit/s: group commit puts many trials in one transaction, so this can pass 100 %; with node:http as the client ${nodeThroughput.toFixed(0)} PUT/s, ${((100 * nodeThroughput) / raw).toFixed(0)} %; ${rawWhat}`,
          digits: 0,
        },
      );
    } finally {
      child.proc.kill('SIGKILL');
      await child.exited;
      s.cleanup();
    }
  }
  return out;
}
