/**
 * A session starts at consent (before the participant form and the first trial), so a participant
 * who quits early is in the admin list and the export; what the study learns later (the form's
 * answers, the WebGL renderer) fills in the stored document, and nothing else may change.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { ADMIN, call, createSession, participant } from '../../src/server/harness.js';
import { exportAll, startTest } from './helpers.js';

let server: Awaited<ReturnType<typeof startTest>>;
beforeAll(async () => {
  server = await startTest();
});
afterAll(() => server.cleanup());

const atConsent = (id: string) => {
  const p = participant(id);
  const bare: Record<string, unknown> = { ...p.body.participant };
  for (const k of ['age', 'gender', 'culture']) delete bare[k];
  const session: Record<string, unknown> = { ...p.body.session };
  delete session.webglRenderer;
  return { p, body: { ...p.body, participant: bare, session } };
};

describe('a session from consent on', { timeout: 30_000 }, () => {
  it('a dropout before the first trial is in the list and the export', async () => {
    const { body } = atConsent('dropout');
    const { sessionId } = await createSession(server.url, body);
    const list = await call(server.url, 'GET', '/api/admin/sessions', { token: ADMIN });
    expect(list.json.sessions).toContainEqual(
      expect.objectContaining({ sessionId, participantId: 'dropout', trials: 0, completedAt: null }),
    );
    const exp = await exportAll(server.url);
    expect(exp.results.find((d) => d.participant.id === 'dropout')).toEqual({ ...body, trials: [] });
  });

  it('the participant’s answers and the environment fill in the document; resending is a no-op', async () => {
    const { p, body } = atConsent('filled');
    const { sessionId, token } = await createSession(server.url, body);
    const full = { ...p.body, trials: [] };
    const put = (b: unknown) => call(server.url, 'PUT', `/api/sessions/${sessionId}`, { token, body: b });
    expect((await put(full)).json).toEqual({ sessionId, updated: true });
    expect((await put(full)).json).toEqual({ sessionId, updated: false });
    await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/0`, { token, body: p.trials[0] });
    const exp = await exportAll(server.url);
    expect(exp.results.find((d) => d.participant.id === 'filled')).toEqual({
      ...p.body,
      trials: [p.trials[0]],
    });
  });

  it('refuses changing anything else, another participant id, other tokens, and a completed session', async () => {
    const { p, body } = atConsent('fixed');
    const { sessionId, token } = await createSession(server.url, body);
    const put = (b: unknown, t = token) =>
      call(server.url, 'PUT', `/api/sessions/${sessionId}`, { token: t, body: b });
    const s = p.body.session;
    const cases: [unknown, string][] = [
      [{ ...p.body, participant: { ...p.body.participant, id: 'someone-else' } }, '/participant/id'],
      [{ ...p.body, session: { ...s, seed: s.seed + 1 } }, '/session/seed'],
      [{ ...p.body, session: { ...s, labelOrder: [...s.labelOrder].reverse() } }, '/session/labelOrder'],
      [{ ...p.body, session: { ...s, startedAt: '2020-01-01T00:00:00.000Z' } }, '/session/startedAt'],
      [{ ...p.body, protocol: { ...p.body.protocol, version: '9' } }, '/protocol'],
    ];
    for (const [b, field] of cases) {
      const r = await put(b);
      expect(r.status, r.text).toBe(400);
      expect(r.json.field).toBe(field);
    }
    expect((await put(p.body, 'x'.repeat(43))).status).toBe(403);
    const exp = await exportAll(server.url);
    expect(exp.results.find((d) => d.participant.id === 'fixed')).toEqual({ ...body, trials: [] });
    await call(server.url, 'POST', `/api/sessions/${sessionId}/complete`, { token });
    expect((await put(p.body)).status).toBe(409);
  });
});
