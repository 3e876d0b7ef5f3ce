/**
 * createServerBridge / protocolTimeline({ server }) against the real results server (in process):
 * jsPsych rows become the study runner's trial records on the server, a subset of the plan in any
 * order is fine, and a row that does not match the plan is refused with an error naming it.
 */
import { afterAll, beforeAll, describe, expect, it, vi } from 'vitest';

// jsPsych's module sets window.jsPsych when it loads (a migration guard); node has no window.
vi.hoisted(() => {
  (globalThis as { window?: unknown }).window ??= globalThis;
});

import { createServerBridge, protocolTimeline, type EmofaceTrialRow } from '../../src/jspsych/index.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import { memoryStorage } from '../../src/study/storage.js';
import { exportAll, startTest } from '../server/helpers.js';

let server: Awaited<ReturnType<typeof startTest>>;
beforeAll(async () => {
  server = await startTest();
});
afterAll(async () => {
  await server?.cleanup();
});

/** The row an emoface-trial of the timeline writes, with given ratings. */
function rowOf(t: Record<string, unknown>, k: number): EmofaceTrialRow & { label_order: string[] } {
  const order = t.label_order as string[];
  return {
    emoface_index: (t.data as { emoface_index: number }).emoface_index,
    ratings: Object.fromEntries(order.map((id, i) => [id, ((i + k) % 5) + 1])),
    naturalness: (k % 5) + 1,
    shows: [
      {
        startedAt: '2026-01-01T00:00:01.000Z',
        trigger: 'auto',
        onsetMs: 400,
        holdMs: 300,
        decayMs: 300,
        totalMs: 1000,
        frames: 60,
        droppedFrames: 0,
        refreshHz: 60,
        timingOk: true,
        interrupted: false,
      },
    ],
    response_time_ms: 2000 + k,
    expression: t.expression as string,
    condition_id: t.condition_id as number,
    practice: t.practice as boolean,
    label_order: order,
  };
}

describe('emoface/jspsych → the results server', () => {
  it('uploads each row as the runner trial record, exactly once, in any order', async () => {
    const tl = protocolTimeline({
      participantId: 'unit-bridge',
      trials: 3,
      server: { url: server.url, storage: memoryStorage() },
    });
    const bridge = tl.server!;
    bridge.start();
    const rows = tl.trials.map((t, k) => rowOf(t, k));
    for (const r of [rows[2]!, rows[0]!, rows[3]!, rows[1]!]) bridge.record(r);
    expect(() => bridge.record(rows[1]!)).toThrow('emoface server: trial 1 is already recorded');
    await bridge.complete();
    const exp = await exportAll(server.url);
    const doc = exp.results.find((d) => d.participant.id === 'unit-bridge')!;
    expect(doc.session.labelOrder).toEqual(tl.labelOrder);
    expect(doc.session.completedAt).not.toBeNull();
    expect(doc.trials.map((t) => t.index)).toEqual([0, 1, 2, 3]);
    for (const r of rows) {
      const t = doc.trials[r.emoface_index]!;
      expect(t).toMatchObject({
        index: r.emoface_index,
        practice: r.practice,
        conditionId: r.condition_id,
        expression: r.expression,
        ratings: r.ratings,
        naturalness: r.naturalness,
        nrShows: 1,
        shows: r.shows,
        responseTimeMs: r.response_time_ms,
        labelOrder: r.label_order,
      });
    }
  });

  it('refuses a row that is not the planned trial at its index, naming it', () => {
    const bridge = createServerBridge({
      url: server.url,
      storage: memoryStorage(),
      protocol: DEFAULT_PROTOCOL,
      participantId: 'unit-bridge-bad',
    });
    const tl = protocolTimeline({ participantId: 'unit-bridge-bad', trials: 1 });
    const row = rowOf(tl.trials[1]!, 0);
    expect(() => bridge.record({ ...row, expression: row.expression === 'joy' ? 'sad' : 'joy' })).toThrow(
      /^emoface server: trial 1 is \d+\/\w+; the plan has \d+\/\w+$/,
    );
    expect(() => bridge.record({ ...row, emoface_index: 99 })).toThrow(
      "emoface server: emoface_index is 99; allowed: 0…60 (the protocol's planned trials)",
    );
  });

  it('a second run in the same browser after completion goes on, and complete() says what was not sent', async () => {
    const storage = memoryStorage();
    const run = () =>
      protocolTimeline({
        participantId: 'unit-bridge-rerun',
        trials: 0,
        server: { url: server.url, storage },
      });
    const first = run();
    first.server!.record(rowOf(first.trials[0]!, 0));
    await first.server!.complete();
    const second = run();
    expect(() => second.server!.record(rowOf(second.trials[0]!, 1))).not.toThrow();
    await expect(second.server!.complete()).rejects.toThrow(
      'emoface server: 1 request(s) could not be queued: trial 0: enqueueTrial: the session is already completed (trial 0)',
    );
    const exp = await exportAll(server.url);
    const docs = exp.results.filter((d) => d.participant.id === 'unit-bridge-rerun');
    expect(docs).toHaveLength(1);
    expect(docs[0]!.trials[0]!.naturalness).toBe(1); // the first run's, untouched
  });
});
