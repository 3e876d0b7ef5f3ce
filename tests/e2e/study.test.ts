import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { validateResults } from '../../src/generated/validators.js';
import { formatSchemaErrors } from '../../src/study/schema-errors.js';
import type { ResultsDocument } from '../../src/study/session.js';
import { collectErrors, launch, serveDist } from './browser.js';
import { catalogueJson, identityProtocol } from '../fixtures/sampled-protocol.js';

let server: Awaited<ReturnType<typeof serveDist>>;
let browser: Browser;

beforeAll(async () => {
  server = await serveDist();
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
  await server?.close();
});

const PID = 'e2e-participant-1';
const KEY = `emoface:study:broekens2010:${PID}`;

async function rateByKeys(page: Page, digits: string) {
  await page.getByRole('radiogroup').first().getByRole('radio').first().focus();
  for (const d of digits) await page.keyboard.press(d);
}

/** Clicks the radios of every item in display order (one round trip; keyboard and mouse are tested elsewhere). */
async function rateByClicks(page: Page, digits: string) {
  await page.evaluate((d) => {
    const groups = [...document.querySelectorAll<HTMLElement>('[role=radiogroup]')];
    groups.forEach((g, k) => g.querySelector<HTMLInputElement>(`input[value="${d[k]}"]`)!.click());
  }, digits);
}

async function currentIndex(page: Page): Promise<number> {
  return Number(await page.locator('.trial-screen').getAttribute('data-trial-index'));
}

describe('the study, taken as a participant would', () => {
  it(
    'completes the default protocol with replays and a reload mid-way, and leaves a valid document',
    { timeout: 480_000 },
    async () => {
      // The paper's minimum window; smaller canvases keep SwiftShader fast.
      const page = await browser.newPage({ viewport: { width: 1024, height: 768 } });
      const errors = collectErrors(page);
      await page.goto(`${server.url}/study.html?participant=${PID}&PROLIFIC_PID=${PID}&STUDY_ID=s1`);

      // 1. Consent: Continue is disabled until the box is ticked.
      const cont = page.getByRole('button', { name: 'Continue' });
      await expect.poll(() => cont.isDisabled()).toBe(true);
      await page.getByRole('checkbox', { name: 'I agree to take part' }).check();
      await cont.click();
      // 2. Participant form.
      await page.getByRole('button', { name: 'Continue' }).click();
      await expect
        .poll(() => page.locator('.form-error').textContent())
        .toMatch(/Age must be a whole number/);
      await page.getByLabel('Age').fill('27');
      await page.getByLabel('Gender').fill('female');
      await page.getByLabel('Cultural background').fill('Dutch');
      await page.getByRole('button', { name: 'Continue' }).click();
      // 3. Screen check passes at 1024×768; 4. instructions.
      await page.getByRole('heading', { name: 'Instructions' }).waitFor();
      await page.getByRole('button', { name: 'Continue' }).click();

      const stimulus = page.getByRole('img', { name: 'Stimulus' });
      await stimulus.waitFor();
      // Practice trial: space without ratings highlights the missing items.
      expect(await currentIndex(page)).toBe(0);
      await page.keyboard.press('Space');
      expect(await page.locator('.rating-item.missing').count()).toBe(11);
      expect(await currentIndex(page)).toBe(0);
      // Click ratings with the mouse on the practice trial.
      for (const group of await page.getByRole('radiogroup').all())
        await group.getByRole('radio', { name: '2' }).check();
      await page.keyboard.press('Space');
      await expect.poll(() => currentIndex(page)).toBe(1);

      const replays = new Map<number, number>();
      const rateTrial = async (i: number) => {
        const extra = i % 7 === 0 ? 2 : i % 5 === 0 ? 1 : 0;
        for (let k = 0; k < extra; k++) await stimulus.click({ button: 'right' });
        replays.set(i, extra);
        const digits = '1234543212' + String((i % 5) + 1);
        if (i % 6 === 0) await rateByKeys(page, digits);
        else await rateByClicks(page, digits);
        await page.keyboard.press('Space');
        await expect
          .poll(() =>
            page
              .locator('.trial-screen')
              .getAttribute('data-trial-index')
              .then(Number)
              .catch(() => 99),
          )
          .not.toBe(i);
      };

      const t0 = Date.now();
      for (let i = 1; i <= 30; i++) {
        await rateTrial(i);
        if (i % 10 === 0) console.log(`trial ${i} at ${Date.now() - t0} ms`);
      }
      // Reload mid-way: the study resumes at the next trial, nothing lost or duplicated.
      const before = JSON.parse(
        (await page.evaluate((k) => localStorage.getItem(k), KEY))!,
      ) as ResultsDocument;
      expect(before.trials).toHaveLength(31);
      await page.reload();
      await stimulus.waitFor();
      expect(await currentIndex(page)).toBe(31);
      for (let i = 31; i <= 60; i++) await rateTrial(i);

      await page.getByRole('heading', { name: 'Thank you' }).waitFor();
      expect(await page.locator('.completion-code').textContent()).toBe('EMOFACE');

      const doc = JSON.parse((await page.evaluate((k) => localStorage.getItem(k), KEY))!) as ResultsDocument;
      const valid = validateResults(doc);
      expect(formatSchemaErrors(validateResults.errors)).toEqual([]);
      expect(valid).toBe(true);
      expect(doc.trials).toHaveLength(61);
      expect(doc.trials[0]!.practice).toBe(true);
      const real = doc.trials.filter((t) => !t.practice);
      expect(real).toHaveLength(60);
      expect(new Set(real.map((t) => `${t.conditionId}/${t.expression}`)).size).toBe(60);
      expect(real.map((t) => ({ conditionId: t.conditionId, expression: t.expression }))).toEqual(
        doc.session.trialOrder,
      );
      for (const t of doc.trials) {
        expect(t.labelOrder).toEqual(doc.session.labelOrder);
        expect(Object.keys(t.ratings)).toEqual(doc.session.labelOrder);
        expect(t.nrShows).toBe(t.shows.length);
        if (!t.practice) expect(t.nrShows, `trial ${t.index}`).toBe(1 + replays.get(t.index)!);
      }
      expect(doc.trials[7]!.shows.map((s) => s.trigger)).toEqual(['auto', 'replay', 'replay']);
      // Number keys recorded in display order; the last digit is naturalness.
      const t12 = doc.trials[12]!;
      expect(doc.session.labelOrder.map((l) => t12.ratings[l])).toEqual([1, 2, 3, 4, 5, 4, 3, 2, 1, 2]);
      expect(t12.naturalness).toBe((12 % 5) + 1);
      expect(doc.participant).toMatchObject({ id: PID, age: 27, gender: 'female', culture: 'Dutch' });
      expect(doc.participant.urlParams).toMatchObject({ PROLIFIC_PID: PID, STUDY_ID: 's1' });
      expect(doc.session.completedAt).not.toBeNull();
      expect(doc.session.webglRenderer).toBeTruthy();
      // Shows that ran to the end carry measured timing from rAF timestamps.
      const complete = doc.trials.flatMap((t) => t.shows).filter((s) => !s.interrupted);
      expect(complete.length).toBeGreaterThan(0);
      for (const s of complete) {
        // The first frame showing "done" comes at least 1 s (onset + hold + decay) after the first frame.
        expect(s.totalMs).toBeGreaterThanOrEqual(999.9);
        expect(s.frames).toBeGreaterThanOrEqual(2);
        expect(s.refreshHz).toBeGreaterThan(0);
      }
      expect(errors, errors.join('\n')).toEqual([]);
      await page.close();
    },
  );

  it('a small window gets a clear message and continues once it is large enough', async () => {
    const page = await browser.newPage({ viewport: { width: 800, height: 600 } });
    await page.goto(`${server.url}/study.html?participant=e2e-small`);
    await page.getByRole('checkbox', { name: 'I agree to take part' }).check();
    await page.getByRole('button', { name: 'Continue' }).click();
    await page.getByLabel('Age').fill('40');
    await page.getByLabel('Gender').fill('male');
    await page.getByLabel('Cultural background').fill('Chinese');
    await page.getByRole('button', { name: 'Continue' }).click();
    await page.getByRole('heading', { name: 'Window too small' }).waitFor();
    expect(await page.getByRole('alert').textContent()).toMatch(
      /at least 1024 × 768 pixels; yours is 800 × 600/,
    );
    await page.setViewportSize({ width: 1100, height: 800 });
    await page.getByRole('heading', { name: 'Instructions' }).waitFor();
    await page.close();
  });

  it('an invalid protocol shows the readable list of problems', async () => {
    // page.route does not see a service worker's requests, and the study page installs one.
    const context = await browser.newContext({
      viewport: { width: 1280, height: 800 },
      serviceWorkers: 'block',
    });
    const page = await context.newPage();
    await page.route('**/bad-protocol.json', (route) =>
      route.fulfill({ json: { schemaVersion: 'emoface-protocol/1', id: 'x' } }),
    );
    await page.goto(
      `${server.url}/study.html?protocol=${encodeURIComponent(`${server.url}/bad-protocol.json`)}`,
    );
    const alert = page.getByRole('alert');
    await alert.waitFor();
    expect(await alert.textContent()).toMatch(/missing required "version"/);
    await context.close();
  });

  /** A page that serves `protocol` as /sampled.json and the fixture catalogue as heads/heads.json. */
  async function sampledPage(protocol: unknown) {
    const context = await browser.newContext({
      viewport: { width: 1024, height: 768 },
      serviceWorkers: 'block',
    });
    const page = await context.newPage();
    const requested: string[] = [];
    page.on('request', (r) => requested.push(new URL(r.url()).pathname));
    await page.route('**/sampled.json', (route) => route.fulfill({ json: protocol }));
    await page.route('**/heads/heads.json', (route) => route.fulfill({ json: catalogueJson }));
    return { context, page, requested };
  }

  it(
    'a protocol whose heads sample the catalogue records each trial’s head id, sex, age and ancestry',
    { timeout: 240_000 },
    async () => {
      const base = identityProtocol();
      const protocol = {
        ...base,
        id: 'sampled',
        expressions: ['joy', 'sad'],
        conditions: base.conditions.filter((c) => c.id === 7 || c.id === 9),
        practice: [],
      };
      const { context, page, requested } = await sampledPage(protocol);
      const errors = collectErrors(page);
      await page.goto(
        `${server.url}/study.html?participant=s-1&seed=3&protocol=${encodeURIComponent(`${server.url}/sampled.json`)}`,
      );
      await page.getByRole('checkbox', { name: 'I agree to take part' }).check();
      await page.getByRole('button', { name: 'Continue' }).click();
      await page.getByLabel('Age').fill('30');
      await page.getByLabel('Gender').fill('male');
      await page.getByLabel('Cultural background').fill('Kenyan');
      await page.getByRole('button', { name: 'Continue' }).click();
      await page.getByRole('heading', { name: 'Instructions' }).waitFor();
      await page.getByRole('button', { name: 'Continue' }).click();
      await page.getByRole('img', { name: 'Stimulus' }).waitFor();
      for (let i = 0; i < 4; i++) {
        await expect.poll(() => currentIndex(page)).toBe(i);
        await rateByClicks(page, '12345432123');
        await page.keyboard.press('Space');
      }
      await page.getByRole('heading', { name: 'Thank you' }).waitFor();
      const doc = JSON.parse(
        (await page.evaluate(() => localStorage.getItem('emoface:study:sampled:s-1')))!,
      ) as ResultsDocument;
      expect(validateResults(doc), formatSchemaErrors(validateResults.errors).join('\n')).toBe(true);
      expect(doc.session.headSamples!.adults!.squareRow).toBe(3);
      expect(doc.session.headSamples!.pair!.squareRow).toBe(3);
      // Seed 3: row 3 of the 6 adults' square starts with male-old-asian; row 3 of the pair's (its mirror) with male-young-african.
      const ids = new Map(doc.trials.map((t) => [t.conditionId, t.identity]));
      expect(ids.get(7)).toEqual({ id: 'male-old-asian', sex: 'male', age: 'old', ancestry: 'asian' });
      expect(ids.get(9)).toEqual({
        id: 'male-young-african',
        sex: 'male',
        age: 'young',
        ancestry: 'african',
      });
      expect(doc.trials.map((t) => t.condition.head).sort()).toEqual(['adults', 'adults', 'pair', 'pair']);
      // Only the file of the heads this participant sees is fetched.
      expect(requested.filter((p) => p.endsWith('.glb'))).toEqual(['/heads/male.glb']);
      expect(errors, errors.join('\n')).toEqual([]);
      await context.close();
    },
  );

  it('a query that matches no catalogue head is named on the protocol error screen', async () => {
    const { context, page } = await sampledPage({
      ...identityProtocol(),
      heads: { ...identityProtocol().heads, adults: { age: 'child' } },
    });
    await page.goto(`${server.url}/study.html?protocol=${encodeURIComponent(`${server.url}/sampled.json`)}`);
    const alert = page.getByRole('alert');
    await alert.waitFor();
    expect(await alert.textContent()).toMatch(
      /heads\.adults: the query \{"age":"child"\} matches none of the catalogue's 6 heads/,
    );
    await context.close();
  });
});
