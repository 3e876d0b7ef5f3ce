import { version } from '../../package.json';
import { hashSeed } from '../engine/index.js';
import type {
  Participant,
  ResultsDocument,
  ShowRecord,
  TrialCondition,
  TrialRecord,
} from '../generated/schema-types.js';
import {
  HEAD_CATALOGUE_URL,
  conditionIdentity,
  resolveHeadSamples,
  sampleRows,
  sampledHeadNames,
  type Heads,
} from './head-sample.js';
import { labelOrder, trialOrder } from './order.js';
import { findCondition, type Protocol } from './protocol.js';

/** The results schema version this runner writes. */
export const RESULTS_SCHEMA_VERSION: ResultsDocument['schemaVersion'] = 'emoface-results/1';

export type {
  Participant,
  ResultsDocument,
  ResultsSession,
  ShowRecord,
  TrialCondition,
  TrialRecord,
} from '../generated/schema-types.js';

/** A trial to run: its position, whether it is practice, and what to show. */
export interface TrialPlan {
  readonly index: number;
  readonly practice: boolean;
  readonly conditionId: number;
  readonly expression: string;
}

/**
 * emoface's version, recorded in every result: package.json's `version`, its one home. A named JSON
 * import, so Vite bundles only this string (not the whole package.json) and tsx/Node read the same file.
 */
export const EMOFACE_VERSION: string = version;

/** Options of {@link createResults}. */
export interface CreateResultsOptions {
  readonly protocol: Protocol;
  readonly participant: Participant;
  /** 32-bit seed of both orders; default hashSeed(participant id). */
  readonly seed?: number;
  readonly sessionId: string;
  /** ISO time the session started. */
  readonly startedAt: string;
  readonly pilot?: boolean;
  readonly environment?: Pick<
    ResultsDocument['session'],
    'userAgent' | 'viewport' | 'devicePixelRatio' | 'webglRenderer'
  >;
  /**
   * The head catalogue (heads/heads.json, parsed by parseHeadCatalogue), needed when a protocol head
   * is a list or a query: the session records what they resolve to (`session.headSamples`).
   */
  readonly catalogue?: Heads;
  /** URL of the catalogue, which its head files are relative to. Default `heads/heads.json`. */
  readonly catalogueUrl?: string;
}

/**
 * A new results document with the participant's seeded label and trial orders, the heads sampled from
 * the catalogue (each with its Latin-square row), and no trials yet.
 * @throws Error when a protocol head samples the catalogue and no catalogue is given; ProtocolError
 *   when a sample does not resolve ({@link resolveHeadSamples}).
 */
export function createResults(o: CreateResultsOptions): ResultsDocument {
  const seed = (o.seed ?? hashSeed(o.participant.id)) >>> 0;
  const p = o.protocol;
  const labels = labelOrder(
    p.labels.map((l) => l.id),
    seed,
    p.order.labels,
  );
  const order = trialOrder(
    p.conditions.map((c) => c.id),
    p.expressions,
    seed,
    p.order.trials,
  );
  const sampled = sampledHeadNames(p);
  if (sampled.length && !o.catalogue)
    throw new Error(
      `protocol ${p.id}: head ${sampled.map((n) => `"${n}"`).join(', ')} samples the head catalogue; pass the catalogue (${HEAD_CATALOGUE_URL})`,
    );
  const headSamples =
    sampled.length && o.catalogue
      ? sampleRows(resolveHeadSamples(p, o.catalogue, o.catalogueUrl ?? HEAD_CATALOGUE_URL), seed)
      : null;
  return {
    schemaVersion: RESULTS_SCHEMA_VERSION,
    emofaceVersion: EMOFACE_VERSION,
    protocol: p,
    participant: o.participant,
    session: {
      id: o.sessionId,
      seed,
      ...(o.pilot ? { pilot: true } : {}),
      labelOrder: labels,
      trialOrder: order.trials,
      ...(order.blockOrder ? { blockOrder: order.blockOrder } : {}),
      ...(headSamples ? { headSamples } : {}),
      startedAt: o.startedAt,
      completedAt: null,
      ...o.environment,
    },
    trials: [],
  };
}

/** Every trial of the session in order: practice first, then the planned real trials. */
export function planTrials(doc: ResultsDocument): TrialPlan[] {
  const practice = doc.protocol.practice.map((t, i) => ({
    index: i,
    practice: true,
    conditionId: t.conditionId,
    expression: t.expression,
  }));
  const real = doc.session.trialOrder.map((t, i) => ({ index: practice.length + i, practice: false, ...t }));
  return [...practice, ...real];
}

/** The next trial to run, or null when all are done. Resumes after a reload: it is the first not yet recorded. */
export function nextTrial(doc: ResultsDocument): TrialPlan | null {
  return planTrials(doc)[doc.trials.length] ?? null;
}

/** The condition of a planned trial as recorded in the data. */
export function trialCondition(doc: ResultsDocument, conditionId: number): TrialCondition {
  const c = findCondition(doc.protocol, conditionId);
  return { head: c.head, distance: c.distance, view: c.view, intensity: doc.protocol.gains[c.gain]! };
}

/**
 * Appends a rated trial. It must be the next one planned; re-recording an index already stored is a
 * no-op when identical and an error otherwise, so nothing is duplicated or lost on a reload.
 */
export function recordTrial(doc: ResultsDocument, trial: TrialRecord): ResultsDocument {
  const existing = doc.trials[trial.index];
  if (existing) {
    if (JSON.stringify(existing) === JSON.stringify(trial)) return doc;
    throw new Error(`trial ${trial.index} is already recorded with different data`);
  }
  const plan = nextTrial(doc);
  if (!plan) throw new Error('all trials are already recorded');
  if (
    plan.index !== trial.index ||
    plan.conditionId !== trial.conditionId ||
    plan.expression !== trial.expression ||
    plan.practice !== trial.practice
  ) {
    throw new Error(
      `trial ${trial.index} (${trial.conditionId}/${trial.expression}) is not the next planned trial (${plan.index}: ${plan.conditionId}/${plan.expression})`,
    );
  }
  return { ...doc, trials: [...doc.trials, trial] };
}

/** What the participant did in one trial, as the trial screen reports it. */
export interface TrialOutcome {
  /** Ratings by item id: every label id of the session's label order, plus "naturalness" (scale points). */
  readonly values: Readonly<Record<string, number>>;
  /** Every show of the stimulus, first show and replays, in order. */
  readonly shows: readonly ShowRecord[];
  /** From the first show's start to the submission (ms, rounded). */
  readonly responseTimeMs: number;
}

/**
 * The record of a rated trial: the plan it ran, its condition as recorded in the data (and the
 * catalogue head shown, `identity`, when the condition's head samples the catalogue), the ratings
 * in the session's label order, the naturalness, the shows, and `savedAt` (ISO time, the moment it
 * was rated). Pure: the same arguments give the same record.
 */
export function trialRecord(
  doc: ResultsDocument,
  plan: TrialPlan,
  outcome: TrialOutcome,
  savedAt: string,
): TrialRecord {
  const { ratings, naturalness, nrShows, shows, responseTimeMs, labelOrder } = outcomeFields(
    doc.session.labelOrder,
    outcome,
  );
  const identity = conditionIdentity(doc.protocol, doc.session.headSamples, plan.conditionId);
  return {
    index: plan.index,
    practice: plan.practice,
    conditionId: plan.conditionId,
    condition: trialCondition(doc, plan.conditionId),
    ...(identity ? { identity } : {}),
    expression: plan.expression,
    ratings,
    naturalness,
    nrShows,
    shows,
    responseTimeMs,
    labelOrder,
    savedAt,
  };
}

/** The fields of a trial record that come from what the participant did. */
export type OutcomeFields = Required<
  Pick<TrialRecord, 'ratings' | 'naturalness' | 'nrShows' | 'shows' | 'responseTimeMs' | 'labelOrder'>
>;

/**
 * The outcome part of a trial record: the ratings in `labelOrder` (the display order), the
 * naturalness, the shows and their count, the response time (ms) and the label order. The study's
 * {@link trialRecord} and the jsPsych plugin's data both come from here.
 */
export function outcomeFields(labelOrder: readonly string[], outcome: TrialOutcome): OutcomeFields {
  const { naturalness, ...ratings } = outcome.values;
  return {
    ratings: Object.fromEntries(labelOrder.map((id) => [id, ratings[id]!])),
    naturalness: naturalness!,
    nrShows: outcome.shows.length,
    shows: [...outcome.shows],
    responseTimeMs: outcome.responseTimeMs,
    labelOrder: [...labelOrder],
  };
}
