import { describe, expect, it } from 'vitest';
import { validateResults } from '../../src/generated/validators.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import { formatSchemaErrors } from '../../src/study/schema-errors.js';
import {
  createResults,
  nextTrial,
  recordTrial,
  trialRecord,
  type ShowRecord,
  type TrialOutcome,
} from '../../src/study/session.js';

const doc = createResults({
  protocol: DEFAULT_PROTOCOL,
  participant: { id: 'P7' },
  sessionId: 's7',
  startedAt: '2026-12-13T00:00:00.000Z',
});
const plan = nextTrial(doc)!;
const show: ShowRecord = {
  startedAt: '2026-12-13T00:01:00.000Z',
  startMs: 1000,
  trigger: 'auto',
  onsetMs: 500,
  holdMs: 1000,
  decayMs: 500,
  totalMs: 2000,
  frames: 121,
  droppedFrames: 0,
  refreshHz: 60,
  timingOk: true,
};
// The screen reports values in no particular order; the record keeps the session's label order.
const values: Record<string, number> = { naturalness: 4 };
[...doc.session.labelOrder].reverse().forEach((id, i) => (values[id] = 1 + (i % 5)));
const outcome: TrialOutcome = {
  values,
  shows: [show, { ...show, trigger: 'replay', interrupted: true }],
  responseTimeMs: 5432,
};

describe('trialRecord', () => {
  const record = trialRecord(doc, plan, outcome, '2026-12-13T00:01:05.432Z');

  it('records the plan, its condition, the ratings in label order, naturalness and the shows', () => {
    expect(plan).toEqual({ index: 0, practice: true, conditionId: 1, expression: 'surprised' });
    expect(record).toEqual({
      index: 0,
      practice: true,
      conditionId: 1,
      condition: { head: 'male', distance: 1, view: 'frontal', intensity: 2.4 },
      expression: 'surprised',
      ratings: Object.fromEntries(doc.session.labelOrder.map((id) => [id, values[id]])),
      naturalness: 4,
      nrShows: 2,
      shows: outcome.shows,
      responseTimeMs: 5432,
      labelOrder: doc.session.labelOrder,
      savedAt: '2026-12-13T00:01:05.432Z',
    });
    expect(Object.keys(record.ratings)).toEqual(doc.session.labelOrder);
    expect(Object.keys(record)).toEqual([
      'index',
      'practice',
      'conditionId',
      'condition',
      'expression',
      'ratings',
      'naturalness',
      'nrShows',
      'shows',
      'responseTimeMs',
      'labelOrder',
      'savedAt',
    ]);
  });

  it('shares no arrays with the document or the outcome', () => {
    expect(record.labelOrder).not.toBe(doc.session.labelOrder);
    expect(record.shows).not.toBe(outcome.shows);
  });

  it('is accepted as the next trial and leaves a document valid under the results schema', () => {
    const next = recordTrial(doc, record);
    expect(next.trials).toEqual([record]);
    const ok = validateResults(next);
    expect(formatSchemaErrors(validateResults.errors)).toEqual([]);
    expect(ok).toBe(true);
  });
});
