/**
 * A protocol (the paper's `broekens2010` or any protocol file) as jsPsych trials, in the study runner's
 * seeded orders: the participant's label order and trial order come from `createResults` and
 * `planTrials`, so the same participant id (or seed) gives the same trials as study.html.
 */
import { BUNDLED_PROTOCOLS, parseProtocol, type Protocol } from '../study/protocol.js';
import { conditionHead, conditionIdentity, headUrl, type Heads } from '../study/head-sample.js';
import { createResults, planTrials, trialCondition } from '../study/session.js';
import { EmofaceTrialPlugin } from './plugin.js';
import {
  createServerBridge,
  type EmofaceServerBridge,
  type EmofaceServerOptions,
  type EmofaceTrialRow,
} from './server.js';

/** Options of {@link protocolTimeline}. */
export interface ProtocolTimelineOptions {
  /** A bundled protocol name (`broekens2010`) or a protocol document (validated). Default broekens2010. */
  readonly protocol?: string | Protocol | unknown;
  /** The participant's id: the seed of both orders is hashSeed(id), as in the study runner. */
  readonly participantId: string;
  /** 32-bit seed of both orders instead of hashSeed(participantId) (the study's `?seed=`). */
  readonly seed?: number;
  /** Include the protocol's practice trials first. Default true. */
  readonly practice?: boolean;
  /** Keep only the first `trials` real trials (e.g. 6 for a demo). Default all. */
  readonly trials?: number;
  /** Base URL the protocol's head paths are resolved against. Default: the page (relative paths). */
  readonly headsBase?: string;
  /**
   * The head catalogue (heads/heads.json, e.g. `parseHeadCatalogue(await (await fetch(url)).json())`),
   * needed when a protocol head is a list or a query: each participant's heads are then the study
   * runner's (the same Latin-square row for the same seed), and every trial gets `identity`.
   */
  readonly catalogue?: Heads;
  /** The catalogue's URL, which its head files are relative to (like the protocol's head URLs). Default heads/heads.json. */
  readonly catalogueUrl?: string;
  /**
   * Upload every trial to the emoface results server as the study runner does (docs/jspsych.md):
   * `{ url }` ("" for the page's own origin). Default none: the data stay with jsPsych.
   */
  readonly server?: EmofaceServerOptions;
}

/** One jsPsych trial description of an `emoface-trial`. */
export interface EmofaceTimelineTrial {
  readonly type: typeof EmofaceTrialPlugin;
  readonly [parameter: string]: unknown;
}

/** What {@link protocolTimeline} returns: the trials and the orders they follow. */
export interface ProtocolTimeline {
  /** The trials, practice first (a jsPsych timeline: `{ timeline: trials }` or spread them). */
  readonly trials: EmofaceTimelineTrial[];
  readonly protocol: Protocol;
  /** The seed of both orders. */
  readonly seed: number;
  /** Label ids in the participant's display order. */
  readonly labelOrder: string[];
  /** With the `server` option: the upload (`start()` at consent, `await complete()` before the end screen); else null. */
  readonly server: EmofaceServerBridge | null;
}

/** Resolves a protocol option: a bundled name, a document (validated), or the default. */
export function resolveTimelineProtocol(p: ProtocolTimelineOptions['protocol']): Protocol {
  if (p === undefined) return BUNDLED_PROTOCOLS.broekens2010!;
  if (typeof p === 'string') {
    const bundled = BUNDLED_PROTOCOLS[p];
    if (!bundled)
      throw new Error(
        `protocol "${p}" is not bundled; bundled: ${Object.keys(BUNDLED_PROTOCOLS).join(', ')} (or pass the protocol document)`,
      );
    return bundled;
  }
  return parseProtocol(p);
}

/**
 * Expands a protocol into `emoface-trial` descriptions. Each trial's data also gets `emoface_index`
 * (the study's trial index), `protocol` (the protocol id) and `seed`, so the analysis can rebuild the
 * session. With `server`, each trial's `on_finish` queues its record for the results server.
 */
export function protocolTimeline(o: ProtocolTimelineOptions): ProtocolTimeline {
  const protocol = resolveTimelineProtocol(o.protocol);
  if (o.trials !== undefined && !(Number.isInteger(o.trials) && o.trials >= 0))
    throw new Error(`trials must be a whole number ≥ 0, got ${String(o.trials)}`);
  const doc = createResults({
    protocol,
    participant: { id: o.participantId },
    sessionId: 'jspsych',
    startedAt: new Date(0).toISOString(),
    ...(o.seed !== undefined ? { seed: o.seed } : {}),
    ...(o.catalogue ? { catalogue: o.catalogue } : {}),
    ...(o.catalogueUrl ? { catalogueUrl: o.catalogueUrl } : {}),
  });
  const plans = planTrials(doc);
  const practice = o.practice === false ? [] : plans.filter((p) => p.practice);
  const real = plans.filter((p) => !p.practice).slice(0, o.trials ?? Infinity);
  const labelOrder = doc.session.labelOrder;
  const server = o.server
    ? createServerBridge({
        ...o.server,
        protocol,
        participantId: o.participantId,
        ...(o.seed !== undefined ? { seed: o.seed } : {}),
        ...(o.catalogue ? { catalogue: o.catalogue } : {}),
        ...(o.catalogueUrl ? { catalogueUrl: o.catalogueUrl } : {}),
      })
    : null;
  const url = (path: string) => (o.headsBase ? new URL(path, o.headsBase).href : path);
  const trials = [...practice, ...real].map((plan) => {
    const c = trialCondition(doc, plan.conditionId);
    const sampled = conditionHead(protocol, doc.session.headSamples, plan.conditionId);
    const identity = conditionIdentity(protocol, doc.session.headSamples, plan.conditionId);
    return {
      type: EmofaceTrialPlugin,
      head: url(sampled?.url ?? headUrl(protocol, c.head)),
      head_name: c.head,
      ...(identity ? { identity } : {}),
      expression: plan.expression,
      intensity: c.intensity,
      distance: c.distance,
      view: c.view,
      light: protocol.light ?? 'studio',
      deformation: protocol.deformation ?? 'regions',
      idle: protocol.idle,
      seed: doc.session.seed,
      labels: protocol.labels,
      label_order: labelOrder,
      scale: protocol.scale,
      naturalness: protocol.naturalness,
      timing: protocol.timing,
      practice: plan.practice,
      condition_id: plan.conditionId,
      help_text: protocol.texts.trialHelp,
      missing_text: protocol.texts.missing,
      practice_text: protocol.texts.practice,
      data: { emoface_index: plan.index, protocol: protocol.id, seed: doc.session.seed },
      ...(server ? { on_finish: (data: EmofaceTrialRow) => void server.record(data) } : {}),
    };
  });
  return { trials, protocol, seed: doc.session.seed, labelOrder, server };
}
