import { describe, expect, it } from 'vitest';
import { createRng } from '../../src/engine/index.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import { createResults } from '../../src/study/session.js';
import { memoryStorage } from '../../src/study/storage.js';
import { createResultsSink } from '../../src/study/upload.js';
import { doc, fakeClock, fakeServer, settle, trials } from './upload-fixtures.js';

describe('createResultsSink (the study runner’s ResultsSink)', () => {
  it('queues per participant, never blocks on the network, and completes', async () => {
    const server = fakeServer();
    const storage = memoryStorage();
    const clock = fakeClock();
    const sink = createResultsSink({
      baseUrl: 'https://results.example',
      storage,
      fetch: server.fetch,
      now: clock.now,
      random: createRng(1),
      setTimeout: clock.setTimeout,
      clearTimeout: clock.clearTimeout,
    });
    let d = createResults({
      protocol: DEFAULT_PROTOCOL,
      participant: { id: 'sink-1' },
      sessionId: 'c-1',
      startedAt: '2026-01-01T00:00:00.000Z',
    });
    server.faults.push('offline');
    sink.startSession(d);
    for (const t of trials.slice(0, 2)) {
      d = { ...d, trials: [...d.trials, t] };
      sink.enqueueTrial(d, t);
    }
    expect(storage.getItem('emoface:upload:broekens2010:sink-1')).not.toBeNull();
    await clock.advance(60_000);
    d = { ...d, session: { ...d.session, completedAt: '2026-01-01T00:10:00.000Z' } };
    await sink.complete(d);
    await sink.flush();
    const s = server.sessions.get('s1')!;
    expect(JSON.parse(s.body)).toMatchObject({
      participant: { id: 'sink-1' },
      trials: [],
      session: { completedAt: null },
    });
    expect(s.trials.size).toBe(2);
    expect(s.completedAt).toBe('2026-01-01T00:10:00.000Z');
  });

  it('starts the session on the server at once (consent) and sends its update before the trials', async () => {
    const server = fakeServer();
    const clock = fakeClock();
    const sink = createResultsSink({
      baseUrl: 'https://results.example',
      storage: memoryStorage(),
      fetch: server.fetch,
      now: clock.now,
      random: createRng(2),
      setTimeout: clock.setTimeout,
      clearTimeout: clock.clearTimeout,
    });
    const d = createResults({
      protocol: DEFAULT_PROTOCOL,
      participant: { id: 'sink-consent' },
      sessionId: 'c-2',
      startedAt: '2026-01-01T00:00:00.000Z',
    });
    sink.startSession(d);
    await clock.advance(10);
    expect(server.log).toEqual(['POST /api/sessions']);
    const filled = { ...d, participant: { id: 'sink-consent', age: 30, gender: 'f', culture: 'NL' } };
    sink.updateSession(filled);
    const withTrial = { ...filled, trials: [trials[0]!] };
    sink.enqueueTrial(withTrial, trials[0]!);
    await sink.flush();
    expect(server.log).toEqual([
      'POST /api/sessions',
      'PUT /api/sessions/s1',
      'PUT /api/sessions/s1/trials/0',
    ]);
    expect(JSON.parse(server.sessions.get('s1')!.body)).toMatchObject({
      participant: filled.participant,
      trials: [],
    });
  });

  it('recovers a session whose queue was lost from storage: creates it and sends every trial so far', async () => {
    const server = fakeServer();
    const sink = createResultsSink({
      baseUrl: 'https://results.example',
      storage: memoryStorage(),
      fetch: server.fetch,
    });
    const partial = { ...doc, session: { ...doc.session, completedAt: null }, trials: trials.slice(0, 5) };
    sink.enqueueTrial(partial, trials[4]!);
    await sink.flush();
    expect(server.sessions.get('s1')!.trials.size).toBe(5);
  });

  it('retries at once when the window reports it is online again', async () => {
    const server = fakeServer();
    const clock = fakeClock();
    const events = new EventTarget();
    const sink = createResultsSink({
      baseUrl: 'https://results.example',
      storage: memoryStorage(),
      fetch: server.fetch,
      now: clock.now,
      random: createRng(5),
      setTimeout: clock.setTimeout,
      clearTimeout: clock.clearTimeout,
      events,
    });
    server.faults.push('offline');
    const d = { ...doc, session: { ...doc.session, completedAt: null }, trials: trials.slice(0, 1) };
    sink.startSession(d);
    sink.enqueueTrial(d, trials[0]!);
    await clock.advance(0);
    expect(server.sessions.size).toBe(0);
    events.dispatchEvent(new Event('online'));
    await settle();
    expect(server.sessions.size).toBe(1);
    expect(clock.now()).toBe(0);
  });

  it('queues trials rated on a page that had no sink (the server did not answer when it loaded)', async () => {
    const server = fakeServer();
    const storage = memoryStorage();
    const options = { baseUrl: 'https://results.example', storage, fetch: server.fetch, events: null };
    let d = { ...doc, session: { ...doc.session, completedAt: null }, trials: trials.slice(0, 1) };
    createResultsSink(options).startSession({ ...d, trials: [] });
    const first = createResultsSink(options);
    first.enqueueTrial(d, trials[0]!);
    await first.flush();
    // Trials 1 and 2 were rated on a page without a sink; the next page's sink sends them with trial 3.
    d = { ...d, trials: trials.slice(0, 4) };
    const next = createResultsSink(options);
    next.enqueueTrial(d, trials[3]!);
    await next.flush();
    expect([...server.sessions.get('s1')!.trials.keys()].sort()).toEqual([0, 1, 2, 3]);
    expect(server.log.filter((l) => l.includes('/trials/0'))).toHaveLength(1);
    await next.complete({ ...d, session: { ...d.session, completedAt: '2026-01-01T00:20:00.000Z' } });
    expect(next.uploaderFor(d).state()).toMatchObject({ done: true, completing: true, pending: 0 });
  });
});
