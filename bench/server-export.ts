/**
 * §6 Server during an export: `/api/health` latency p50/p99 while an admin downloads the JSON export
 * of 10,000 sessions (1,000 with --quick), each with 5 trials, from the real server as `npm start`
 * runs it (a child process); plus the export's duration and the server's peak memory (VmHWM), which
 * stays bounded because the export streams with backpressure (src/server/stream.ts).
 * The database is filled in this process through the server's own store (the same checks), which
 * is much faster than 60,000 requests.
 */
import { Agent, get } from 'node:http';
import { readFileSync } from 'node:fs';
import { SqliteBackend } from '../src/server/store-sqlite.js';
import { ADMIN, participant, spawnServer, tempDir } from '../src/server/harness.js';
import { ResultsStore } from '../src/server/store.js';
import type { BenchOptions } from './lib/context.js';
import type { Figure } from './lib/figures.js';
import { percentile } from './lib/stats.js';

const TRIALS = 5;

/** Peak resident memory of a process in MiB (/proc VmHWM), NaN where unknown. */
function peakRssMb(pid: number | undefined): number {
  try {
    const m = /VmHWM:\s+(\d+) kB/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
    return m ? Number(m[1]) / 1024 : NaN;
  } catch {
    return NaN;
  }
}

/** One GET over `agent`; resolves with the status and the body's length once read. */
function fetchLen(
  agent: Agent,
  url: URL,
  path: string,
  token?: string,
): Promise<{ status: number; bytes: number }> {
  return new Promise((resolve, reject) => {
    const req = get(
      {
        agent,
        host: url.hostname,
        port: url.port,
        path,
        headers: token ? { authorization: `Bearer ${token}` } : {},
      },
      (res) => {
        let bytes = 0;
        res.on('data', (c: Buffer) => (bytes += c.length));
        res.on('end', () => resolve({ status: res.statusCode ?? 0, bytes }));
        res.on('error', reject);
      },
    );
    req.on('error', reject);
  });
}

export async function benchServerExport(o: BenchOptions): Promise<Figure[]> {
  const sessions = o.quick ? 1000 : 10_000;
  const tmp = tempDir('emoface-bench-export-');
  try {
    const store = new ResultsStore(new SqliteBackend(tmp.dir));
    const template = participant('bench-export');
    for (let start = 0; start < sessions; start += 500) {
      const batch = Array.from({ length: Math.min(500, sessions - start) }, (_, i) => {
        const body = {
          ...template.body,
          participant: { ...template.body.participant, id: `bench-export-${start + i}` },
        };
        return store.createSession(body);
      });
      const ids = await Promise.all(batch);
      await Promise.all(
        ids.flatMap(({ sessionId }) =>
          template.trials.slice(0, TRIALS).map((t) => store.putTrial(sessionId, t.index, t)),
        ),
      );
    }
    await store.close();
    const child = await spawnServer(tmp.dir);
    try {
      const url = new URL(child.url);
      const agent = new Agent({ keepAlive: true, maxSockets: 4 });
      const idle: number[] = [];
      for (let i = 0; i < 50; i++) {
        const t = performance.now();
        await fetchLen(agent, url, '/api/health');
        idle.push(performance.now() - t);
      }
      const t0 = performance.now();
      let exporting = true;
      const exp = fetchLen(agent, url, '/api/admin/export.json', ADMIN).finally(() => (exporting = false));
      const during: number[] = [];
      while (exporting) {
        const t = performance.now();
        const r = await fetchLen(agent, url, '/api/health');
        if (r.status !== 200) throw new Error(`/api/health answered ${r.status} during the export`);
        during.push(performance.now() - t);
        await new Promise((r2) => setTimeout(r2, 10));
      }
      const { status, bytes } = await exp;
      const seconds = (performance.now() - t0) / 1000;
      if (status !== 200) throw new Error(`export answered ${status}`);
      const rss = peakRssMb(child.proc.pid);
      agent.destroy();
      const what = `${sessions} sessions × ${TRIALS} trials, ${(bytes / 1048576).toFixed(0)} MiB of JSON in ${seconds.toFixed(1)} s; ${during.length} health requests during it, 10 ms apart`;
      return [
        {
          id: 'server.healthP99DuringExport',
          section: '6 server',
          label: `/api/health p99 during an export of ${sessions} sessions`,
          value: percentile(during, 99),
          unit: 'ms',
          goal: { op: '<=', value: 250 },
          detail: `${what}; p50 ${percentile(during, 50).toFixed(1)} ms, max ${percentile(during, 100).toFixed(1)} ms; idle p99 ${percentile(idle, 99).toFixed(1)} ms`,
          digits: 1,
        },
        {
          id: 'server.exportMiBps',
          section: '6 server',
          label: 'JSON export throughput',
          value: bytes / 1048576 / seconds,
          unit: 'MiB/s',
          better: 'higher',
          detail: what,
          digits: 1,
        },
        {
          id: 'server.exportPeakRss',
          section: '6 server',
          label: `server peak memory through an export of ${sessions} sessions`,
          value: rss,
          unit: 'MiB',
          goal: { op: '<=', value: 512 },
          detail: `VmHWM of the server process (start, ${sessions} sessions in the database, the whole export)`,
          digits: 0,
        },
      ];
    } finally {
      child.proc.kill('SIGKILL');
      await child.exited;
    }
  } finally {
    tmp.cleanup();
  }
}
