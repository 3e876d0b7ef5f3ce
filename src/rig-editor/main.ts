/**
 * rig.html: take a glTF head to a rigged emoface head in the browser. Page wiring only; the rig logic is
 * src/rig/ (pure, unit-tested) and the three.js view src/render/editor.ts. See docs/rig-editor.md.
 */
import './rig.css';
import { WebIO, type Document } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { EXPRESSION_IDS, FEATURES, type FeatureName } from '../engine/index.js';
import { createEditorView, type EditorMarker } from '../render/editor.js';
import { compose, IDENTITY, rotation, scaling, translation, type Affine } from '../rig/affine.js';
import { autoPlace, mirrorAnchor, snapToVertex } from '../rig/autoplace.js';
import { checkOrientation, checkScale } from '../rig/checks.js';
import { editorRigJson, importRig, type ImportedRig } from '../rig/format.js';
import { readHead, writeRiggedHead, type HeadSource } from '../rig/gltf.js';
import { bounds, weldPrimitives, type WeldedMesh } from '../rig/mesh.js';
import {
  ANCHOR_HINTS,
  DEFAULT_REGIONS,
  guidedOrder,
  isLid,
  mirrorFeature,
  type RegionSettings,
} from '../rig/params.js';
import { HeadRigging } from '../rig/rigging.js';
import { deform, expressionDisplacements } from '../rig/targets.js';
import { applyPoint } from '../rig/affine.js';
import type { AnchorPositions, Vec3 } from '../rig/weights.js';
import { drawDiagram } from './diagram.js';

const io = new WebIO().registerExtensions(ALL_EXTENSIONS);
const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

// ---- state ----
const order = () => guidedOrder($<HTMLInputElement>('mirror').checked);
interface Loaded {
  name: string;
  reload: () => Promise<Document>;
  doc: Document;
  transform: Affine;
  source: HeadSource;
  mesh: WeldedMesh;
  midlineX: number;
}
let loaded: Loaded | null = null;
let anchors: Partial<Record<FeatureName, Vec3>> = {};
let regions: Record<FeatureName, RegionSettings> = { ...DEFAULT_REGIONS };
let rigging: HeadRigging | null = null;
let selected: FeatureName = 'Nostrils';
let guided: number | null = null;
let pendingRig: ImportedRig | null = null;
const intensities: Record<string, number> = Object.fromEntries(EXPRESSION_IDS.map((e) => [e, 0]));
let blinkCache: { left: Float32Array; right: Float32Array }[] | null = null;

const canvas = $<HTMLCanvasElement>('view');
const view = createEditorView(canvas, { preserveDrawingBuffer: true });
const highlight = drawDiagram(document.getElementById('diagram') as unknown as SVGSVGElement);
const status = (msg: string, warn = false) => {
  const s = $('status');
  s.textContent = msg;
  s.classList.toggle('warn', warn);
};

// ---- loading ----
function complete(a: Partial<Record<FeatureName, Vec3>>): a is AnchorPositions {
  return FEATURES.every((f) => a[f]);
}

async function openHead(name: string, reload: () => Promise<Document>): Promise<void> {
  status(`reading ${name}…`);
  const doc = await reload();
  const source = readHead(doc, IDENTITY);
  anchors = {};
  rigging = null;
  guided = null;
  regions = { ...DEFAULT_REGIONS };
  loaded = {
    name,
    reload,
    doc,
    transform: IDENTITY,
    source,
    mesh: weldPrimitives(source.primitives),
    midlineX: 0,
  };
  showMeshes(true);
  const rig = pendingRig;
  pendingRig = null;
  if (rig) applyRig(rig);
  else if (source.primitives.every((p) => p.fileWeights)) {
    // Already rigged but no rig JSON: guess the anchors, keep the file's weights.
    try {
      setAnchors(autoPlace(loaded.mesh).anchors, true);
      status(
        `${name}: rigged file; anchors guessed, weights kept from the file. Import its rig JSON for the real anchors.`,
      );
    } catch {
      status(`${name}: rigged file; place the anchors.`);
    }
  } else
    status(
      `${name}: ${source.primitives.length} primitive(s), ${loaded.mesh.positions.length / 3} vertices. Check scale and orientation, then place the anchors.`,
    );
  refresh();
}

function showMeshes(reframe: boolean): void {
  const L = loaded!;
  const all = [...L.source.primitives, ...L.source.eyes.left, ...L.source.eyes.right];
  view.setMeshes(
    all.map((p) => ({
      positions: p.positions,
      indices: p.indices,
      color: p.color,
      vertexColors: p.vertexColors,
    })),
  );
  const { min, max } = bounds(L.mesh.positions);
  L.midlineX = (min[0] + max[0]) / 2;
  const sc = checkScale(L.mesh.positions);
  const or = checkOrientation(L.mesh.positions);
  $('scale-msg').textContent = sc.message;
  $('scale-msg').classList.toggle('warn', !sc.ok);
  $<HTMLButtonElement>('rescale').disabled = sc.ok;
  $<HTMLButtonElement>('rescale').textContent = `Rescale ×${sc.rescale.toPrecision(3)} to 0.25 m`;
  $('orient-msg').textContent = or.message;
  $('orient-msg').classList.toggle('warn', !or.ok);
  if (reframe) {
    const h = Math.max(max[0] - min[0], max[1] - min[1], max[2] - min[2]);
    view.frame(
      [
        (min[0] + max[0]) / 2,
        (min[1] + max[1]) / 2 + 0.1 * (max[1] - min[1]),
        max[2] - 0.3 * (max[2] - min[2]),
      ],
      h * 2.6,
    );
  }
}

/** Applies an orientation or scale correction `op` (in the working frame) to the head and the anchors. */
function transformBy(op: Affine): void {
  const L = loaded;
  if (!L) return;
  L.transform = compose(op, L.transform);
  L.source = readHead(L.doc, L.transform);
  L.mesh = weldPrimitives(L.source.primitives);
  const moved: Partial<Record<FeatureName, Vec3>> = {};
  for (const f of FEATURES) {
    const p = anchors[f];
    if (!p) continue;
    const o = [0, 0, 0];
    applyPoint(op, p[0], p[1], p[2], o);
    moved[f] = snapToVertex(L.mesh, o);
  }
  const keep = rigging?.fromFile.size ?? 0;
  anchors = moved;
  rigging = null;
  showMeshes(true);
  if (complete(anchors)) buildRigging(keep > 0 ? rigFromFile() : new Set());
  refresh();
}

let fileFeatures = new Set<FeatureName>();
const rigFromFile = () => fileFeatures;

function buildRigging(fromFile: ReadonlySet<FeatureName>): void {
  const L = loaded!;
  if (!complete(anchors)) return;
  const keep = fromFile.size > 0 && L.source.primitives.every((p) => p.fileWeights);
  rigging = new HeadRigging(L.source, anchors, regions, { keepFileWeights: keep });
  if (keep) rigging.recompute(FEATURES.filter((f) => !fromFile.has(f)));
  fileFeatures = new Set(rigging.fromFile);
  blinkCache = null;
}

function setAnchors(a: AnchorPositions, keepFileWeights: boolean): void {
  anchors = { ...a };
  buildRigging(keepFileWeights ? new Set(FEATURES) : new Set());
}

function applyRig(rig: ImportedRig): void {
  const L = loaded!;
  if (rig.sourceTransform && !L.source.pivots) {
    L.transform = rig.sourceTransform;
    L.source = readHead(L.doc, L.transform);
    L.mesh = weldPrimitives(L.source.primitives);
    showMeshes(true);
  }
  regions = { ...rig.regions };
  anchors = { ...rig.anchors };
  buildRigging(rig.fromFile);
  status(
    `rig imported (${rig.kind} format): ${rigging ? rigging.fromFile.size : 0} region(s) kept from the glb, the rest computed.`,
  );
}

async function openFile(file: File): Promise<void> {
  if (/\.json$/i.test(file.name)) {
    const rig = importRig(JSON.parse(await file.text()));
    if (loaded) applyRig(rig);
    else {
      pendingRig = rig;
      status('rig JSON read; now load its head.');
    }
    refresh();
    return;
  }
  const bytes = new Uint8Array(await file.arrayBuffer());
  if (/\.gltf$/i.test(file.name)) {
    const json = JSON.parse(new TextDecoder().decode(bytes)) as object;
    await openHead(file.name, () => io.readJSON({ json: json as never, resources: {} }));
  } else await openHead(file.name, () => io.readBinary(bytes));
}

async function openUrl(url: string, rigUrl?: string): Promise<void> {
  if (rigUrl) pendingRig = importRig(await (await fetch(rigUrl)).json());
  const name = url.split('/').pop() || 'head.glb';
  if (/\.gltf$/i.test(url)) await openHead(name, () => io.read(url));
  else {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
    const bytes = new Uint8Array(await res.arrayBuffer());
    await openHead(name, () => io.readBinary(bytes));
  }
}

// ---- anchors ----
function placeAt(feature: FeatureName, p: Vec3): void {
  const L = loaded!;
  const snapped = snapToVertex(L.mesh, p);
  anchors[feature] = snapped;
  const partner = mirrorFeature(feature);
  const mirror = $<HTMLInputElement>('mirror').checked && partner !== feature;
  if (mirror) anchors[partner] = mirrorAnchor(L.mesh, snapped, L.midlineX);
  if (!complete(anchors)) return;
  if (!rigging) buildRigging(new Set());
  else {
    rigging.anchors = { ...anchors } as AnchorPositions;
    rigging.recompute(mirror ? [feature, partner] : [feature]);
    blinkCache = null;
  }
}

function onPick(x: number, y: number): void {
  if (!loaded) return;
  const hit = view.pick(x, y, loaded.source.primitives.length); // through the eyeballs onto the lids
  if (!hit) return;
  const f = guided !== null ? order()[guided]! : selected;
  placeAt(f, hit.point);
  selected = f;
  if (guided !== null) {
    guided++;
    if (guided >= order().length) {
      guided = null;
      status('all 18 anchors placed (the right side mirrored). Select one to move it or edit its region.');
    }
  } else status(`${f} moved.`);
  refresh();
}

// ---- preview ----
function updatePreview(): void {
  if (!loaded) return;
  const prims = loaded.source.primitives;
  if (!rigging) {
    prims.forEach((p, i) => view.setPositions(i, p.positions));
    return;
  }
  const disp = new Float64Array(3 * FEATURES.length);
  for (const e of EXPRESSION_IDS) {
    const k = intensities[e]!;
    if (k === 0) continue;
    const d = expressionDisplacements(e, k);
    for (let i = 0; i < d.length; i++) disp[i]! += d[i]!;
  }
  const b = Number($<HTMLInputElement>('blink').value);
  if (b > 0 && !blinkCache) blinkCache = rigging.blink();
  prims.forEach((p, i) => {
    const out = new Float32Array(p.positions.length);
    deform(out, p.positions, rigging!.perPrimitive[i]!, disp);
    if (b > 0) {
      const bl = blinkCache![i]!;
      for (let k = 0; k < out.length; k++) out[k]! += b * (bl.left[k]! + bl.right[k]!);
    }
    view.setPositions(i, out);
  });
}

function updateHeat(): void {
  if (!loaded) return;
  const mode = $<HTMLSelectElement>('heat').value;
  const prims = loaded.source.primitives;
  prims.forEach((_, i) => {
    if (!rigging || mode === 'off') return view.setHeat(i, null);
    const w = rigging.perPrimitive[i]!;
    if (mode === 'selected') return view.setHeat(i, w[FEATURES.indexOf(selected)]!);
    const max = new Float32Array(w[0]!.length);
    for (const arr of w) for (let v = 0; v < max.length; v++) max[v] = Math.max(max[v]!, arr[v]!);
    view.setHeat(i, max);
  });
}

// ---- UI ----
const list = $<HTMLOListElement>('anchor-list');
const listButtons = new Map<FeatureName, HTMLButtonElement>();
for (const f of FEATURES) {
  const li = document.createElement('li');
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = f;
  b.dataset['feature'] = f;
  b.addEventListener('click', () => {
    selected = f;
    guided = null;
    status(`${f}: ${ANCHOR_HINTS[f]}. Click on the head to move it.`);
    refresh();
  });
  li.appendChild(b);
  list.appendChild(li);
  listButtons.set(f, b);
}

const exprButtons = $('expr-buttons');
const sliders = $('expr-sliders');
const sliderInputs = new Map<string, HTMLInputElement>();
const neutral = document.createElement('button');
neutral.type = 'button';
neutral.textContent = 'neutral';
neutral.addEventListener('click', () => setOnly(null));
exprButtons.appendChild(neutral);
for (const e of EXPRESSION_IDS) {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = e;
  b.dataset['expression'] = e;
  b.addEventListener('click', () => setOnly(e));
  exprButtons.appendChild(b);
  const label = document.createElement('label');
  const input = document.createElement('input');
  input.type = 'range';
  input.min = '0';
  input.max = '3';
  input.step = '0.05';
  input.value = '0';
  const out = document.createElement('output');
  out.textContent = '0';
  input.addEventListener('input', () => {
    intensities[e] = Number(input.value);
    out.textContent = input.value;
    updatePreview();
    view.render();
  });
  label.append(e, input, out);
  sliders.appendChild(label);
  sliderInputs.set(e, input);
}
function setOnly(id: string | null): void {
  for (const e of EXPRESSION_IDS) {
    intensities[e] = e === id ? 2.4 : 0;
    const s = sliderInputs.get(e)!;
    s.value = String(intensities[e]);
    (s.nextElementSibling as HTMLOutputElement).textContent = s.value;
  }
  updatePreview();
  view.render();
}

const regionInputs = {
  radius: $<HTMLInputElement>('radius'),
  peak: $<HTMLInputElement>('peak'),
  falloff: $<HTMLInputElement>('falloff'),
  side: $<HTMLSelectElement>('side'),
  avoidLids: $<HTMLInputElement>('avoid-lids'),
};
function onRegionInput(): void {
  const r: RegionSettings = {
    radius: Number(regionInputs.radius.value) / 1000,
    peak: Number(regionInputs.peak.value),
    falloff: Number(regionInputs.falloff.value),
    side: regionInputs.side.value as RegionSettings['side'],
    avoidLids: regionInputs.avoidLids.checked,
  };
  const partner = mirrorFeature(selected);
  const both = $<HTMLInputElement>('mirror').checked && partner !== selected;
  regions[selected] = r;
  if (both) regions[partner] = r;
  if (rigging) {
    rigging.regions = { ...regions };
    rigging.recompute(both ? [selected, partner] : [selected]);
    if (isLid(selected)) blinkCache = null;
  }
  refresh();
}
for (const el of Object.values(regionInputs)) el.addEventListener('input', onRegionInput);
$('heat').addEventListener('change', () => refresh());
$('blink').addEventListener('input', () => {
  updatePreview();
  view.render();
});

function refresh(): void {
  const placed = new Set(FEATURES.filter((f) => anchors[f]));
  const current = guided !== null ? order()[guided]! : selected;
  highlight(current, placed);
  $('hint').textContent =
    guided !== null
      ? `Click: ${current} — ${ANCHOR_HINTS[current]}`
      : `${selected}: ${ANCHOR_HINTS[selected]}`;
  for (const [f, b] of listButtons) {
    b.classList.toggle('placed', placed.has(f));
    b.setAttribute('aria-pressed', String(f === selected));
  }
  const r = regions[selected];
  $('region-name').textContent = selected;
  regionInputs.radius.value = String(r.radius * 1000);
  regionInputs.peak.value = String(r.peak);
  regionInputs.falloff.value = String(r.falloff);
  regionInputs.side.value = r.side;
  regionInputs.avoidLids.checked = r.avoidLids;
  $('radius-out').textContent = `${(r.radius * 1000).toFixed(1)} mm`;
  $('peak-out').textContent = r.peak.toFixed(2);
  $('falloff-out').textContent = r.falloff.toFixed(2);
  $('region-source').textContent = rigging
    ? rigging.fromFile.has(selected)
      ? 'weights: kept from the file (edit a setting or move the anchor to recompute)'
      : `weights: computed, ${rigging.welded[selected].filter((w) => w > 0).length} vertices`
    : 'weights: place all 18 anchors first';
  for (const id of ['auto', 'guided']) $<HTMLButtonElement>(id).disabled = !loaded;
  for (const id of ['export-glb', 'export-rig']) $<HTMLButtonElement>(id).disabled = !rigging;
  const markers: EditorMarker[] = FEATURES.filter((f) => anchors[f]).map((f) => ({
    position: anchors[f]!,
    color: f === current ? 0xffd54a : 0xff2bd6,
    selected: f === current,
  }));
  view.setMarkers(markers);
  document.body.dataset['state'] = rigging ? 'rigged' : loaded ? 'loaded' : 'empty';
  updateHeat();
  updatePreview();
  view.render();
}

// ---- export ----
const baseName = () => (loaded?.name ?? 'head').replace(/\.(glb|gltf)$/i, '').replace(/-rigged$/, '');
function download(name: string, data: BlobPart, type: string): void {
  const url = URL.createObjectURL(new Blob([data], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

async function exportGlb(): Promise<Uint8Array> {
  const L = loaded!;
  const doc = await L.reload();
  const source = readHead(doc, L.transform);
  writeRiggedHead(source, rigging!.output());
  return io.writeBinary(doc);
}

function rigJson() {
  const L = loaded!;
  const out = rigging!.output();
  const p = out.pivots;
  const mid: Vec3 = [
    (p.eyeLeft[0] + p.eyeRight[0]) / 2,
    (p.eyeLeft[1] + p.eyeRight[1]) / 2,
    (p.eyeLeft[2] + p.eyeRight[2]) / 2,
  ];
  const rel = (q: Vec3): Vec3 => [q[0] - mid[0], q[1] - mid[1], q[2] - mid[2]];
  return editorRigJson({
    head:
      baseName()
        .toLowerCase()
        .replace(/[^a-z0-9-]+/g, '-') || 'head',
    glb: `${baseName()}-rigged.glb`,
    sourceTransform: compose(translation(-mid[0], -mid[1], -mid[2]), L.transform),
    anchors: Object.fromEntries(
      FEATURES.map((f) => [f, rel(rigging!.anchors[f])]),
    ) as unknown as AnchorPositions,
    regions: rigging!.regions,
    fromFile: rigging!.fromFile,
    pivots: { neck: rel(p.neck), eyeLeft: rel(p.eyeLeft), eyeRight: rel(p.eyeRight) },
    eyeRadius: out.eyeRadius,
    lidAngles: rigging!.lidAngles(),
  });
}

// ---- events ----
const guard = (fn: () => Promise<void> | void) => async () => {
  try {
    await fn();
  } catch (e) {
    status(e instanceof Error ? e.message : String(e), true);
  }
};
$('file').addEventListener(
  'change',
  guard(async () => {
    for (const f of $<HTMLInputElement>('file').files ?? []) await openFile(f);
  }),
);
$('load-url').addEventListener(
  'click',
  guard(() => openUrl($<HTMLInputElement>('url').value)),
);
for (const b of document.querySelectorAll<HTMLButtonElement>('[data-bundled]'))
  b.addEventListener(
    'click',
    guard(() => openUrl(`heads/${b.dataset['bundled']}.glb`, `heads/${b.dataset['bundled']}.rig.json`)),
  );
$('rescale').addEventListener(
  'click',
  guard(() => {
    if (loaded) transformBy(scaling(checkScale(loaded.mesh.positions).rescale));
  }),
);
for (const b of document.querySelectorAll<HTMLButtonElement>('[data-rot]'))
  b.addEventListener(
    'click',
    guard(() => {
      const [axis, deg] = b.dataset['rot']!.split(':') as ['x' | 'y' | 'z', string];
      transformBy(rotation(axis, Number(deg)));
    }),
  );
$('auto').addEventListener(
  'click',
  guard(() => {
    const a = autoPlace(loaded!.mesh);
    loaded!.midlineX = a.midlineX;
    setAnchors(a.anchors, false);
    guided = null;
    status(
      `anchors placed automatically (template scale ${a.scale.toFixed(2)}). Check each and move what is off.`,
    );
    refresh();
  }),
);
$('guided').addEventListener('click', () => {
  guided = 0;
  status(`Click: ${order()[0]} — ${ANCHOR_HINTS[order()[0]!]}`);
  refresh();
});
$('export-glb').addEventListener(
  'click',
  guard(async () => {
    download(`${baseName()}-rigged.glb`, (await exportGlb()) as BlobPart, 'model/gltf-binary');
    status('rigged .glb exported.');
  }),
);
$('export-rig').addEventListener(
  'click',
  guard(() => {
    download(`${baseName()}-rigged.rig.json`, `${JSON.stringify(rigJson(), null, 2)}\n`, 'application/json');
    status('rig JSON exported.');
  }),
);

let down: { x: number; y: number } | null = null;
canvas.addEventListener('pointerdown', (e) => (down = { x: e.clientX, y: e.clientY }));
canvas.addEventListener('pointerup', (e) => {
  if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 4) {
    const r = canvas.getBoundingClientRect();
    onPick(e.clientX - r.left, e.clientY - r.top);
  }
  down = null;
});
const stage = $('stage');
stage.addEventListener('dragover', (e) => {
  e.preventDefault();
  stage.classList.add('drag');
});
stage.addEventListener('dragleave', () => stage.classList.remove('drag'));
stage.addEventListener('drop', (e) => {
  e.preventDefault();
  stage.classList.remove('drag');
  const files = [...(e.dataTransfer?.files ?? [])].sort(
    (a, b) => Number(/\.json$/i.test(a.name)) - Number(/\.json$/i.test(b.name)),
  );
  void guard(async () => {
    for (const f of files) await openFile(f);
  })();
});

function resize(): void {
  view.setSize(canvas.clientWidth, canvas.clientHeight);
  view.render();
}
new ResizeObserver(resize).observe(canvas);

/** Hooks for tests and scripting: where an anchor is on the canvas, and the current state. */
(window as unknown as { emofaceRigEditor: unknown }).emofaceRigEditor = {
  anchors: () => ({ ...anchors }),
  project: (f: FeatureName) => (anchors[f] ? view.project(anchors[f]) : null),
  state: () => ({
    loaded: loaded?.name ?? null,
    placed: FEATURES.filter((f) => anchors[f]).length,
    fromFile: rigging ? [...rigging.fromFile] : [],
    transform: loaded?.transform ?? null,
  }),
};

const params = new URLSearchParams(location.search);
const headParam = params.get('head');
if (headParam) void guard(() => openUrl(headParam, params.get('rig') ?? undefined))();
refresh();
