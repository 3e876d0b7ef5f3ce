/**
 * examples/jspsych.html on a static host (vite preview of dist/, as JATOS or Pavlovia would serve it)
 * with `?server=<the emoface results server>` (in process, CORS allowing that host), run by jsPsych's
 * simulate() in real Chromium: the session starts at consent, every emoface-trial reaches the server
 * exactly once as the study runner's trial record — also while the server's API fails for a while —
 * and the page's end screen waits until the server has everything. The export equals the plugin's data.
 */
import type { Browser } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { validateResults } from '../../src/generated/validators.js';
import type { EmofaceTrialData } from '../../src/jspsych/index.js';
import { startServer, type RunningServer } from '../../src/server/server.js';
import { ADMIN, tempDir } from '../../src/server/harness.js';
import { BUNDLED_PROTOCOLS } from '../../src/study/protocol.js';
import { createResults } from '../../src/study/session.js';
import { exportAll, testConfig } from '../server/helpers.js';
import { launch, serveDist } from './browser.js';

const root = new URL('../..', import.meta.url).pathname;
const tmp = tempDir('emoface-e2e-jspsych-server-');
let host: Awaited<ReturnType<typeof serveDist>>;
let server: RunningServer;
let browser: Browser;

beforeAll(async () => {
  host = await serveDist(); // builds dist/ once
  server = await startServer(
    testConfig(tmp.dir, { distDir: `${root}dist`, corsOrigins: [new URL(host.url).origin] }),
    () => undefined,
  );
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
  await server?.close();
  await host?.close();
  tmp.cleanup();
});

type Row = EmofaceTrialData & { trial_type: string; emoface_index: number; participant: string };

const PID = 'e2e-jspsych-server';

async function sessions(): Promise<{ participantId: string; trials: number; completedAt: string | null }[]> {
  const r = await fetch(`${server.url}/api/admin/sessions`, {
    headers: { authorization: `Bearer ${ADMIN}` },
  });
  return (
    (await r.json()) as { sessions: { participantId: string; trials: number; completedAt: string | null }[] }
  ).sessions;
}

describe('emoface/jspsych uploading to the emoface results server', () => {
  it(
    'simulate(): every trial on the server exactly once, equal to the plugin data, despite failing requests',
    { timeout: 400_000 },
    async () => {
      const context = await browser.newContext({
        viewport: { width: 1100, height: 800 },
        serviceWorkers: 'block',
      });
      const page = await context.newPage();
      const errors: string[] = [];
      page.on('console', (m) => {
        if (m.type() === 'error' && !/Failed to load resource|503/.test(m.text())) errors.push(m.text());
      });
      page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));

      // The trial PUTs fail (503) until released: the trials must wait in the outbox, not be lost.
      let failing = true;
      let refused = 0;
      await context.route(/\/api\/sessions\/[^/]+\/trials\//, async (route) => {
        if (!failing || route.request().method() === 'OPTIONS') return route.fallback();
        refused++;
        await route.fulfill({
          status: 503,
          headers: { 'access-control-allow-origin': new URL(host.url).origin },
          json: { error: 'unavailable', message: 'e2e outage' },
        });
      });

      await page.goto(
        `${host.url}/examples/jspsych.html?server=${encodeURIComponent(server.url)}&simulate=1&participant=${PID}&trials=6`,
      );
      // The session is created at consent, before any trial is uploaded.
      await expect
        .poll(sessions, { timeout: 120_000 })
        .toEqual([expect.objectContaining({ participantId: PID, trials: 0, completedAt: null })]);

      // Three trials rated while the server refuses them: queued in the browser, none on the server.
      const queued = () =>
        page.evaluate((k) => {
          const q = JSON.parse(localStorage.getItem(k) ?? '{}') as { trials?: Record<string, unknown> };
          return Object.keys(q.trials ?? {}).length;
        }, `emoface:upload:broekens2010:${PID}`);
      await expect.poll(queued, { timeout: 200_000, interval: 500 }).toBeGreaterThanOrEqual(3);
      expect(refused).toBeGreaterThan(0);
      expect((await sessions())[0]!.trials).toBe(0);
      expect(await page.locator('body[data-state=done]').count()).toBe(0);

      // The server answers again; the "online" event retries at once.
      failing = false;
      await page.evaluate(() => window.dispatchEvent(new Event('online')));

      await page.waitForSelector('body[data-state=done]', { timeout: 240_000 });
      expect(await page.locator('#server-status').textContent()).toBe(
        'Your answers have been saved on the server.',
      );
      const rows = (JSON.parse((await page.locator('#jspsych-data').textContent())!) as Row[]).filter(
        (r) => r.trial_type === 'emoface-trial',
      );
      expect(rows).toHaveLength(7); // the practice trial and six real ones

      const exp = await exportAll(server.url);
      expect(exp.results).toHaveLength(1);
      const doc = exp.results[0]!;
      expect(validateResults(doc), JSON.stringify(validateResults.errors)).toBe(true);
      expect(doc.participant.id).toBe(PID);
      expect(doc.session.completedAt).not.toBeNull();
      // The study runner's orders for this participant.
      const planned = createResults({
        protocol: BUNDLED_PROTOCOLS.broekens2010!,
        participant: { id: PID },
        sessionId: 'x',
        startedAt: doc.session.startedAt,
      });
      expect(doc.session.labelOrder).toEqual(planned.session.labelOrder);
      expect(doc.session.trialOrder).toEqual(planned.session.trialOrder);
      // Every trial exactly once, each equal to the plugin's data.
      expect(doc.trials.map((t) => t.index)).toEqual([0, 1, 2, 3, 4, 5, 6]);
      expect(rows.map((r) => r.emoface_index)).toEqual([0, 1, 2, 3, 4, 5, 6]);
      for (const r of rows) {
        const { savedAt, ...t } = doc.trials[r.emoface_index]!;
        expect(typeof savedAt).toBe('string');
        expect(t).toEqual({
          index: r.emoface_index,
          practice: r.practice,
          conditionId: r.condition_id,
          condition: r.condition,
          expression: r.expression,
          ratings: r.ratings,
          naturalness: r.naturalness,
          nrShows: r.nr_shows,
          shows: r.shows,
          responseTimeMs: r.response_time_ms,
          labelOrder: r.label_order,
        });
        expect(Object.keys(t.ratings)).toEqual(planned.session.labelOrder);
      }
      expect(await sessions()).toEqual([
        expect.objectContaining({ participantId: PID, trials: 7, completedAt: doc.session.completedAt }),
      ]);
      expect(errors, errors.join('\n')).toEqual([]);
      await context.close();
    },
  );
});
