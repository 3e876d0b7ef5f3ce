/** Panel 6 · Export: the rigged .glb and the rig JSON, downloaded as `<name>-rigged.*`. */
import type { WebIO } from '@gltf-transform/core';
import type { EditorStore } from '../actions.js';
import { baseName, rigJson, riggedDocument } from '../state.js';
import { watch } from '../store.js';
import { byId, guard } from './dom.js';
import { download } from './download.js';

/** Wires the export buttons (enabled once there are weights); returns the unsubscribe function. */
export function mountExport(store: EditorStore, io: WebIO): () => void {
  const glb = byId<HTMLButtonElement>('export-glb');
  const rig = byId<HTMLButtonElement>('export-rig');
  glb.addEventListener(
    'click',
    guard(store, async () => {
      const s = store.getState();
      const bytes = await io.writeBinary(await riggedDocument(s));
      download(`${baseName(s)}-rigged.glb`, bytes as BlobPart, 'model/gltf-binary');
      store.actions.setStatus('rigged .glb exported.');
    }),
  );
  rig.addEventListener(
    'click',
    guard(store, () => {
      const s = store.getState();
      download(
        `${baseName(s)}-rigged.rig.json`,
        `${JSON.stringify(rigJson(s), null, 2)}\n`,
        'application/json',
      );
      store.actions.setStatus('rig JSON exported.');
    }),
  );
  return watch(
    store,
    (s) => [s.rigging],
    ({ rigging }) => (glb.disabled = rig.disabled = !rigging),
  );
}
