import { afterAll, describe, expect, it } from 'vitest';
import { createRng } from '../../src/engine/index.js';
import { memoryStorage } from '../../src/study/storage.js';
import { createUploader } from '../../src/study/upload.js';
import { participant } from '../../src/server/harness.js';
import { exportAll, startTest } from './helpers.js';

const cleanups: (() => Promise<void>)[] = [];
afterAll(async () => {
  for (const c of cleanups.reverse()) await c();
});

/** fetch that, seeded, fails a third of the requests: before sending (offline) or after (the answer is lost). */
function flakyFetch(seed: number, log: string[]): typeof fetch {
  const rng = createRng(seed);
  return async (input, init) => {
    const r = rng();
    if (r < 0.15) {
      log.push('offline');
      throw new TypeError('Failed to fetch');
    }
    const res = await fetch(input, init);
    if (r < 0.33) {
      log.push('lost-ack');
      throw new TypeError('network connection was lost');
    }
    return res;
  };
}

describe('the study uploader against the real server', () => {
  it('delivers a whole session through a flaky network and a server restart; the export is exact', async () => {
    const first = await startTest();
    const { dataDir, port } = first;
    cleanups.push(first.cleanup);
    const p = participant('uploader-e2e');
    const log: string[] = [];
    const storage = memoryStorage();
    const options = {
      baseUrl: first.url,
      storage,
      fetch: flakyFetch(7, log),
      random: createRng(3),
      baseDelayMs: 5,
      maxDelayMs: 50,
    };
    let up = createUploader(options);
    void up.startSession(p.body);
    for (const t of p.trials.slice(0, 30)) up.enqueueTrial(t.index, t);
    await up.flush();

    // The server goes down while trials keep coming; the page is reloaded meanwhile.
    await first.close();
    for (const t of p.trials.slice(30, 45)) up.enqueueTrial(t.index, t);
    await new Promise((r) => setTimeout(r, 100));
    expect(up.pending()).toBe(15);
    expect(up.state().lastError).toMatch(/network/);
    up.dispose();
    up = createUploader(options);
    expect(up.pending()).toBe(15);
    const again = await startTest({ port }, dataDir);
    cleanups.push(() => again.close());
    for (const t of p.trials.slice(45)) up.enqueueTrial(t.index, t);
    await up.complete(p.doc.session.completedAt!);
    expect(up.state()).toMatchObject({ pending: 0, done: true, rejected: [] });
    expect(log.filter((l) => l === 'lost-ack').length).toBeGreaterThan(3);
    expect(log.filter((l) => l === 'offline').length).toBeGreaterThan(3);

    const exp = await exportAll(again.url);
    expect(exp.results).toEqual([p.doc]);
  }, 60_000);
});
