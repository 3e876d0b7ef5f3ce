/**
 * The viewer (index.html): pick a head, drive it with expression sliders, PAD sliders and timed events,
 * watch the emotion model's intensities and mood, toggle idle motion, switch camera presets, show the
 * anchors, switch the light preset (studio / flat) and the deformation (regions / sculpted), take a
 * screenshot.
 */
import {
  BASIC_EXPRESSIONS,
  BLENDED_EXPRESSIONS,
  EmotionModel,
  addScaled,
  blend,
  createField,
  createIdle,
  IDLE_REST,
} from '../engine/index.js';
import {
  applyFeatureDisplacements,
  applyIdle,
  createAnchorOverlay,
  createFaceRenderer,
  isDeformation,
  loadHead,
  parseLightPreset,
  type Deformation,
  type AnchorOverlay,
  type HeadRig,
} from '../render/index.js';
import { EXPRESSION_COLOURS, createIntensityPlot } from './plot.js';

const IDS = [...BASIC_EXPRESSIONS, ...BLENDED_EXPRESSIONS];

interface RigJson {
  anchors: { feature: string; position: [number, number, number] }[];
}

const NO_OVERLAY: AnchorOverlay = { setVisible() {}, update() {}, dispose() {} } as unknown as AnchorOverlay;

const el = <T extends HTMLElement>(sel: string) => document.querySelector<T>(sel)!;

/** Starts the viewer in the page. */
export async function startViewer(): Promise<void> {
  const canvas = el<HTMLCanvasElement>('#face');
  const face = createFaceRenderer(canvas, { background: 0x808080 });
  const model = new EmotionModel({ mood: { gain: 5 } });
  const idle = createIdle({ seed: 1 });
  const sliders = new Map<string, number>();
  const plot = createIntensityPlot(el<HTMLCanvasElement>('#plot'), IDS);
  const field = createField();
  const scratch = createField();
  const cache = new Map<
    string,
    Promise<{ head: HeadRig; anchors: readonly (readonly [number, number, number])[] }>
  >();
  let current: { head: HeadRig; overlay: AnchorOverlay } | null = null;
  let idleOn = true;
  let overlayOn = false;
  let gain = 2.4;
  const params = new URLSearchParams(location.search);
  const asked = params.get('deformation');
  let deformation: Deformation = isDeformation(asked) ? asked : 'regions';

  const status = el('#status');
  /** The bundled heads by name; anything else is a URL of a head or avatar file (.glb, .vrm). */
  const BUNDLED: Readonly<Record<string, string>> = { avatar: 'avatars/mh-arkit.glb' };
  const load = (name: string, bytes?: ArrayBuffer) => {
    const key = `${deformation} ${name}`;
    let p = bytes ? undefined : cache.get(key);
    if (!p) {
      const url = BUNDLED[name] ?? (name === 'male' || name === 'female' ? `heads/${name}.glb` : name);
      const rigJson = url === `heads/${name}.glb` ? `heads/${name}.rig.json` : null;
      p = Promise.all([
        loadHead(bytes ?? url, { name, deformation }),
        // Avatars carry no rig JSON; their anchors are in the fitted map (`npm run retarget`).
        rigJson
          ? fetch(rigJson).then((r) => {
              if (!r.ok) throw new Error(`${rigJson}: HTTP ${r.status}`);
              return r.json() as Promise<RigJson>;
            })
          : Promise.resolve({ anchors: [] } as RigJson),
      ]).then(([head, rig]) => ({
        head,
        anchors: head.arkit ? head.arkit.anchors : rig.anchors.map((a) => a.position),
      }));
      if (!bytes) cache.set(key, p);
      p.catch(() => cache.delete(key));
    }
    return p;
  };
  const setHead = async (name: string, bytes?: ArrayBuffer) => {
    status.textContent = `Loading ${name}…`;
    let loaded;
    try {
      loaded = await load(name, bytes);
    } catch (e) {
      // One line naming what is missing; the head shown before stays (nothing half-renders).
      status.textContent = e instanceof Error ? e.message : String(e);
      document.body.dataset.error = status.textContent;
      return;
    }
    const { head, anchors } = loaded;
    delete document.body.dataset.error;
    current?.overlay.dispose();
    const overlay = anchors.length === 18 ? createAnchorOverlay(head, anchors) : NO_OVERLAY;
    overlay.setVisible(overlayOn);
    current = { head, overlay };
    face.setHead(head);
    // An ARKit avatar with no map in its file: the map was solved at load (or found cached).
    const solved = head.arkit?.solved;
    status.textContent = solved
      ? `ARKit map ${solved.from === 'solved' ? 'solved at load' : `from the ${solved.from === 'memory' ? 'page' : 'browser'} cache`} (${Math.round(solved.ms)} ms)`
      : '';
    if (solved) document.body.dataset.arkitMap = solved.from;
    else delete document.body.dataset.arkitMap;
    document.body.dataset.head = name;
    document.body.dataset.deformation = head.sculpted ? 'sculpted' : 'regions';
  };

  // Controls.
  el<HTMLSelectElement>('#head').addEventListener(
    'change',
    (e) => void setHead((e.target as HTMLSelectElement).value),
  );
  el<HTMLInputElement>('#open').addEventListener('change', (e) => {
    const file = (e.target as HTMLInputElement).files?.[0];
    if (file) void file.arrayBuffer().then((b) => setHead(file.name, b));
  });
  el<HTMLSelectElement>('#light').addEventListener('change', (e) => {
    const light = parseLightPreset((e.target as HTMLSelectElement).value, 'Light');
    face.setLight(light);
    document.body.dataset.light = light;
  });
  document.body.dataset.light = face.light;
  const deformationSelect = el<HTMLSelectElement>('#deformation');
  deformationSelect.value = deformation;
  deformationSelect.addEventListener('change', () => {
    deformation = isDeformation(deformationSelect.value) ? deformationSelect.value : 'regions';
    // The same head again, through the other deformation (sculpted fetches its companion file once).
    if (document.body.dataset.head) void setHead(document.body.dataset.head);
  });
  const sliderBox = el('#sliders');
  for (const id of IDS) {
    const row = document.createElement('label');
    row.className = 'slider';
    row.innerHTML = `<span class="swatch"></span><span class="name">${id}</span><input type="range" min="0" max="1" step="0.01" value="0" aria-label="${id}"><output>0.00</output>`;
    // Set through the CSSOM: the server's CSP (style-src 'self') blocks style="" attributes.
    row.querySelector<HTMLElement>('.swatch')!.style.background = EXPRESSION_COLOURS[id] ?? '';
    const input = row.querySelector('input')!;
    const out = row.querySelector('output')!;
    input.addEventListener('input', () => {
      sliders.set(id, Number(input.value));
      out.textContent = Number(input.value).toFixed(2);
    });
    sliderBox.append(row);
  }
  const gainInput = el<HTMLInputElement>('#gain');
  gainInput.addEventListener('input', () => {
    gain = Number(gainInput.value);
    el('#gain-out').textContent = gain.toFixed(1);
  });
  el('#reset').addEventListener('click', () => {
    sliderBox.querySelectorAll('input').forEach((i) => {
      i.value = '0';
      i.dispatchEvent(new Event('input'));
    });
  });
  const pad = [0, 0, 0];
  (['p', 'a', 'd'] as const).forEach((k, i) => {
    const input = el<HTMLInputElement>(`#pad-${k}`);
    input.addEventListener('input', () => {
      pad[i] = Number(input.value);
      el(`#pad-${k}-out`).textContent = pad[i]!.toFixed(2);
      model.setPAD(pad[0]!, pad[1]!, pad[2]!);
    });
  });
  const events = el('#events');
  for (const id of IDS) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = `${id} 0.3`;
    b.style.borderColor = EXPRESSION_COLOURS[id]!;
    b.addEventListener('click', () =>
      model.trigger(id, Number(el<HTMLInputElement>('#event-intensity').value)),
    );
    events.append(b);
  }
  el<HTMLInputElement>('#event-intensity').addEventListener('input', (e) => {
    const v = Number((e.target as HTMLInputElement).value).toFixed(1);
    events.querySelectorAll('button').forEach((b, i) => (b.textContent = `${IDS[i]} ${v}`));
  });
  el<HTMLInputElement>('#idle').addEventListener(
    'change',
    (e) => (idleOn = (e.target as HTMLInputElement).checked),
  );
  el<HTMLInputElement>('#overlay').addEventListener('change', (e) => {
    overlayOn = (e.target as HTMLInputElement).checked;
    current?.overlay.setVisible(overlayOn);
  });
  document.querySelectorAll<HTMLButtonElement>('[data-view]').forEach((b) =>
    b.addEventListener('click', () => {
      const [distance, view] = b.dataset.view!.split(':');
      face.setView({ distance: Number(distance), view: view as 'frontal' | 'lateral' });
      document
        .querySelectorAll('[data-view]')
        .forEach((x) => x.setAttribute('aria-pressed', String(x === b)));
    }),
  );
  el('#screenshot').addEventListener('click', () => {
    face.render();
    const a = document.createElement('a');
    a.href = canvas.toDataURL('image/png');
    a.download = `emoface-${document.body.dataset.head}.png`;
    a.click();
  });

  const resize = () => {
    const r = canvas.getBoundingClientRect();
    face.setSize(Math.max(1, Math.round(r.width)), Math.max(1, Math.round(r.height)));
  };
  new ResizeObserver(resize).observe(canvas);
  resize();

  // ?head=<url> opens a head or avatar file (glb or vrm, compressed or not) instead of the male head.
  // ?deformation=sculpted starts with the sculpted face units.
  await setHead(params.get('head') ?? 'male');

  // The loop: the caller (this page) owns time.
  let last: number | null = null;
  let start: number | null = null;
  let plotClock = 0;
  const frame = (ts: number) => {
    requestAnimationFrame(frame);
    start ??= ts;
    const dt = last === null ? 0 : Math.min(0.1, (ts - last) / 1000);
    last = ts;
    model.update(dt);
    model.field(field);
    blend(Object.fromEntries(sliders), { out: scratch });
    addScaled(field, scratch, gain);
    if (current) {
      applyFeatureDisplacements(current.head, field);
      applyIdle(current.head, idleOn ? idle.sample((ts - start) / 1000) : IDLE_REST);
      current.overlay.update(field);
    }
    face.render();
    plotClock += dt;
    if (plotClock >= 1 / 30) {
      plotClock = 0;
      plot.push(model.time, model.emotions(), model.mood());
      plot.draw();
    }
  };
  requestAnimationFrame(frame);
  document.body.dataset.ready = 'true';
}
