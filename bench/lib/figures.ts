/** Benchmark figures, their goals, and the table `npm run bench` prints. */

/** A goal: the figure must be at most (`<=`) or at least (`>=`) `value`. */
export interface Goal {
  readonly op: '<=' | '>=';
  readonly value: number;
}

/** One measured figure. */
export interface Figure {
  /** Stable key, e.g. `engine.perFace.1000`; the regression check matches on it. */
  readonly id: string;
  /** Section of issue 8, e.g. `3 engine`. */
  readonly section: string;
  readonly label: string;
  readonly value: number;
  readonly unit: string;
  readonly goal?: Goal;
  /** Which way is better, for the regression check (default: from the goal; none: not checked). */
  readonly better?: 'lower' | 'higher';
  /** Spread over repetitions and method notes. */
  readonly detail?: string;
  /** Significant digits to print. */
  readonly digits?: number;
}

/** Whether a figure meets its goal; undefined when it has none. */
export function met(f: Figure): boolean | undefined {
  if (!f.goal || !Number.isFinite(f.value)) return f.goal ? false : undefined;
  return f.goal.op === '<=' ? f.value <= f.goal.value : f.value >= f.goal.value;
}

/** Which way is better for a figure, or undefined when it is informational. */
export function betterOf(f: Figure): 'lower' | 'higher' | undefined {
  return f.better ?? (f.goal ? (f.goal.op === '<=' ? 'lower' : 'higher') : undefined);
}

/** A number for the table: `digits` decimals, or fewer for large values. */
export function fmt(x: number, digits = 2): string {
  if (!Number.isFinite(x)) return String(x);
  const a = Math.abs(x);
  if (a >= 1000) return Math.round(x).toLocaleString('en-US');
  if (a >= 100) return x.toFixed(Math.min(digits, 1));
  return x.toFixed(digits);
}

/** The plain-text table of figures: figure, measured, goal, met. */
export function table(figures: readonly Figure[]): string {
  const rows = figures.map((f) => {
    const m = met(f);
    return [
      `${f.section}`,
      f.label,
      `${fmt(f.value, f.digits)} ${f.unit}`,
      f.goal ? `${f.goal.op} ${fmt(f.goal.value, f.digits)} ${f.unit}` : '—',
      m === undefined ? '' : m ? 'met' : 'NOT MET',
    ];
  });
  const head = ['section', 'figure', 'measured', 'goal', 'met'];
  const widths = head.map((h, i) => Math.max(h.length, ...rows.map((r) => r[i]!.length)));
  const line = (r: readonly string[]) =>
    r
      .map((c, i) => c.padEnd(widths[i]!))
      .join('  ')
      .trimEnd();
  return [line(head), line(widths.map((w) => '-'.repeat(w))), ...rows.map(line)].join('\n');
}
