/**
 * Panel 1 · Head: open a .glb/.gltf head or a rig .json from the file input, a URL, the bundled heads,
 * a drop on the view, or the page's `?head=URL&rig=URL`.
 */
import type { WebIO } from '@gltf-transform/core';
import { dracoDecoderModule, meshoptDecoder } from '../../render/decoders.js';
import { gltfExtensionsUsed } from '../../render/head.js';
import { importRig } from '../../rig/format.js';
import type { EditorStore } from '../actions.js';
import { byId, guard } from './dom.js';

/** The mesh compressions the editor decodes; it writes its files uncompressed. */
const MESH_COMPRESSION = new Set(['EXT_meshopt_compression', 'KHR_draco_mesh_compression']);

/**
 * Reads a glb, uncompressed, meshopt- or Draco-compressed (the decoders' wasm compiled first: Draco's
 * only for a file that uses it), and drops the compression extensions, so that what the editor
 * exports is written uncompressed (glTF-Transform has no encoders here).
 */
async function readGlb(io: WebIO, bytes: Uint8Array) {
  await meshoptDecoder.ready;
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  if (gltfExtensionsUsed(buffer).includes('KHR_draco_mesh_compression'))
    io.registerDependencies({ 'draco3d.decoder': await dracoDecoderModule() });
  const doc = await io.readBinary(bytes);
  for (const e of doc.getRoot().listExtensionsUsed()) if (MESH_COMPRESSION.has(e.extensionName)) e.dispose();
  return doc;
}

/** Opens a chosen or dropped file: a rig JSON, a self-contained .gltf, or a .glb. */
export async function openFile(store: EditorStore, io: WebIO, file: File): Promise<void> {
  if (/\.json$/i.test(file.name)) {
    store.actions.openRig(importRig(JSON.parse(await file.text())));
    return;
  }
  const bytes = new Uint8Array(await file.arrayBuffer());
  if (/\.gltf$/i.test(file.name)) {
    const json = JSON.parse(new TextDecoder().decode(bytes)) as object;
    await store.actions.openHead(file.name, () => io.readJSON({ json: json as never, resources: {} }));
  } else await store.actions.openHead(file.name, () => readGlb(io, bytes));
}

/** Opens the head at `url`, with the rig JSON at `rigUrl` when given. */
export async function openUrl(store: EditorStore, io: WebIO, url: string, rigUrl?: string): Promise<void> {
  if (rigUrl) store.actions.queueRig(importRig(await (await fetch(rigUrl)).json()));
  const name = url.split('/').pop() || 'head.glb';
  if (/\.gltf$/i.test(url)) await store.actions.openHead(name, () => io.read(url));
  else {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
    const bytes = new Uint8Array(await res.arrayBuffer());
    await store.actions.openHead(name, () => readGlb(io, bytes));
  }
}

/** Wires the head panel and the drop target (`#stage`). */
export function mountFiles(store: EditorStore, io: WebIO): void {
  const input = byId<HTMLInputElement>('file');
  input.addEventListener(
    'change',
    guard(store, async () => {
      for (const f of input.files ?? []) await openFile(store, io, f);
    }),
  );
  byId('load-url').addEventListener(
    'click',
    guard(store, () => openUrl(store, io, byId<HTMLInputElement>('url').value)),
  );
  for (const b of document.querySelectorAll<HTMLButtonElement>('[data-bundled]'))
    b.addEventListener(
      'click',
      guard(store, () =>
        openUrl(store, io, `heads/${b.dataset['bundled']}.glb`, `heads/${b.dataset['bundled']}.rig.json`),
      ),
    );
  const stage = byId('stage');
  stage.addEventListener('dragover', (e) => {
    e.preventDefault();
    stage.classList.add('drag');
  });
  stage.addEventListener('dragleave', () => stage.classList.remove('drag'));
  stage.addEventListener('drop', (e) => {
    e.preventDefault();
    stage.classList.remove('drag');
    // Heads before rig JSONs, so that a dropped pair opens the head with its rig.
    const files = [...(e.dataTransfer?.files ?? [])].sort(
      (a, b) => Number(/\.json$/i.test(a.name)) - Number(/\.json$/i.test(b.name)),
    );
    void guard(store, async () => {
      for (const f of files) await openFile(store, io, f);
    })();
  });
}

/** Opens `?head=URL` (with `&rig=URL`) from the page's query string, if given. */
export function openFromQuery(store: EditorStore, io: WebIO, search: string): void {
  const params = new URLSearchParams(search);
  const head = params.get('head');
  if (head) void guard(store, () => openUrl(store, io, head, params.get('rig') ?? undefined))();
}
