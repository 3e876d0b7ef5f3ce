import { createRng, hashSeed, type Rng } from '../engine/index.js';
import type { Heads } from './head-sample.js';
import type { Protocol } from './protocol.js';
import type { ShowRecord } from './session.js';
import {
  createResults,
  planTrials,
  recordTrial,
  trialCondition,
  trialRecord,
  type ResultsDocument,
  type TrialPlan,
  type TrialRecord,
} from './session.js';

/** Options of {@link simulateParticipant}. */
export interface SimulateOptions {
  readonly protocol: Protocol;
  readonly participantId: string;
  /** Seed of the orders (default hashSeed(participantId)); the answers use a separate stream. */
  readonly seed?: number;
  /** Start of the session (ISO). Default 2026-01-01T00:00:00.000Z; trials follow at simulated times. */
  readonly startedAt?: string;
  /** How strongly the target label is perceived per unit of gain, on the 0–1 scale. Default 0.25. */
  readonly targetSensitivity?: number;
  /** Rating noise SD on the 0–1 scale. Default 0.12. */
  readonly noise?: number;
  /** Stop after this many trials (to simulate a session cut short). Default all. */
  readonly trials?: number;
  /** The head catalogue, when a protocol head samples it (createResults' `catalogue`). */
  readonly catalogue?: Heads;
}

/** A standard normal draw (Box–Muller) from a seeded generator. */
function normal(rng: Rng): number {
  const u = 1 - rng();
  const v = rng();
  return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * v);
}

/**
 * A participant who answers a protocol plausibly and instantly, for demos, tests and the analysis:
 * the target label is rated higher with the gain (and a little lower at 3 m and in the lateral view),
 * labels that share a basic emotion with the target (e.g. joy for evil) moderately, others low;
 * naturalness around the middle; one to three shows. Deterministic per participant id and seed.
 * The document is valid under schemas/results.schema.json.
 */
export function simulateParticipant(o: SimulateOptions): ResultsDocument {
  const rng = createRng(hashSeed(`answers:${o.participantId}:${o.seed ?? ''}`));
  const start = Date.parse(o.startedAt ?? '2026-01-01T00:00:00.000Z');
  let doc = createResults({
    protocol: o.protocol,
    participant: {
      id: o.participantId,
      age: 20 + Math.floor(rng() * 30),
      gender: rng() < 0.5 ? 'female' : 'male',
      culture: rng() < 0.7 ? 'Western' : 'Chinese',
    },
    sessionId: `sim-${o.participantId}`,
    startedAt: new Date(start).toISOString(),
    ...(o.seed !== undefined ? { seed: o.seed } : {}),
    ...(o.catalogue ? { catalogue: o.catalogue } : {}),
  });
  const plans = planTrials(doc).slice(0, o.trials ?? Infinity);
  let clock = start + 60_000;
  for (const plan of plans) {
    const trial = simulateTrial(doc, plan, rng, clock, o);
    doc = recordTrial(doc, trial);
    clock += trial.responseTimeMs + 500;
  }
  if (plans.length === planTrials(doc).length)
    doc = { ...doc, session: { ...doc.session, completedAt: new Date(clock).toISOString() } };
  return doc;
}

const COMPONENTS: Record<string, readonly string[]> = {
  enthusiastic: ['joy', 'surprised'],
  furious: ['angry', 'surprised'],
  frustrated: ['sad', 'angry'],
  evil: ['joy', 'angry'],
};

function simulateTrial(
  doc: ResultsDocument,
  plan: TrialPlan,
  rng: Rng,
  clock: number,
  o: SimulateOptions,
): TrialRecord {
  const condition = trialCondition(doc, plan.conditionId);
  const sens = o.targetSensitivity ?? 0.25;
  const noise = o.noise ?? 0.12;
  const points = doc.protocol.scale.points;
  const penalty = (condition.distance > 2 ? 0.05 : 0) + (condition.view === 'lateral' ? 0.07 : 0);
  const target = Math.min(1, 0.2 + sens * condition.intensity) - penalty;
  const parts = COMPONENTS[plan.expression] ?? [plan.expression];
  const toPoint = (x: number, n: number) =>
    Math.max(1, Math.min(n, Math.round(1 + (n - 1) * (x + noise * normal(rng)))));
  const ratings: Record<string, number> = {};
  for (const label of doc.session.labelOrder) {
    const related =
      label !== plan.expression &&
      (parts.includes(label) || (COMPONENTS[label] ?? []).some((c) => parts.includes(c)));
    const level = label === plan.expression ? target : related ? target * 0.45 : 0.05;
    ratings[label] = toPoint(level, points);
  }
  const nrShows = 1 + Math.floor(rng() * rng() * 3);
  const responseTimeMs = Math.round(4000 + rng() * 8000);
  const shows = Array.from({ length: nrShows }, (_, k) =>
    nominalShow(doc.protocol.timing, new Date(clock + k * 1500).toISOString(), k === 0 ? 'auto' : 'replay'),
  );
  // Drawn after nrShows and responseTimeMs: the order of the seeded draws is part of the output.
  const naturalness = toPoint(0.55, doc.protocol.naturalness.points);
  return trialRecord(
    doc,
    plan,
    { values: { ...ratings, naturalness }, shows, responseTimeMs },
    new Date(clock + responseTimeMs).toISOString(),
  );
}

/**
 * A simulated show that ran exactly to the timing (seconds) at 60 Hz with no dropped frames: what the
 * simulated participant and the jsPsych plugin's data-only simulation record.
 */
export function nominalShow(
  t: { onset: number; hold: number; decay: number },
  startedAt: string,
  trigger: 'auto' | 'replay',
): ShowRecord {
  return {
    startedAt,
    trigger,
    onsetMs: t.onset * 1000,
    holdMs: t.hold * 1000,
    decayMs: t.decay * 1000,
    totalMs: (t.onset + t.hold + t.decay) * 1000,
    frames: Math.round((t.onset + t.hold + t.decay) * 60) + 1,
    droppedFrames: 0,
    refreshHz: 60,
    timingOk: true,
  };
}
