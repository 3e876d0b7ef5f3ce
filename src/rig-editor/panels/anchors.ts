/**
 * Panel 3 · Anchors: *Auto-place all*, *Place in order*, *mirror L/R*, the diagram with the hint for
 * the current anchor, and the list of the 18 anchors (placed ones marked, the selected one pressed).
 * Placing by a click on the head is the view's (view.ts).
 */
import { FEATURES, type FeatureName } from '../../engine/index.js';
import { ANCHOR_HINTS } from '../../rig/params.js';
import type { EditorStore } from '../actions.js';
import { drawDiagram } from '../diagram.js';
import { currentFeature, placedFeatures } from '../state.js';
import { watch } from '../store.js';
import { byId, guard } from './dom.js';

/** Builds the anchor list and wires the panel; returns the unsubscribe function. */
export function mountAnchors(store: EditorStore): () => void {
  const { actions } = store;
  const list = byId<HTMLOListElement>('anchor-list');
  const buttons = new Map<FeatureName, HTMLButtonElement>();
  for (const f of FEATURES) {
    const li = document.createElement('li');
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = f;
    b.dataset['feature'] = f;
    b.addEventListener('click', () => actions.select(f));
    li.appendChild(b);
    list.appendChild(li);
    buttons.set(f, b);
  }
  const mirror = byId<HTMLInputElement>('mirror');
  actions.setMirror(mirror.checked);
  mirror.addEventListener('change', () => actions.setMirror(mirror.checked));
  const auto = byId<HTMLButtonElement>('auto');
  const guided = byId<HTMLButtonElement>('guided');
  auto.addEventListener(
    'click',
    guard(store, () => actions.autoPlace()),
  );
  guided.addEventListener('click', () => actions.startGuided());

  const highlight = drawDiagram(document.getElementById('diagram') as unknown as SVGSVGElement);
  const hint = byId('hint');
  return watch(
    store,
    (s) => [s.anchors, s.selected, s.guided, s.mirror, s.head],
    (s) => {
      const placed = new Set(placedFeatures(s));
      const current = currentFeature(s);
      highlight(current, placed);
      hint.textContent =
        s.guided !== null
          ? `Click: ${current} — ${ANCHOR_HINTS[current]}`
          : `${s.selected}: ${ANCHOR_HINTS[s.selected]}`;
      for (const [f, b] of buttons) {
        b.classList.toggle('placed', placed.has(f));
        b.setAttribute('aria-pressed', String(f === s.selected));
      }
      auto.disabled = guided.disabled = !s.head;
    },
  );
}
