/**
 * §1 Stimulus timing: each of the ten expressions played 20 times in headless Chromium inside the
 * study's own trial component (src/study/player.ts, on bench/timing.html). From the rAF timestamps and
 * the intensities applied to the head, the on-screen onset, hold, decay and total durations are measured
 * against the protocol's timing: a phase lasts from the first frame showing it to the first frame showing
 * the next (onset: rising; hold: at the gain; decay: falling; end: back at 0).
 */
import type { Page } from 'playwright-core';
import { envelope } from '../src/engine/index.js';
import type { BenchShow } from './timing-page.js';
import { launch, serveBenchPages } from './lib/browser.js';
import type { Figure } from './lib/figures.js';
import type { BenchOptions } from './lib/context.js';
import { mean, median, sd } from './lib/stats.js';

const PHASES = ['onset', 'hold', 'decay', 'total'] as const;
type Phase = (typeof PHASES)[number];

interface BenchApi {
  run(expressions: readonly string[], reps: number): Promise<BenchShow[]>;
  gpu(): string;
  protocol: { expressions: string[]; timing: { onset: number; hold: number; decay: number }; gain: number };
}

/** Phase durations (ms) of one show from its applied intensities; null when a phase was never seen. */
export function phasesOf(show: BenchShow, gain: number): Record<Phase, number> | null {
  const f = show.frames;
  const eps = 1e-9 * gain;
  const t0 = f[0]?.ts;
  const iHold = f.findIndex((x) => Math.abs(x.k - gain) <= eps);
  if (t0 === undefined || iHold < 0) return null;
  const iDecay = f.findIndex((x, i) => i > iHold && x.k < gain - eps);
  const iEnd = f.findIndex((x, i) => i > iDecay && iDecay >= 0 && Math.abs(x.k) <= eps);
  if (iDecay < 0 || iEnd < 0) return null;
  const [hold, decay, end] = [f[iHold]!.ts, f[iDecay]!.ts, f[iEnd]!.ts];
  return { onset: hold - t0, hold: decay - hold, decay: end - decay, total: end - t0 };
}

/**
 * How many frames of a show drew the envelope at their own rAF timestamp (applied intensity =
 * gain × envelope((ts − ts₀) / 1000), within 1e-9 of the gain). Where all do, the player follows the rAF
 * clock exactly and every timing error is in the frames the browser delivered.
 */
export function framesOnClock(
  show: BenchShow,
  gain: number,
  spec: { onset: number; hold: number; decay: number },
): { ok: number; of: number } {
  const t0 = show.frames[0]?.ts ?? 0;
  const ok = show.frames.filter(
    (f) => Math.abs(f.k - envelope((f.ts - t0) / 1000, gain, spec)) <= 1e-9 * gain,
  ).length;
  return { ok, of: show.frames.length };
}

export async function benchTiming(o: BenchOptions): Promise<Figure[]> {
  const reps = o.quick ? 2 : 20;
  const server = await serveBenchPages({ timing: 'bench/timing.html' });
  const browser = await launch();
  try {
    o.facts.chromiumHeadless = browser.version();
    const page: Page = await browser.newPage({
      viewport: { width: 1024, height: 768 },
      deviceScaleFactor: 1,
    });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    await page.goto(`${server.url}/bench/timing.html`);
    await page.waitForSelector('body[data-ready=true]', { timeout: 60_000 });
    const api = 'window.emofaceBench';
    const proto = await page.evaluate<BenchApi['protocol']>(`${api}.protocol`);
    o.facts.webglRenderer = await page.evaluate<string>(`${api}.gpu()`);
    // Warm-up: one show of each expression (shader compilation, JIT), not measured.
    await page.evaluate(([e]) => (window as unknown as { emofaceBench: BenchApi }).emofaceBench.run(e, 1), [
      proto.expressions,
    ] as const);
    const shows = await page.evaluate(
      ([e, n]) => (window as unknown as { emofaceBench: BenchApi }).emofaceBench.run(e, n),
      [proto.expressions, reps] as const,
    );
    if (errors.length) throw new Error(`the bench page reported: ${errors.join('; ')}`);

    const intervals = shows.flatMap((s) => s.frames.slice(1).map((f, i) => f.ts - s.frames[i]!.ts));
    const frameMs = median(intervals);
    const spec: Record<Phase, number> = {
      onset: proto.timing.onset * 1000,
      hold: proto.timing.hold * 1000,
      decay: proto.timing.decay * 1000,
      total: (proto.timing.onset + proto.timing.hold + proto.timing.decay) * 1000,
    };
    const measured = shows.map((s) => phasesOf(s, proto.gain));
    const complete = measured.filter((m): m is Record<Phase, number> => m !== null);
    const dropped = shows.reduce((s, x) => s + (x.record.droppedFrames ?? 0), 0);
    const recordOk = shows.filter((s) => s.record.timingOk).length;
    const agree = shows.filter((s, i) => {
      const m = measured[i];
      return m && PHASES.every((p) => Math.abs((s.record[`${p}Ms`] ?? NaN) - m[p]) < 1e-6);
    }).length;
    const figures: Figure[] = [
      {
        id: 'timing.refreshHz',
        section: '1 timing',
        label: 'refresh estimate (median rAF interval)',
        value: 1000 / frameMs,
        unit: 'Hz',
        detail: `${shows.length} shows, ${intervals.length} frame intervals: median ${frameMs.toFixed(3)} ms, SD ${sd(intervals).toFixed(3)} ms, max ${Math.max(...intervals).toFixed(2)} ms; ${dropped} dropped frames (player's count); headless Chromium's rAF runs on a virtual ~60 Hz clock, not a display`,
        digits: 2,
      },
      {
        id: 'timing.showsComplete',
        section: '1 timing',
        label: `shows measured (${proto.expressions.length} expressions × ${reps})`,
        value: (100 * complete.length) / shows.length,
        unit: '%',
        goal: { op: '>=', value: 100 },
        detail: `${complete.length} of ${shows.length}; the player's own records: timingOk in ${recordOk} of ${shows.length}; its phase durations equal the ones from the intensities in ${agree}`,
        digits: 1,
      },
    ];
    const onClock = shows.map((x) => framesOnClock(x, proto.gain, proto.timing));
    const okFrames = onClock.reduce((a, b) => a + b.ok, 0);
    const allFrames = onClock.reduce((a, b) => a + b.of, 0);
    figures.push({
      id: 'timing.framesOnClock',
      section: '1 timing',
      label: 'frames showing the envelope at their own rAF timestamp',
      value: (100 * okFrames) / allFrames,
      unit: '%',
      goal: { op: '>=', value: 100 },
      detail: `${okFrames} of ${allFrames} frames: at 100 % the player follows the rAF clock exactly, and every timing error above is in the frames the browser delivered`,
      digits: 1,
    });
    for (const p of PHASES) {
      const err = complete.map((m) => m[p] - spec[p]);
      const maxAbs = Math.max(...err.map(Math.abs));
      figures.push({
        id: `timing.${p}.maxErrorFrames`,
        section: '1 timing',
        label: `${p} (spec ${spec[p]} ms): max |error|`,
        value: maxAbs / frameMs,
        unit: 'frames',
        goal: { op: '<=', value: 1 },
        detail: `error mean ${mean(err).toFixed(2)} ms (${(mean(err) / frameMs).toFixed(3)} frames), SD ${sd(err).toFixed(2)} ms (${(sd(err) / frameMs).toFixed(3)} frames), max |error| ${maxAbs.toFixed(2)} ms; measured mean ${mean(complete.map((m) => m[p])).toFixed(2)} ms`,
        digits: 2,
      });
    }
    const totals = complete.map((m) => m.total);
    figures.push({
      id: 'timing.total.sd',
      section: '1 timing',
      label: 'SD of the total duration',
      value: sd(totals),
      unit: 'ms',
      goal: { op: '<=', value: 1 },
      detail: `mean ${mean(totals).toFixed(2)} ms over ${totals.length} shows, range ${Math.min(...totals).toFixed(2)}–${Math.max(...totals).toFixed(2)} ms. For scale (Bridges et al. 2020): PsychoJS on Chrome 0.67 ms, jsPsych 5.1 ms`,
      digits: 2,
    });
    return figures;
  } finally {
    await browser.close();
    await server.close();
  }
}
