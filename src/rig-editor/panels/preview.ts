/**
 * Panel 5 · Preview: one button per expression (shown alone at 2.4) and *neutral*, a 0–3 slider per
 * expression to mix them, and *Blink*. The deformed head itself is drawn by the view (view.ts).
 */
import { EXPRESSION_IDS } from '../../engine/index.js';
import type { EditorStore } from '../actions.js';
import { watch } from '../store.js';
import { byId } from './dom.js';

/** Builds the expression buttons and sliders and wires *Blink*; returns the unsubscribe function. */
export function mountPreview(store: EditorStore): () => void {
  const { actions } = store;
  const buttons = byId('expr-buttons');
  const sliders = byId('expr-sliders');
  const inputs = new Map<string, { input: HTMLInputElement; out: HTMLOutputElement }>();
  const neutral = document.createElement('button');
  neutral.type = 'button';
  neutral.textContent = 'neutral';
  neutral.addEventListener('click', () => actions.showOnly(null));
  buttons.appendChild(neutral);
  for (const e of EXPRESSION_IDS) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = e;
    b.dataset['expression'] = e;
    b.addEventListener('click', () => actions.showOnly(e));
    buttons.appendChild(b);
    const label = document.createElement('label');
    const input = document.createElement('input');
    input.type = 'range';
    input.min = '0';
    input.max = '3';
    input.step = '0.05';
    input.value = '0';
    const out = document.createElement('output');
    out.textContent = '0';
    input.addEventListener('input', () => actions.setIntensity(e, Number(input.value)));
    label.append(e, input, out);
    sliders.appendChild(label);
    inputs.set(e, { input, out });
  }
  const blink = byId<HTMLInputElement>('blink');
  actions.setBlink(Number(blink.value));
  blink.addEventListener('input', () => actions.setBlink(Number(blink.value)));

  return watch(
    store,
    (s) => [s.intensities],
    ({ intensities }) => {
      for (const [e, { input, out }] of inputs) {
        const k = String(intensities[e] ?? 0);
        if (input.value !== k) input.value = k;
        out.textContent = input.value;
      }
    },
  );
}
