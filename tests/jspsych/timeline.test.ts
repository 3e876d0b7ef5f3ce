import { describe, expect, it, vi } from 'vitest';

// jsPsych's module sets window.jsPsych when it loads (a migration guard); node has no window.
vi.hoisted(() => {
  (globalThis as { window?: unknown }).window ??= globalThis;
});

import { hashSeed } from '../../src/engine/index.js';
import {
  EmofaceTrialError,
  EmofaceTrialPlugin,
  checkParameters,
  protocolTimeline,
  type EmofaceTrialParameters,
} from '../../src/jspsych/index.js';
import { DEFAULT_PROTOCOL } from '../../src/study/protocol.js';
import { createResults, planTrials } from '../../src/study/session.js';
import { conditionIdentity } from '../../src/study/head-sample.js';
import { catalogue, identityProtocol } from '../fixtures/sampled-protocol.js';

/** The study runner's plan for a participant (what study.html runs). */
const studyPlan = (participantId: string, seed?: number) => {
  const doc = createResults({
    protocol: DEFAULT_PROTOCOL,
    participant: { id: participantId },
    sessionId: 's',
    startedAt: '2026-01-01T00:00:00.000Z',
    ...(seed !== undefined ? { seed } : {}),
  });
  return { doc, plans: planTrials(doc) };
};

describe('protocolTimeline (emoface/jspsych)', () => {
  it('gives the study runner’s seeded orders: practice first, then the 60 trials', () => {
    const t = protocolTimeline({ participantId: 'P001' });
    const { doc, plans } = studyPlan('P001');
    expect(t.seed).toBe(hashSeed('P001'));
    expect(t.seed).toBe(2640576162);
    expect(t.labelOrder).toEqual(doc.session.labelOrder);
    expect(t.labelOrder.slice(0, 3)).toEqual(['afraid', 'frustrated', 'furious']);
    expect(t.trials).toHaveLength(61);
    expect(
      t.trials.map((x) => ({ practice: x.practice, conditionId: x.condition_id, expression: x.expression })),
    ).toEqual(
      plans.map((p) => ({ practice: p.practice, conditionId: p.conditionId, expression: p.expression })),
    );
    expect(t.trials.map((x) => (x.data as { emoface_index: number }).emoface_index)).toEqual(
      plans.map((p) => p.index),
    );
    for (const x of t.trials) {
      expect(x.type).toBe(EmofaceTrialPlugin);
      expect(x.label_order).toEqual(doc.session.labelOrder);
    }
  });

  it('maps each condition to head, distance, view and gain; an explicit seed wins', () => {
    const t = protocolTimeline({
      participantId: 'x',
      seed: 7,
      trials: 60,
      headsBase: 'https://lab.example/exp/',
    });
    const { plans } = studyPlan('someone-else', 7);
    expect(t.trials.map((x) => x.expression)).toEqual(plans.map((p) => p.expression));
    const byCondition = new Map(t.trials.map((x) => [x.condition_id, x]));
    expect(byCondition.get(2)).toMatchObject({
      head: 'https://lab.example/exp/heads/male.glb',
      head_name: 'male',
      distance: 3,
      view: 'frontal',
      intensity: 2.4,
    });
    expect(byCondition.get(3)).toMatchObject({ head_name: 'female', intensity: 2.4, distance: 1 });
    expect(byCondition.get(5)).toMatchObject({ intensity: 1.2, distance: 3 });
    expect(byCondition.get(6)).toMatchObject({ view: 'lateral', distance: 1 });
  });

  it('expands sampled heads as the study runner does: the same heads for the seed, with identity', () => {
    const protocol = identityProtocol();
    const t = protocolTimeline({
      protocol,
      participantId: 'P9',
      seed: 3,
      catalogue,
      headsBase: 'https://s.example/app/',
    });
    const doc = createResults({
      protocol,
      participant: { id: 'P9' },
      sessionId: 's',
      startedAt: '2026-01-01T00:00:00.000Z',
      seed: 3,
      catalogue,
    });
    const byCondition = new Map(t.trials.map((x) => [x.condition_id as number, x]));
    expect(byCondition.get(9)!.identity).toEqual({
      id: 'male-young-african',
      sex: 'male',
      age: 'young',
      ancestry: 'african',
    });
    expect(byCondition.get(9)!.identity).toEqual(conditionIdentity(protocol, doc.session.headSamples, 9));
    expect(byCondition.get(9)!.head).toBe('https://s.example/app/heads/male.glb');
    expect(byCondition.get(9)!.head_name).toBe('pair');
    expect(byCondition.get(7)!.identity).toEqual(conditionIdentity(protocol, doc.session.headSamples, 7));
    expect(byCondition.get(1)!.identity).toBeUndefined();
    expect(() => protocolTimeline({ protocol, participantId: 'P9' })).toThrow(
      'head "adults", "pair" samples the head catalogue; pass the catalogue',
    );
  });

  it('keeps the first N trials and can drop the practice', () => {
    const full = protocolTimeline({ participantId: 'P002' }).trials;
    const six = protocolTimeline({ participantId: 'P002', trials: 6, practice: false }).trials;
    expect(six.map((x) => x.expression)).toEqual(full.slice(1, 7).map((x) => x.expression));
    expect(six.every((x) => x.practice === false)).toBe(true);
  });

  it('names a bad protocol, trial count or parameter', () => {
    expect(() => protocolTimeline({ participantId: 'p', protocol: 'nope' })).toThrow(
      /protocol "nope" is not bundled; bundled: broekens2010/,
    );
    expect(() => protocolTimeline({ participantId: 'p', protocol: { id: 'x' } })).toThrow(/invalid/);
    expect(() => protocolTimeline({ participantId: 'p', trials: -1 })).toThrow(
      /trials must be a whole number ≥ 0, got -1/,
    );
    const base = protocolTimeline({ participantId: 'p', trials: 1 })
      .trials[1] as unknown as EmofaceTrialParameters;
    expect(checkParameters(base).labels.map((l) => l.id)).toEqual(base.label_order);
    const bad = (patch: Record<string, unknown>) => () => checkParameters({ ...base, ...patch });
    expect(bad({ expression: 'hapy' })).toThrow(EmofaceTrialError);
    expect(bad({ expression: 'hapy' })).toThrow(/expression is "hapy"; allowed: joy, sad/);
    expect(checkParameters({ ...base, expression: 'happy' }).expression).toBe('joy'); // an alias
    expect(bad({ view: 'side' })).toThrow(/view is "side"; allowed: frontal, lateral/);
    expect(bad({ distance: 0 })).toThrow(/distance is 0; allowed: metres > 0/);
    expect(bad({ label_order: ['joy', 'glee'] })).toThrow(/"glee" is not a label id/);
    expect(bad({ blend: { joy: 0.5, hapy: 0.5 } })).toThrow(/blend.hapy is 0.5; unknown expression/);
  });

  it('accepts a blend and names it in the data', () => {
    const base = protocolTimeline({ participantId: 'p', trials: 1 })
      .trials[1] as unknown as EmofaceTrialParameters;
    const spec = checkParameters({ ...base, expression: null, blend: { joy: 0.5, angry: 0.5 } } as never);
    expect(spec.blend).toEqual({ joy: 0.5, angry: 0.5 });
    expect(spec.expression).toBe('joy 0.5, angry 0.5');
  });
});

describe('a blended stimulus (StimulusSpec.blend)', () => {
  it('½ joy + ½ angry at gain 2.4 shows exactly evil at 2.4, at every time of the show', async () => {
    const { stimulusField } = await import('../../src/study/stimulus.js');
    const { createField } = await import('../../src/engine/index.js');
    const timing = DEFAULT_PROTOCOL.timing;
    for (const t of [0.1, 0.5, 0.85, 1.2]) {
      const blended = stimulusField(
        { expression: 'evil-as-blend', blend: { joy: 0.5, angry: 0.5 }, intensity: 2.4, timing },
        t,
        createField(),
      );
      const evil = stimulusField({ expression: 'evil', intensity: 2.4, timing }, t, createField());
      expect([...blended].map((x) => x.toFixed(12))).toEqual([...evil].map((x) => x.toFixed(12)));
    }
  });
});
