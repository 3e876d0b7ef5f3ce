/**
 * Panel 7 · ARKit map (ARKit avatars only): the fitted map's summary and its residuals per expression
 * (mm at the anchors, at gains 1.2 and 2.4, and the shapes that saturate); *Show its anchors* puts the
 * 18 anchors where the fit located them, so one can be corrected by clicking the head; *Refit* fits
 * again with the moved ones; the map JSON and the .glb with the map embedded download.
 */
import type { WebIO } from '@gltf-transform/core';
import { embedArkitMap } from '../../rig/arkit-gltf.js';
import type { EditorStore } from '../actions.js';
import { baseName } from '../state.js';
import { watch } from '../store.js';
import { download } from './download.js';
import { byId, guard } from './dom.js';

/** A table row of text cells. */
function row(className: string, cells: readonly string[]): HTMLTableRowElement {
  const tr = document.createElement('tr');
  tr.className = className;
  for (const v of cells) {
    const td = document.createElement('td');
    td.textContent = v;
    tr.append(td);
  }
  return tr;
}

/** Wires the panel; returns the unsubscribe function. */
export function mountArkit(store: EditorStore, io: WebIO): () => void {
  const panel = byId('arkit-panel');
  const summary = byId('arkit-summary');
  const body = byId('arkit-fits').querySelector('tbody')!;
  byId('arkit-anchors').addEventListener(
    'click',
    guard(store, () => store.actions.useArkitAnchors()),
  );
  byId('arkit-refit').addEventListener(
    'click',
    guard(store, () => store.actions.refitArkit()),
  );
  byId('arkit-map').addEventListener(
    'click',
    guard(store, () => {
      const s = store.getState();
      if (!s.arkit) return;
      download(`${baseName(s)}.map.json`, `${JSON.stringify(s.arkit.json, null, 2)}\n`, 'application/json');
      store.actions.setStatus('ARKit map JSON exported.');
    }),
  );
  byId('arkit-glb').addEventListener(
    'click',
    guard(store, async () => {
      const s = store.getState();
      if (!s.arkit || !s.head) return;
      const doc = await s.head.reload();
      embedArkitMap(doc, s.arkit.json);
      download(`${baseName(s)}-arkit.glb`, (await io.writeBinary(doc)) as BlobPart, 'model/gltf-binary');
      store.actions.setStatus('.glb with the ARKit map exported.');
    }),
  );
  return watch(
    store,
    (s) => [s.arkit],
    ({ arkit }) => {
      panel.hidden = !arkit;
      document.body.dataset['arkit'] = arkit ? String(arkit.corrected.length) : '';
      if (!arkit) return;
      const r = arkit.fit.retarget;
      summary.textContent =
        `${r.map.shapes.length} shapes, rank ${r.rank}` +
        (r.unreachable.length ? `; no shape moves ${r.unreachable.join(', ')}` : '') +
        (r.stillShapes.length ? `; moving no anchor: ${r.stillShapes.join(', ')}` : '') +
        `; anchors from its shapes${arkit.corrected.length ? `, corrected: ${arkit.corrected.join(', ')}` : ''}.`;
      // One row per expression and gain; the shapes that saturate on a line of their own below it.
      body.replaceChildren(
        ...r.fits.flatMap((f) => {
          const tr = row('fit', [
            f.id,
            f.gain.toFixed(1),
            f.targetMm.toFixed(1),
            f.maxResidualMm.toFixed(1),
            f.worstFeature,
          ]);
          if (f.saturated.length === 0) return [tr];
          const sat = row('saturated', [`saturated: ${f.saturated.join(', ')}`]);
          sat.firstElementChild!.setAttribute('colspan', '5');
          return [tr, sat];
        }),
      );
    },
  );
}
