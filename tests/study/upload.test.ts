import { describe, expect, it } from 'vitest';
import { createRng } from '../../src/engine/index.js';
import { memoryStorage } from '../../src/study/storage.js';
import { backoffDelay, UploadError } from '../../src/study/upload.js';
import type { TrialRecord } from '../../src/study/session.js';
import { body, fakeServer, setup, trials } from './upload-fixtures.js';

describe('backoffDelay', () => {
  it('doubles from the base up to the cap, with equal jitter, and honours Retry-After', () => {
    const o = { baseMs: 1000, maxMs: 30_000 };
    expect([1, 2, 3, 4, 5, 6, 7].map((f) => backoffDelay(f, () => 0, o))).toEqual([
      500, 1000, 2000, 4000, 8000, 15000, 15000,
    ]);
    expect([1, 2, 3, 6].map((f) => backoffDelay(f, () => 0.999999, o))).toEqual([1000, 2000, 4000, 30000]);
    expect(backoffDelay(1, () => 0.5, { ...o, retryAfterMs: 10_000 })).toBe(10_000);
  });
});

describe('uploader', () => {
  it('sends the session, the trials in order and the completion; nothing is left pending', async () => {
    const { up, server, storage } = setup();
    const states: number[] = [];
    up.onStateChange((s) => states.push(s.pending));
    const handle = await up.startSession(body);
    expect(handle).toEqual({ sessionId: 's1', token: 't-s1' });
    for (const t of trials.slice(0, 3)) up.enqueueTrial(t.index, t);
    await up.complete('2026-01-01T01:00:00.000Z');
    expect(up.pending()).toBe(0);
    expect(up.state()).toMatchObject({ done: true, sessionId: 's1', rejected: [], failures: 0 });
    expect(server.log).toEqual([
      'POST /api/sessions',
      'PUT /api/sessions/s1/trials/0',
      'PUT /api/sessions/s1/trials/1',
      'PUT /api/sessions/s1/trials/2',
      'POST /api/sessions/s1/complete',
    ]);
    const s = server.sessions.get('s1')!;
    expect([...s.trials.keys()]).toEqual([0, 1, 2]);
    expect(JSON.parse(s.trials.get(1)!)).toEqual(trials[1]);
    expect(s.completedAt).toBe('2026-01-01T01:00:00.000Z');
    expect(states.at(-1)).toBe(0);
    expect(Math.max(...states)).toBeGreaterThan(0);
    expect(JSON.parse(storage.getItem('emoface:upload')!)).toMatchObject({
      trials: {},
      completed: true,
      start: null,
    });
  });

  it('keeps trials while offline and retries with exponential backoff and seeded jitter', async () => {
    const { up, server, clock } = setup();
    server.faults.push('offline', 'offline', 'offline', 'offline');
    void up.startSession(body);
    up.enqueueTrial(0, trials[0]);
    up.enqueueTrial(1, trials[1]);
    await clock.advance(0);
    expect(up.pending()).toBe(3);
    expect(up.state().lastError).toBe('network: Failed to fetch');
    const waits: number[] = [];
    for (let i = 0; i < 4; i++) {
      waits.push(clock.pending().at(-1)!);
      await clock.advance(clock.pending().at(-1)!);
    }
    // Retry delays of failures 1…4: base 1 s doubling, each in [½, 1] of its step (seed 42).
    expect(waits[0]).toBeGreaterThanOrEqual(500);
    expect(waits[0]).toBeLessThanOrEqual(1000);
    expect(waits[1]).toBeGreaterThanOrEqual(1000);
    expect(waits[1]).toBeLessThanOrEqual(2000);
    expect(waits[2]).toBeGreaterThanOrEqual(2000);
    expect(waits[2]).toBeLessThanOrEqual(4000);
    const rng = createRng(42);
    expect(waits.slice(0, 3)).toEqual(
      [1, 2, 3].map((f) => backoffDelay(f, rng, { baseMs: 1000, maxMs: 30_000 })),
    );
    expect(up.pending()).toBe(0);
    expect(server.sessions.get('s1')!.trials.size).toBe(2);
  });

  it('retries 5xx and 429, waiting at least Retry-After', async () => {
    const { up, server, clock } = setup();
    server.faults.push(503, { status: 429, retryAfter: 20 });
    const p = up.startSession(body);
    await clock.advance(0);
    expect(up.state().lastError).toBe('HTTP 503');
    await clock.advance(clock.pending()[0]!);
    expect(up.state().lastError).toBe('HTTP 429');
    expect(up.state().nextRetryAt).toBeGreaterThanOrEqual(clock.now() + 20_000);
    await clock.advance(19_999);
    expect(up.pending()).toBe(1);
    await clock.advance(1);
    await expect(p).resolves.toEqual({ sessionId: 's1', token: 't-s1' });
  });

  it('a lost acknowledgement of the creation reuses the same session (Idempotency-Key)', async () => {
    const { up, server, clock } = setup();
    server.faults.push('lost-ack');
    const p = up.startSession(body);
    await clock.advance(0);
    expect(server.sessions.size).toBe(1); // created, but the answer was lost
    await clock.advance(clock.pending()[0]!);
    await expect(p).resolves.toEqual({ sessionId: 's1', token: 't-s1' });
    expect(server.sessions.size).toBe(1);
  });

  it('a lost acknowledgement of a trial is resent and stored once', async () => {
    const { up, server, clock } = setup();
    await up.startSession(body);
    server.faults.push('lost-ack');
    up.enqueueTrial(0, trials[0]);
    await clock.advance(0);
    expect(up.pending()).toBe(1);
    await clock.advance(clock.pending()[0]!);
    expect(up.pending()).toBe(0);
    expect(server.log.filter((l) => l.includes('trials/0'))).toHaveLength(2);
    expect(server.sessions.get('s1')!.trials.size).toBe(1);
  });

  it('a request that hangs is aborted after requestTimeoutMs and retried', async () => {
    const { up, server, clock } = setup({ requestTimeoutMs: 5000 });
    server.faults.push('hang');
    const p = up.startSession(body);
    await clock.advance(4999);
    expect(up.state().sending).toBe(true);
    await clock.advance(1);
    expect(up.state().lastError).toMatch(/^network: /);
    await clock.advance(clock.pending()[0]!);
    await expect(p).resolves.toMatchObject({ sessionId: 's1' });
  });

  it('a reload (a new uploader on the same storage) resumes the same session and sends what was left', async () => {
    const storage = memoryStorage();
    const server = fakeServer();
    const first = setup({}, storage, server);
    await first.up.startSession(body);
    server.faults.push('offline', 'offline', 'offline');
    for (const t of trials.slice(0, 3)) first.up.enqueueTrial(t.index, t);
    await first.clock.advance(0);
    expect(first.up.pending()).toBe(3);
    first.up.dispose(); // the tab is closed
    server.faults.length = 0; // back online

    const second = setup({}, storage, server);
    expect(second.up.pending()).toBe(3);
    await second.clock.advance(0); // autoStart
    expect(second.up.pending()).toBe(0);
    await expect(second.up.startSession({ other: 'body' })).resolves.toEqual({
      sessionId: 's1',
      token: 't-s1',
    });
    expect(server.sessions.size).toBe(1);
    expect([...server.sessions.get('s1')!.trials.keys()]).toEqual([0, 1, 2]);
  });

  it('a reload before the creation was acknowledged resends it with the same key and body', async () => {
    const storage = memoryStorage();
    const server = fakeServer();
    server.faults.push('lost-ack');
    const first = setup({}, storage, server);
    void first.up.startSession(body);
    first.up.enqueueTrial(0, trials[0]);
    await first.clock.advance(0);
    first.up.dispose();
    const second = setup({}, storage, server);
    await expect(second.up.startSession({ ignored: true })).resolves.toEqual({
      sessionId: 's1',
      token: 't-s1',
    });
    await second.up.flush();
    expect(server.sessions.size).toBe(1);
    expect(server.sessions.get('s1')!.trials.size).toBe(1);
  });

  it('a refused trial is kept aside, the rest still goes through, and flush rejects naming it', async () => {
    const { up, server, clock } = setup();
    await up.startSession(body);
    server.faults.push({ status: 400, message: 'trial: /naturalness must be integer' });
    for (const t of trials.slice(0, 3)) up.enqueueTrial(t.index, t);
    const flushed = expect(up.flush()).rejects.toThrow(UploadError);
    await clock.advance(0);
    await flushed;
    await expect(up.flush()).rejects.toThrow(/trial 0: 400 trial: \/naturalness must be integer/);
    expect(up.state().rejected).toEqual([
      {
        what: 'trial',
        index: 0,
        status: 400,
        message: 'trial: /naturalness must be integer',
        body: trials[0],
      },
    ]);
    expect([...server.sessions.get('s1')!.trials.keys()]).toEqual([1, 2]);
    expect(up.pending()).toBe(0);
  });

  it('a refused creation rejects startSession and flush and is not retried', async () => {
    const { up, server, clock } = setup();
    server.faults.push({ status: 400, message: 'session: /protocol is required' });
    const p = up.startSession({});
    up.enqueueTrial(0, trials[0]);
    await expect(p).rejects.toThrow(/session: 400 session: \/protocol is required/);
    await expect(up.flush()).rejects.toThrow(UploadError);
    await clock.advance(120_000);
    expect(server.log).toEqual(['POST /api/sessions [400]']);
    expect(up.pending()).toBe(2); // still in storage, nothing lost
  });

  it('checks what it is given', async () => {
    const { up } = setup();
    expect(() => up.enqueueTrial(0, trials[0])).toThrow(/startSession first/);
    void up.startSession(body);
    up.enqueueTrial(0, trials[0]);
    up.enqueueTrial(0, JSON.parse(JSON.stringify(trials[0])) as TrialRecord);
    expect(() => up.enqueueTrial(0, { ...trials[0]!, naturalness: 99 })).toThrow(
      /already queued with a different body/,
    );
    expect(() => up.enqueueTrial(-1, trials[0])).toThrow(/not an integer/);
    expect(up.pending()).toBe(2);
  });

  it('throws when storage refuses the trial (e.g. quota), so the study can tell the participant', async () => {
    const storage = memoryStorage();
    const { up } = setup({}, storage);
    void up.startSession(body);
    storage.setItem = () => {
      throw new Error('QuotaExceededError');
    };
    expect(() => up.enqueueTrial(0, trials[0])).toThrow('QuotaExceededError');
  });

  it('retryNow skips the backoff wait', async () => {
    const { up, server, clock } = setup();
    server.faults.push('offline');
    const p = up.startSession(body);
    await clock.advance(0);
    expect(up.state().nextRetryAt).not.toBeNull();
    up.retryNow();
    await expect(p).resolves.toMatchObject({ sessionId: 's1' });
    expect(clock.now()).toBe(0);
  });
});
