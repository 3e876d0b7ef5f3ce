/**
 * The confusion heat-map of `npm run -s observe`, drawn on a canvas in the observer page: one row per
 * stimulus expression, one column per observer label, the mean probability in each cell (target cells
 * outlined), and each row's quality on the right. Browser only.
 */

/** What the heat-map shows. */
export interface HeatmapData {
  readonly title: string;
  readonly labels: readonly string[];
  readonly expressions: readonly string[];
  /** Mean probability per row and label, 0–1. */
  readonly probabilities: readonly (readonly number[])[];
  /** Per row, the label indices that count as recognising it. */
  readonly targets: readonly (readonly number[])[];
  /** Per row, the recognition coefficient. */
  readonly quality: readonly number[];
}

const CELL_W = 88;
const CELL_H = 40;
const LEFT = 130;
const TOP = 86;
const RIGHT = 96;
const BOTTOM = 34;

/** White → dark blue for 0 → 1. */
function colour(p: number): string {
  const t = Math.min(1, Math.max(0, p));
  const mix = (a: number, b: number) => Math.round(a + (b - a) * t);
  return `rgb(${mix(255, 8)}, ${mix(255, 48)}, ${mix(255, 107)})`;
}

/** Draws the heat-map and returns it as a PNG data URL. */
export function drawHeatmap(d: HeatmapData): string {
  const canvas = document.createElement('canvas');
  canvas.width = LEFT + d.labels.length * CELL_W + RIGHT;
  canvas.height = TOP + d.expressions.length * CELL_H + BOTTOM;
  const ctx = canvas.getContext('2d')!;
  ctx.fillStyle = '#ffffff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = '#1b1b1b';
  ctx.textBaseline = 'middle';
  ctx.font = 'bold 17px sans-serif';
  ctx.textAlign = 'left';
  ctx.fillText(d.title, 12, 22);
  ctx.font = '14px sans-serif';
  ctx.fillText('stimulus ↓   observer label →', 12, 48);
  ctx.textAlign = 'center';
  ctx.font = 'bold 15px sans-serif';
  for (const [k, l] of d.labels.entries()) ctx.fillText(l, LEFT + (k + 0.5) * CELL_W, TOP - 14);
  ctx.fillText('quality', LEFT + d.labels.length * CELL_W + RIGHT / 2, TOP - 14);
  for (const [i, e] of d.expressions.entries()) {
    const y = TOP + i * CELL_H;
    ctx.textAlign = 'right';
    ctx.font = 'bold 15px sans-serif';
    ctx.fillStyle = '#1b1b1b';
    ctx.fillText(e, LEFT - 10, y + CELL_H / 2);
    ctx.textAlign = 'center';
    ctx.font = '15px sans-serif';
    for (const [k, p] of (d.probabilities[i] ?? []).entries()) {
      const x = LEFT + k * CELL_W;
      ctx.fillStyle = colour(p);
      ctx.fillRect(x, y, CELL_W, CELL_H);
      ctx.fillStyle = p > 0.5 ? '#ffffff' : '#1b1b1b';
      ctx.fillText(p.toFixed(2), x + CELL_W / 2, y + CELL_H / 2);
    }
    ctx.strokeStyle = '#e0561b';
    ctx.lineWidth = 3;
    for (const k of d.targets[i] ?? [])
      ctx.strokeRect(LEFT + k * CELL_W + 1.5, y + 1.5, CELL_W - 3, CELL_H - 3);
    ctx.fillStyle = '#1b1b1b';
    ctx.font = 'bold 15px sans-serif';
    ctx.fillText((d.quality[i] ?? 0).toFixed(2), LEFT + d.labels.length * CELL_W + RIGHT / 2, y + CELL_H / 2);
  }
  ctx.strokeStyle = '#9a9a9a';
  ctx.lineWidth = 1;
  ctx.strokeRect(LEFT + 0.5, TOP + 0.5, d.labels.length * CELL_W, d.expressions.length * CELL_H);
  ctx.textAlign = 'left';
  ctx.font = '13px sans-serif';
  ctx.fillStyle = '#444444';
  ctx.fillText(
    'cells: mean probability; outlined: target label(s), a blend read as its components; quality = target / (average × 7)',
    12,
    canvas.height - BOTTOM / 2,
  );
  return canvas.toDataURL('image/png');
}
