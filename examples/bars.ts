/** A small bar chart of intensities (label, bar, number) for the examples. */
export interface Bars {
  update(values: Readonly<Record<string, number>>): void;
}

/** Builds one row per id inside `box`; bars are full at `max`. */
export function createBars(box: HTMLElement, ids: readonly string[], max = 1): Bars {
  const rows = new Map<string, { bar: HTMLSpanElement; out: HTMLOutputElement }>();
  for (const id of ids) {
    const name = document.createElement('span');
    name.textContent = id;
    const track = document.createElement('div');
    track.className = 'bar';
    const bar = document.createElement('span');
    bar.style.width = '0%';
    track.append(bar);
    const out = document.createElement('output');
    out.textContent = '0.00';
    out.dataset.id = id;
    box.append(name, track, out);
    rows.set(id, { bar, out });
  }
  return {
    update(values) {
      for (const [id, row] of rows) {
        const v = values[id] ?? 0;
        row.bar.style.width = `${Math.min(100, (100 * v) / max).toFixed(1)}%`;
        row.out.textContent = v.toFixed(2);
      }
    },
  };
}
