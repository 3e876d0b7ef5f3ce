/**
 * The study page served by the results server (`npm start`'s server, in process), taken by a
 * participant whose browser goes offline for part of the study and reloads: every trial reaches the
 * server exactly as saved in the browser, and neither page (study, viewer) breaks the server's CSP.
 */
import { cpSync, writeFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { startServer, type RunningServer } from '../../src/server/server.js';
import { DEFAULT_PROTOCOL, type Protocol } from '../../src/study/protocol.js';
import type { ResultsDocument } from '../../src/study/session.js';
import { ADMIN, tempDir } from '../../src/server/harness.js';
import { pgBinDir, startPgCluster } from '../../src/server/pg-cluster.js';
import { exportAll, testConfig } from '../server/helpers.js';
import { ROOT, resultsServerAndBrowser } from './results-server.js';

const root = ROOT;
const HAVE_PG = pgBinDir() !== undefined;
if (!HAVE_PG)
  console.warn(
    'study-server: PostgreSQL is not installed (apt-get install postgresql): its PostgreSQL flow is SKIPPED, not passed',
  );
const env = resultsServerAndBrowser('emoface-e2e-server-');

/** The paper's protocol cut to two conditions × three expressions and one practice face (7 trials). */
const SHORT: Protocol = {
  ...DEFAULT_PROTOCOL,
  id: 'e2e-server',
  conditions: DEFAULT_PROTOCOL.conditions.slice(0, 2),
  expressions: DEFAULT_PROTOCOL.expressions.slice(0, 3),
};
const PID = 'e2e-server-participant';
const KEY = `emoface:study:${SHORT.id}:${PID}`;

/** Errors that going offline causes by design. */
const OFFLINE_NOISE = /ERR_INTERNET_DISCONNECTED|Failed to load resource|Failed to fetch|NetworkError/;

/** Records console errors, page errors and CSP violations of a page. */
function watch(page: Page): { errors: string[]; csp: string[] } {
  const errors: string[] = [];
  const csp: string[] = [];
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    if (/Content Security Policy/.test(m.text())) csp.push(m.text());
    else if (!OFFLINE_NOISE.test(m.text())) errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  return { errors, csp };
}

async function currentIndex(page: Page): Promise<number> {
  return Number(await page.locator('.trial-screen').getAttribute('data-trial-index'));
}

/** Rates every item of the current trial (labels, then naturalness) and submits it with the space bar. */
async function rate(page: Page, i: number): Promise<void> {
  await expect.poll(() => currentIndex(page).catch(() => -1)).toBe(i);
  const digits = '1234543212' + String((i % 5) + 1);
  await page.evaluate((d) => {
    const groups = [...document.querySelectorAll<HTMLElement>('[role=radiogroup]')];
    groups.forEach((g, k) => g.querySelector<HTMLInputElement>(`input[value="${d[k]}"]`)!.click());
  }, digits);
  await page.keyboard.press('Space');
  await expect.poll(() => currentIndex(page).catch(() => 99)).not.toBe(i);
}

async function storedTrials(base: string): Promise<number> {
  const exp = await exportAll(base);
  return exp.results.reduce((n, d) => n + d.trials.length, 0);
}

/**
 * The study through `on`: online for two trials, offline for three (queued in the browser), online
 * again (the queue drains), a reload, the last trial; the server's export equals the browser's document.
 */
async function offlineAndReload(on: RunningServer): Promise<void> {
  // context.route does not see a service worker's requests: this runs without one (the next test has it).
  const context = await env.browser.newContext({
    viewport: { width: 1024, height: 768 },
    serviceWorkers: 'block',
  });
  const page = await context.newPage();
  const seen = watch(page);
  const stored = () => storedTrials(on.url);
  const protocolUrl = `${on.url}/e2e-protocol.json`;
  await context.route(protocolUrl, (route) => route.fulfill({ json: SHORT }));
  const url = `${on.url}/study.html?participant=${PID}&protocol=${encodeURIComponent(protocolUrl)}&STUDY_ID=e2e`;
  await page.goto(url);

  await page.getByRole('checkbox', { name: 'I agree to take part' }).check();
  await page.getByRole('button', { name: 'Continue' }).click();
  await page.getByLabel('Age').fill('31');
  await page.getByLabel('Gender').fill('non-binary');
  await page.getByLabel('Cultural background').fill('Dutch');
  await page.getByRole('button', { name: 'Continue' }).click();
  await page.getByRole('heading', { name: 'Instructions' }).waitFor();
  await page.getByRole('button', { name: 'Continue' }).click();
  await page.getByRole('img', { name: 'Stimulus' }).waitFor();

  // Online: the session and the first two trials reach the server.
  await rate(page, 0);
  await rate(page, 1);
  await expect.poll(stored, { timeout: 20_000 }).toBe(2);

  // Offline for three trials: they stay queued in the browser.
  await context.setOffline(true);
  for (const i of [2, 3, 4]) await rate(page, i);
  expect(await stored()).toBe(2);
  const queue = JSON.parse(
    (await page.evaluate((k) => localStorage.getItem(`emoface:upload:${k}`), `${SHORT.id}:${PID}`))!,
  ) as { trials: Record<string, unknown> };
  expect(Object.keys(queue.trials).sort()).toEqual(['2', '3', '4']);

  // Back online: the queue drains without waiting for the backoff (the "online" event).
  await context.setOffline(false);
  await expect.poll(stored, { timeout: 20_000 }).toBe(5);

  // One more trial, then a reload; the study resumes at the next trial.
  await rate(page, 5);
  await page.reload();
  await page.getByRole('img', { name: 'Stimulus' }).waitFor();
  await rate(page, 6);

  await page.getByRole('heading', { name: 'Thank you' }).waitFor();
  await expect
    .poll(() => page.locator('.save-status').textContent(), { timeout: 30_000 })
    .toBe('Your answers have been saved on the server.');

  const local = JSON.parse((await page.evaluate((k) => localStorage.getItem(k), KEY))!) as ResultsDocument;
  expect(local.trials).toHaveLength(7);
  const exp = await exportAll(on.url);
  expect(exp.results).toHaveLength(1);
  expect(exp.results[0]).toEqual(local);
  const list = await fetch(`${on.url}/api/admin/sessions`, {
    headers: { authorization: `Bearer ${ADMIN}` },
  });
  expect(((await list.json()) as { sessions: { trials: number }[] }).sessions[0]!.trials).toBe(7);

  expect(seen.csp, seen.csp.join('\n')).toEqual([]);
  expect(seen.errors, seen.errors.join('\n')).toEqual([]);
  await context.close();
}

describe('the study against the results server', () => {
  it(
    'loses nothing when the browser is offline for part of the study and reloads',
    { timeout: 300_000 },
    () => offlineAndReload(env.server),
  );

  // The server's tests run on both stores (vitest.config.ts); of the browser's, this one flow runs on
  // PostgreSQL too (a throwaway cluster; as long as the SQLite run, 1–1.5 min): it crosses every write route the study
  // page uses, resends included. Without PostgreSQL it is skipped, never passed.
  it.skipIf(!HAVE_PG)(
    'the same on PostgreSQL: loses nothing when the browser is offline for part of the study and reloads',
    { timeout: 300_000 },
    async () => {
      const cluster = await startPgCluster();
      const data = tempDir('emoface-e2e-server-pg-');
      try {
        const config = testConfig(data.dir, {
          distDir: `${root}dist`,
          databaseUrl: await cluster.createDatabase(),
        });
        const pgServer = await startServer(config, () => undefined);
        try {
          expect(pgServer.storeKind).toBe('postgres');
          await offlineAndReload(pgServer);
        } finally {
          await pgServer.close();
        }
      } finally {
        cluster.stop();
        data.cleanup();
      }
    },
  );

  it(
    'a session starts at consent; losing the network at trial 5 and reloading offline (service worker) loses nothing and stores every trial once',
    { timeout: 300_000 },
    async () => {
      // The server serves a copy of dist/ with the protocol as a real file, so the service worker caches it too.
      const site = tempDir('emoface-e2e-offline-');
      cpSync(`${root}dist`, site.dir, { recursive: true });
      writeFileSync(`${site.dir}/e2e-offline.json`, JSON.stringify({ ...SHORT, id: 'e2e-offline' }));
      const data = tempDir('emoface-e2e-offline-data-');
      const config = testConfig(data.dir, { distDir: site.dir });
      let live: RunningServer | null = await startServer(config, () => undefined);
      const port = live.port;
      const base = live.url;
      const pid = 'e2e-offline-participant';
      const context = await env.browser.newContext({ viewport: { width: 1024, height: 768 } });
      const page = await context.newPage();
      const seen = watch(page);
      const admin = async () => {
        const r = await fetch(`${base}/api/admin/sessions`, {
          headers: { authorization: `Bearer ${ADMIN}` },
        });
        return ((await r.json()) as { sessions: { trials: number; participantId: string }[] }).sessions;
      };
      const stored = async () => (await exportAll(base)).results.reduce((n, d) => n + d.trials.length, 0);
      try {
        await page.goto(`${base}/study.html?participant=${pid}&protocol=/e2e-offline.json`);
        await page.getByRole('checkbox', { name: 'I agree to take part' }).check();
        await page.getByRole('button', { name: 'Continue' }).click();
        // Consent given: the session is on the server before the form and the first trial (dropout counts).
        await expect
          .poll(admin, { timeout: 20_000 })
          .toEqual([expect.objectContaining({ participantId: pid, trials: 0 })]);
        await page.getByLabel('Age').fill('44');
        await page.getByLabel('Gender').fill('female');
        await page.getByLabel('Cultural background').fill('Chilean');
        await page.getByRole('button', { name: 'Continue' }).click();
        await page.getByRole('button', { name: 'Continue' }).click();
        await page.getByRole('img', { name: 'Stimulus' }).waitFor();
        await expect
          .poll(() => page.evaluate(() => navigator.serviceWorker.controller !== null), { timeout: 30_000 })
          .toBe(true);
        for (const i of [0, 1, 2, 3, 4]) await rate(page, i);
        await expect.poll(stored, { timeout: 20_000 }).toBe(5);
        await page.waitForTimeout(4000); // the page reports its files to the worker every 3 s

        // The network is lost at trial 5: the browser is offline and the server is down too.
        await context.setOffline(true);
        await live.close();
        live = null;
        await rate(page, 5);
        await page.reload(); // from the service worker's cache
        await page.getByRole('img', { name: 'Stimulus' }).waitFor({ timeout: 60_000 });
        await rate(page, 6);
        await page.getByRole('heading', { name: 'Thank you' }).waitFor();
        await expect
          .poll(() => page.locator('.save-status').textContent(), { timeout: 30_000 })
          .toMatch(/^Not yet saved on the server/);
        expect(
          await page
            .locator('.completion')
            .isVisible()
            .catch(() => false),
        ).toBe(false);

        // Reconnect: the queue drains; the thank-you screen says so.
        live = await startServer({ ...config, port }, () => undefined);
        await context.setOffline(false);
        await expect
          .poll(() => page.locator('.save-status').textContent(), { timeout: 90_000 })
          .toBe('Your answers have been saved on the server.');
        const local = JSON.parse(
          (await page.evaluate((k) => localStorage.getItem(k), `emoface:study:e2e-offline:${pid}`))!,
        ) as ResultsDocument;
        const exp = await exportAll(base);
        expect(exp.results).toHaveLength(1);
        expect(exp.results[0]!.trials.map((t) => t.index)).toEqual([0, 1, 2, 3, 4, 5, 6]);
        expect(exp.results[0]).toEqual(local);
        expect(await admin()).toEqual([expect.objectContaining({ participantId: pid, trials: 7 })]);
        expect(seen.csp, seen.csp.join('\n')).toEqual([]);
        expect(seen.errors, seen.errors.join('\n')).toEqual([]);
      } finally {
        await context.close();
        await live?.close();
        site.cleanup();
        data.cleanup();
      }
    },
  );

  it('the viewer shows a head under the server’s CSP', { timeout: 120_000 }, async () => {
    const page = await env.browser.newPage({ viewport: { width: 1024, height: 768 } });
    const seen = watch(page);
    const res = await page.goto(`${env.server.url}/`);
    expect(res?.headers()['content-security-policy']).toContain("default-src 'self'");
    await expect
      .poll(
        () =>
          page.evaluate(() => {
            const c = document.querySelector('canvas');
            return c !== null && c.width > 0;
          }),
        { timeout: 60_000 },
      )
      .toBe(true);
    await page.waitForTimeout(2000);
    expect(seen.csp, seen.csp.join('\n')).toEqual([]);
    expect(seen.errors, seen.errors.join('\n')).toEqual([]);
    await page.close();
  });
});
