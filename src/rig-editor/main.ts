/**
 * rig.html: take a glTF head to a rigged emoface head in the browser. See docs/rig-editor.md.
 *
 * The editor's state and actions are a small store with no DOM (store.ts, state.ts, actions.ts;
 * unit-tested in node), the rig logic is src/rig/ and the three.js view src/render/editor.ts. Each panel
 * of the page is a thin binding in panels/ that draws its part of the state and calls the actions;
 * this file only creates the store and mounts them.
 */
import './rig.css';
import { WebIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { meshoptDecoder } from '../render/decoders.js';
import { createEditorView } from '../render/editor.js';
import { createEditorStore, type EditorStore } from './actions.js';
import { mountAnchors } from './panels/anchors.js';
import { mountArkit } from './panels/arkit.js';
import { mountChecks } from './panels/checks.js';
import { byId } from './panels/dom.js';
import { mountExport } from './panels/export.js';
import { mountFiles, openFromQuery } from './panels/files.js';
import { mountHooks } from './panels/hooks.js';
import { mountPreview } from './panels/preview.js';
import { mountRegions } from './panels/regions.js';
import { mountStatus } from './panels/status.js';
import { mountView } from './panels/view.js';

/** Mounts the editor on rig.html and opens `?head=URL&rig=URL` when given; returns its store. */
export function mountRigEditor(): EditorStore {
  // meshopt-compressed files (KTX2 and WebP images are kept as bytes); Draco's decoder is added by
  // panels/files.ts for the files that use it.
  const io = new WebIO()
    .registerExtensions(ALL_EXTENSIONS)
    .registerDependencies({ 'meshopt.decoder': meshoptDecoder });
  const store = createEditorStore();
  const canvas = byId<HTMLCanvasElement>('view');
  const view = createEditorView(canvas, { preserveDrawingBuffer: true });
  mountStatus(store);
  mountFiles(store, io);
  mountChecks(store);
  mountAnchors(store);
  mountRegions(store);
  mountPreview(store);
  mountExport(store, io);
  mountArkit(store, io);
  mountView(store, view, canvas);
  mountHooks(store, view);
  openFromQuery(store, io, location.search);
  return store;
}

mountRigEditor();
