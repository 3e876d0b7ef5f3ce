/**
 * The rating panel of a trial: one radiogroup per label (in the participant's order) plus naturalness.
 * Each group is named by its id ("joy", …, "naturalness") and its radios by their scale point ("1" … "5").
 * Number keys set the focused item and move to the next; arrow keys move within an item (native radios).
 */
import type { Scale } from './protocol.js';

/** A rating panel bound to a container element. */
export interface RatingPanel {
  readonly element: HTMLElement;
  /** Current values by item id (label ids and "naturalness"); unrated items are absent. */
  values(): Record<string, number>;
  /** Item ids not rated yet, in display order. */
  missing(): string[];
  /** Marks the given items as missing (and clears the mark on the others). */
  highlight(ids: readonly string[]): void;
  /** Focuses the first item. */
  focusFirst(): void;
}

let panelCount = 0;

/** Builds the panel. `labels` in display order; `naturalness` is always last. */
export function createRatingPanel(
  labels: readonly { id: string; text: string }[],
  scale: Scale,
  naturalness: Scale & { question: string },
): RatingPanel {
  const uid = `rp${++panelCount}`;
  const root = document.createElement('div');
  root.className = 'rating-panel';
  const items: { id: string; group: HTMLElement }[] = [];

  const header = (s: Scale) => {
    const h = document.createElement('div');
    h.className = 'scale-header';
    h.setAttribute('aria-hidden', 'true');
    h.append(document.createElement('span'));
    for (let v = 1; v <= s.points; v++) {
      const c = document.createElement('span');
      c.textContent = s.anchors[String(v)] ? `${v} ${s.anchors[String(v)]}` : String(v);
      h.append(c);
    }
    return h;
  };

  const item = (id: string, text: string, s: Scale) => {
    const group = document.createElement('div');
    group.className = 'rating-item';
    group.setAttribute('role', 'radiogroup');
    group.setAttribute('aria-label', id);
    group.dataset.item = id;
    const name = document.createElement('span');
    name.className = 'rating-name';
    name.textContent = text;
    name.setAttribute('aria-hidden', 'true');
    group.append(name);
    for (let v = 1; v <= s.points; v++) {
      const label = document.createElement('label');
      label.className = 'rating-point';
      const input = document.createElement('input');
      input.type = 'radio';
      input.name = `${uid}-${id}`;
      input.value = String(v);
      input.setAttribute('aria-label', String(v));
      input.addEventListener('change', () => group.classList.remove('missing'));
      const span = document.createElement('span');
      span.textContent = String(v);
      span.setAttribute('aria-hidden', 'true');
      label.append(input, span);
      group.append(label);
    }
    group.addEventListener('keydown', (e) => {
      const v = Number(e.key);
      if (Number.isInteger(v) && v >= 1 && v <= s.points) {
        e.preventDefault();
        const input = group.querySelector<HTMLInputElement>(`input[value="${v}"]`)!;
        input.checked = true;
        input.dispatchEvent(new Event('change', { bubbles: true }));
        const next = items[items.findIndex((x) => x.group === group) + 1];
        (
          next?.group.querySelector<HTMLInputElement>('input:checked') ??
          next?.group.querySelector<HTMLInputElement>('input')
        )?.focus();
        if (!next) input.focus();
      }
    });
    items.push({ id, group });
    return group;
  };

  root.append(header(scale));
  for (const l of labels) root.append(item(l.id, l.text, scale));
  const q = document.createElement('p');
  q.className = 'naturalness-question';
  q.textContent = naturalness.question;
  root.append(q, header(naturalness), item('naturalness', 'natural', naturalness));

  return {
    element: root,
    values() {
      const out: Record<string, number> = {};
      for (const { id, group } of items) {
        const c = group.querySelector<HTMLInputElement>('input:checked');
        if (c) out[id] = Number(c.value);
      }
      return out;
    },
    missing() {
      return items.filter(({ group }) => !group.querySelector('input:checked')).map(({ id }) => id);
    },
    highlight(ids) {
      for (const { id, group } of items) {
        const on = ids.includes(id);
        group.classList.toggle('missing', on);
        if (on) group.setAttribute('aria-invalid', 'true');
        else group.removeAttribute('aria-invalid');
      }
    },
    focusFirst() {
      items[0]?.group.querySelector<HTMLInputElement>('input')?.focus();
    },
  };
}
