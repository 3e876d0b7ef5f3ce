import { describe, expect, it } from 'vitest';
import { validateResults } from '../../src/generated/validators.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import { createResults, nextTrial, planTrials, recordTrial } from '../../src/study/session.js';
import { simulateParticipant } from '../../src/study/simulate.js';
import { loadSession, memoryStorage, saveSession } from '../../src/study/storage.js';
import { formatSchemaErrors } from '../../src/study/schema-errors.js';

describe('a simulated participant', () => {
  const doc = simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: 'sim-001' });

  it('leaves a document valid under the results schema', () => {
    const ok = validateResults(doc);
    expect(formatSchemaErrors(validateResults.errors)).toEqual([]);
    expect(ok).toBe(true);
  });

  it('has the practice trial plus 60 trials, each condition × expression exactly once', () => {
    expect(doc.trials).toHaveLength(61);
    expect(doc.trials[0]!.practice).toBe(true);
    const real = doc.trials.filter((t) => !t.practice);
    expect(new Set(real.map((t) => `${t.conditionId}/${t.expression}`)).size).toBe(60);
    expect(real.map((t) => t.index)).toEqual([...Array(60).keys()].map((i) => i + 1));
    expect(doc.session.completedAt).not.toBeNull();
  });

  it('keeps one label order throughout, and nrShows equals the recorded shows', () => {
    for (const t of doc.trials) {
      expect(t.labelOrder).toEqual(doc.session.labelOrder);
      expect(Object.keys(t.ratings)).toEqual(doc.session.labelOrder);
      expect(t.nrShows).toBe(t.shows.length);
    }
  });

  it('rates the target label higher at high than at low intensity, on average', () => {
    const mean = (cond: number) => {
      const ts = doc.trials.filter((t) => t.conditionId === cond && !t.practice);
      return ts.reduce((s, t) => s + t.ratings[t.expression]!, 0) / ts.length;
    };
    expect(mean(1)).toBeGreaterThan(mean(4));
  });

  it('is deterministic per participant id', () => {
    expect(simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: 'sim-001' })).toEqual(doc);
  });
});

describe('session and storage', () => {
  const fresh = () =>
    createResults({
      protocol: DEFAULT_PROTOCOL,
      participant: { id: 'P9' },
      sessionId: 's9',
      startedAt: '2026-12-13T00:00:00.000Z',
    });

  it("plans practice first, then the participant's trial order", () => {
    const doc = fresh();
    const plan = planTrials(doc);
    expect(plan).toHaveLength(61);
    expect(plan[0]).toEqual({ index: 0, practice: true, conditionId: 1, expression: 'surprised' });
    expect(plan[1]).toEqual({ index: 1, practice: false, ...doc.session.trialOrder[0] });
  });

  it('resumes after a reload at the next trial with nothing lost or duplicated', () => {
    const storage = memoryStorage();
    const sim = simulateParticipant({ protocol: DEFAULT_PROTOCOL, participantId: 'P9', trials: 30 });
    saveSession(storage, sim);
    const back = loadSession(storage, DEFAULT_PROTOCOL.id, 'P9')!;
    expect(back.trials).toHaveLength(30);
    expect(nextTrial(back)!.index).toBe(30);
    // Recording an already stored trial again (e.g. a double submit around a reload) is a no-op.
    expect(recordTrial(back, back.trials[29]!).trials).toHaveLength(30);
    expect(() =>
      recordTrial(back, { ...back.trials[29]!, naturalness: 5 === back.trials[29]!.naturalness ? 4 : 5 }),
    ).toThrow(/already recorded with different data/);
    const wrong = { ...back.trials[29]!, index: 31 };
    expect(() => recordTrial(back, wrong)).toThrow(/not the next planned trial/);
  });

  it('a corrupt saved session is reported, not discarded', () => {
    const storage = memoryStorage();
    storage.setItem('emoface:study:broekens2010:P1', '{oops');
    expect(() => loadSession(storage, 'broekens2010', 'P1')).toThrow(/not valid JSON/);
    expect(storage.getItem('emoface:study:broekens2010:P1')).toBe('{oops');
  });
});
