/**
 * The `emoface-trial` jsPsych 8 plugin in real Chromium with real jsPsych (examples/jspsych.html): the
 * same participant gets the same trials and the same data as in study.html; keyboard-only completion;
 * right-click replays; the accessible names; jsPsych's simulate() (visual and data-only).
 */
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { validateResults } from '../../src/generated/validators.js';
import type { EmofaceTrialData } from '../../src/jspsych/index.js';
import type { ResultsDocument } from '../../src/study/session.js';
import { collectErrors, launch, serveDist } from './browser.js';

let server: Awaited<ReturnType<typeof serveDist>>;
let browser: Browser;
beforeAll(async () => {
  server = await serveDist();
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
  await server?.close();
  rmSync(DATA_OUT, { recursive: true, force: true });
});

/** Where the data of the keyboard-only run is written (read back by the analysis below). */
const DATA_OUT = join(tmpdir(), `emoface-jspsych-e2e-${process.pid}/`);

type Row = Partial<EmofaceTrialData> & { trial_type: string; emoface_index?: number; [k: string]: unknown };

async function jspsychData(page: Page, timeout = 240_000): Promise<Row[]> {
  await page.waitForSelector('body[data-state=done]', { timeout });
  return JSON.parse((await page.locator('#jspsych-data').textContent())!) as Row[];
}

/** Rates the current emoface trial with number keys (the first item has focus) and presses Space. */
async function rateByKeys(page: Page, digits: string) {
  for (const d of digits) await page.keyboard.press(d);
  await page.keyboard.press('Space');
}

const PID = 'e2e-jspsych-1';
const DIGITS = ['32145234512', '12345432125'];

describe('emoface/jspsych in a jsPsych 8 experiment', () => {
  it(
    'keyboard only: consent, instructions and trials; the data equal study.html for the same participant and keys',
    { timeout: 300_000 },
    async () => {
      // jsPsych: only the keyboard.
      const page = await browser.newPage({ viewport: { width: 1100, height: 800 } });
      const errors = collectErrors(page);
      await page.goto(`${server.url}/examples/jspsych.html?participant=${PID}&trials=1`);
      const agree = page.getByRole('checkbox', { name: 'I agree to take part' });
      await agree.waitFor();
      await page.keyboard.press('Tab');
      expect(await agree.evaluate((el) => el === document.activeElement)).toBe(true);
      await page.keyboard.press('Space');
      await page.keyboard.press('Tab');
      await page.keyboard.press('Enter');
      await page.getByRole('heading', { name: 'Instructions' }).waitFor();
      await page.keyboard.press('ArrowRight');
      const stimulus = page.getByRole('img', { name: 'Stimulus' });
      await stimulus.waitFor();
      // Space before everything is rated marks the missing items and keeps the trial.
      await page.keyboard.press('Space');
      expect(await page.locator('.rating-item.missing').count()).toBe(11);
      expect(await page.getByRole('alert').textContent()).toBe('Please rate the highlighted items first.');
      await rateByKeys(page, DIGITS[0]!);
      await page.locator('.practice-flag[hidden]').waitFor({ state: 'attached' });
      await rateByKeys(page, DIGITS[1]!);
      const rows = await jspsychData(page);
      mkdirSync(DATA_OUT, { recursive: true });
      writeFileSync(`${DATA_OUT}keyboard.json`, JSON.stringify(rows));
      writeFileSync(
        `${DATA_OUT}keyboard.csv`,
        await page.evaluate(async () => {
          const href = document.querySelector<HTMLAnchorElement>('#download-csv')!.href;
          return (await fetch(href)).text();
        }),
      );
      expect(errors, errors.join('\n')).toEqual([]);
      await page.close();
      // The analysis reads this run's JSON and CSV (when its venv is set up; the committed fixtures of
      // analysis/tests/test_jspsych.py come from the same page: tests/e2e/make-jspsych-fixtures.ts).
      const python = new URL('../../analysis/.venv/bin/python', import.meta.url).pathname;
      if (existsSync(python))
        for (const f of ['keyboard.json', 'keyboard.csv'])
          expect(
            execFileSync(python, ['-m', 'emoface_analysis.cli', 'validate', '-q', `${DATA_OUT}${f}`], {
              cwd: new URL('../../analysis/', import.meta.url).pathname,
              encoding: 'utf8',
            }),
          ).toBe('1 valid results document(s)\n');

      // study.html: the same participant, the same keys.
      const study = await browser.newPage({ viewport: { width: 1100, height: 800 } });
      await study.goto(`${server.url}/study.html?participant=${PID}&upload=0`);
      await study.getByRole('checkbox', { name: 'I agree to take part' }).check();
      await study.getByRole('button', { name: 'Continue' }).click();
      await study.getByLabel('Age').fill('30');
      await study.getByLabel('Gender').fill('female');
      await study.getByLabel('Cultural background').fill('Dutch');
      await study.getByRole('button', { name: 'Continue' }).click();
      await study.getByRole('heading', { name: 'Instructions' }).waitFor();
      await study.getByRole('button', { name: 'Continue' }).click();
      await study.getByRole('img', { name: 'Stimulus' }).waitFor();
      const index = () => study.locator('.trial-screen').getAttribute('data-trial-index').then(Number);
      await rateByKeys(study, DIGITS[0]!);
      await expect.poll(index).toBe(1);
      await rateByKeys(study, DIGITS[1]!);
      await expect.poll(index).toBe(2);
      const doc = JSON.parse(
        (await study.evaluate((k) => localStorage.getItem(k), `emoface:study:broekens2010:${PID}`))!,
      ) as ResultsDocument;
      await study.close();
      expect(validateResults(doc)).toBe(true);

      const trials = rows.filter((r) => r.trial_type === 'emoface-trial');
      expect(rows.map((r) => r.trial_type)).toEqual([
        'survey-multi-select',
        'instructions',
        'emoface-trial',
        'emoface-trial',
      ]);
      expect(trials).toHaveLength(2);
      for (const [k, t] of trials.entries()) {
        const s = doc.trials[k]!;
        expect(t.emoface_index).toBe(s.index);
        expect(t.practice).toBe(s.practice);
        expect(t.condition_id).toBe(s.conditionId);
        expect(t.expression).toBe(s.expression);
        expect(t.condition).toEqual(s.condition);
        expect(t.head).toBe(s.condition.head);
        expect(t.label_order).toEqual(s.labelOrder);
        // Same values in the same key order (display order), from the same keys.
        expect(Object.entries(t.ratings!)).toEqual(Object.entries(s.ratings));
        expect(t.naturalness).toBe(s.naturalness);
        expect(t.nr_shows).toBe(s.nrShows);
        expect(t.shows!.map((x) => Object.keys(x).sort())).toEqual(s.shows.map((x) => Object.keys(x).sort()));
        expect(t.shows!.map((x) => x.trigger)).toEqual(s.shows.map((x) => x.trigger));
        expect(t.response_time_ms).toBeGreaterThan(0);
      }
      // The digits landed in display order; the last is naturalness.
      expect(Object.values(trials[1]!.ratings!)).toEqual([1, 2, 3, 4, 5, 4, 3, 2, 1, 2]);
      expect(trials[1]!.naturalness).toBe(5);
      // The practice is the protocol's; the real trial is the participant's first in the seeded order.
      expect(trials[0]).toMatchObject({ expression: 'surprised', condition_id: 1, practice: true });
      expect({ conditionId: trials[1]!.condition_id, expression: trials[1]!.expression }).toEqual(
        doc.session.trialOrder[0],
      );
    },
  );

  it('right-click replays; accessible names match study.html', { timeout: 180_000 }, async () => {
    const page = await browser.newPage({ viewport: { width: 1100, height: 800 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/examples/jspsych.html?participant=e2e-jspsych-2&trials=0`);
    await page.getByRole('checkbox', { name: 'I agree to take part' }).check();
    await page.getByRole('button', { name: 'Continue' }).click();
    await page.getByRole('button', { name: /Continue|Next/ }).click();
    const stimulus = page.getByRole('img', { name: 'Stimulus' });
    await stimulus.waitFor();
    const groups = await page
      .getByRole('radiogroup')
      .evaluateAll((gs) => gs.map((g) => g.getAttribute('aria-label')));
    expect([...groups].sort()).toEqual(
      [
        'joy',
        'sad',
        'angry',
        'surprised',
        'disgusted',
        'afraid',
        'enthusiastic',
        'furious',
        'frustrated',
        'evil',
        'naturalness',
      ].sort(),
    );
    expect(groups.at(-1)).toBe('naturalness');
    const radios = await page
      .getByRole('radiogroup', { name: 'naturalness' })
      .getByRole('radio')
      .evaluateAll((rs) => rs.map((r) => r.getAttribute('aria-label')));
    expect(radios).toEqual(['1', '2', '3', '4', '5']);
    // Styled like study.html (emoface/jspsych.css): the grey stage left of the rating panel.
    expect(await page.locator('.stage').evaluate((el) => getComputedStyle(el).backgroundColor)).toBe(
      'rgb(128, 128, 128)',
    );
    const [stage, panel] = await Promise.all(
      ['.stage', '.panel'].map((s) => page.locator(s).evaluate((el) => el.getBoundingClientRect().toJSON())),
    );
    expect(panel.left).toBeGreaterThanOrEqual(stage.right - 1);
    await page.waitForTimeout(1500); // the first show ends
    await stimulus.click({ button: 'right' });
    await page.getByRole('radiogroup').first().getByRole('radio').first().focus();
    await rateByKeys(page, '33333333333');
    const rows = await jspsychData(page);
    const t = rows.find((r) => r.trial_type === 'emoface-trial')!;
    expect(t.nr_shows).toBe(2);
    expect(t.shows!.map((s) => s.trigger)).toEqual(['auto', 'replay']);
    expect(t.shows![0]!.totalMs).toBeGreaterThanOrEqual(999.9); // ran to the end: measured from rAF
    expect(errors, errors.join('\n')).toEqual([]);
    await page.close();
  });

  it('simulate=1 runs the experiment by itself in the page (visual)', { timeout: 240_000 }, async () => {
    const page = await browser.newPage({ viewport: { width: 1100, height: 800 } });
    const errors = collectErrors(page);
    await page.goto(`${server.url}/examples/jspsych.html?participant=e2e-sim&simulate=1&trials=2`);
    const rows = await jspsychData(page);
    const trials = rows.filter((r) => r.trial_type === 'emoface-trial');
    expect(trials).toHaveLength(3);
    for (const t of trials) {
      expect(Object.keys(t.ratings!)).toEqual(t.label_order);
      expect(Object.values(t.ratings!).every((v) => Number.isInteger(v) && v >= 1 && v <= 5)).toBe(true);
      expect(t.nr_shows).toBe(t.shows!.length);
      expect(t.shows![0]!.frames).toBeGreaterThan(1); // really shown
    }
    expect(errors, errors.join('\n')).toEqual([]);
    await page.close();
  });

  it('simulate=data-only writes the declared data without drawing', async () => {
    const page = await browser.newPage();
    await page.goto(`${server.url}/examples/jspsych.html?participant=e2e-sim&simulate=data-only`);
    const rows = await jspsychData(page, 60_000);
    const trials = rows.filter((r) => r.trial_type === 'emoface-trial');
    expect(trials).toHaveLength(7); // practice + 6
    expect(trials.map((t) => t.emoface_index)).toEqual([0, 1, 2, 3, 4, 5, 6]);
    for (const t of trials) {
      expect(Object.keys(t.ratings!)).toEqual(t.label_order);
      expect(t.shows![0]).toMatchObject({ onsetMs: 400, holdMs: 300, decayMs: 300, timingOk: true });
    }
    expect(await page.getByRole('img', { name: 'Stimulus' }).count()).toBe(0);
    await page.close();
  });
});
