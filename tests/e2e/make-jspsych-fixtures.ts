/**
 * Writes analysis/tests/fixtures/jspsych/: data produced by examples/jspsych.html in Chromium with real
 * jsPsych 8, for the analysis tests. `npx tsx tests/e2e/make-jspsych-fixtures.ts` (about a minute).
 *  - keyboard.json / keyboard.csv: one participant who completed the practice and two trials by keyboard
 *    (jsPsych's .json() and .csv());
 *  - jatos-results.txt: a JATOS result-data export (one component result per line) of three participants
 *    simulated in full (all 60 trials; `?simulate=data-only`).
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { launch, serveDist } from './browser.js';

const out = new URL('../../analysis/tests/fixtures/jspsych/', import.meta.url).pathname;
mkdirSync(out, { recursive: true });
const server = await serveDist();
const browser = await launch();

const finished = async (page: Page) => {
  await page.waitForSelector('body[data-state=done]', { timeout: 240_000 });
  // One function per call: tsx would wrap a named inner function in a helper the page lacks.
  const read = (id: string) =>
    page.evaluate(
      async (sel) => (await fetch(document.querySelector<HTMLAnchorElement>(sel)!.href)).text(),
      id,
    );
  return { json: await read('#download-json'), csv: await read('#download-csv') };
};

try {
  const page = await browser.newPage({ viewport: { width: 1100, height: 800 } });
  await page.goto(`${server.url}/examples/jspsych.html?participant=jspsych-kb-1&trials=2`);
  await page.getByRole('checkbox', { name: 'I agree to take part' }).waitFor();
  await page.keyboard.press('Tab');
  await page.keyboard.press('Space');
  await page.keyboard.press('Tab');
  await page.keyboard.press('Enter');
  await page.getByRole('heading', { name: 'Instructions' }).waitFor();
  await page.keyboard.press('ArrowRight');
  for (const digits of ['32145234512', '12345432125', '55443322114']) {
    await page.getByRole('img', { name: 'Stimulus' }).waitFor();
    for (const d of digits) await page.keyboard.press(d);
    await page.keyboard.press('Space');
    await page.waitForTimeout(300);
  }
  const kb = await finished(page);
  writeFileSync(`${out}keyboard.json`, kb.json);
  writeFileSync(`${out}keyboard.csv`, kb.csv);
  await page.close();

  const lines: string[] = [];
  for (const id of ['jspsych-sim-1', 'jspsych-sim-2', 'jspsych-sim-3']) {
    const p = await browser.newPage();
    await p.goto(`${server.url}/examples/jspsych.html?participant=${id}&simulate=data-only&trials=60`);
    lines.push((await finished(p)).json);
    await p.close();
  }
  writeFileSync(`${out}jatos-results.txt`, lines.join('\n') + '\n');
} finally {
  await browser.close();
  await server.close();
}
