/**
 * A live strip chart of emotion intensities and mood over time, drawn on a 2D canvas.
 * Emotions are solid lines, mood dashed, one colour per expression.
 */

/** Colours per expression id (others get grey). */
export const EXPRESSION_COLOURS: Readonly<Record<string, string>> = Object.freeze({
  joy: '#f2b705',
  sad: '#2b6cb0',
  angry: '#d62828',
  surprised: '#8e44ad',
  disgusted: '#2f9e44',
  afraid: '#495057',
  enthusiastic: '#f08c00',
  furious: '#9c1c1c',
  frustrated: '#5f3dc4',
  evil: '#0b7285',
});

/** A strip chart over the last `window` seconds. */
export interface IntensityPlot {
  /** Adds a sample at model time t (s). */
  push(t: number, emotions: Readonly<Record<string, number>>, mood: Readonly<Record<string, number>>): void;
  /** Redraws. */
  draw(): void;
}

/** Creates the chart on a canvas. */
export function createIntensityPlot(
  canvas: HTMLCanvasElement,
  ids: readonly string[],
  windowSeconds = 10,
): IntensityPlot {
  const ctx = canvas.getContext('2d')!;
  const samples: { t: number; e: Float64Array; m: Float64Array }[] = [];
  return {
    push(t, emotions, mood) {
      samples.push({
        t,
        e: Float64Array.from(ids, (id) => emotions[id] ?? 0),
        m: Float64Array.from(ids, (id) => mood[id] ?? 0),
      });
      while (samples.length && samples[0]!.t < t - windowSeconds) samples.shift();
    },
    draw() {
      const dpr = window.devicePixelRatio || 1;
      const w = canvas.clientWidth;
      const h = canvas.clientHeight;
      if (canvas.width !== Math.round(w * dpr)) canvas.width = Math.round(w * dpr);
      if (canvas.height !== Math.round(h * dpr)) canvas.height = Math.round(h * dpr);
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.clearRect(0, 0, w, h);
      const left = 28;
      const bottom = h - 14;
      const top = 6;
      const max = Math.max(1, ...samples.flatMap((s) => [...s.e, ...s.m]));
      ctx.strokeStyle = '#ccc';
      ctx.fillStyle = '#555';
      ctx.font = '10px system-ui';
      ctx.lineWidth = 1;
      for (const v of [0, max / 2, max]) {
        const y = bottom - (v / max) * (bottom - top);
        ctx.beginPath();
        ctx.moveTo(left, y);
        ctx.lineTo(w, y);
        ctx.stroke();
        ctx.fillText(v.toFixed(1), 2, y + 3);
      }
      ctx.fillText(`last ${windowSeconds} s`, w - 50, h - 2);
      const last = samples[samples.length - 1];
      if (!last) return;
      const x = (t: number) => left + ((t - (last.t - windowSeconds)) / windowSeconds) * (w - left);
      const y = (v: number) => bottom - (v / max) * (bottom - top);
      ids.forEach((id, k) => {
        ctx.strokeStyle = EXPRESSION_COLOURS[id] ?? '#888';
        for (const [key, dash] of [
          ['e', []],
          ['m', [4, 3]],
        ] as const) {
          const series = samples.map((s) => s[key][k]!);
          if (series.every((v) => v === 0)) continue;
          ctx.setLineDash(dash);
          ctx.lineWidth = key === 'e' ? 2 : 1.5;
          ctx.beginPath();
          samples.forEach((s, i) =>
            i ? ctx.lineTo(x(s.t), y(series[i]!)) : ctx.moveTo(x(s.t), y(series[i]!)),
          );
          ctx.stroke();
        }
      });
      ctx.setLineDash([]);
    },
  };
}
