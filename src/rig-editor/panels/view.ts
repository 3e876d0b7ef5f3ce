/**
 * The 3D view (`#view`): the head (re-framed whenever it is re-read), the anchor markers, the heat map
 * and the previewed expression, drawn by src/render's editor view. A click that does not move the mouse
 * (a drag orbits) places the current anchor.
 */
import { FEATURES } from '../../engine/index.js';
import type { EditorMarker, EditorView } from '../../render/editor.js';
import { VIEW_TARGET } from '../../render/view.js';
import { bodyScale, HEAD_CROP, headOfBody } from '../../rig/body.js';
import { bounds } from '../../rig/mesh.js';
import { sourceEyes } from '../../rig/rigging.js';
import type { EditorStore } from '../actions.js';
import { expressionMix, heatWeights, posedPositions, type BlinkShape } from '../pose.js';
import { baseTextures, skinInputs, tableField } from '../skin-input.js';
import { currentFeature, type EditorState } from '../state.js';

/** True when `next` differs from `last` in any entry (`Object.is`); remembers `next`. */
function differ(): (next: readonly unknown[]) => boolean {
  let last: readonly unknown[] | null = null;
  return (next) => {
    const changed = !last || next.some((d, i) => !Object.is(d, last![i]));
    last = next;
    return changed;
  };
}

/** How far the camera starts from the face (m): a 0.25 m head fills most of the view. */
const FACE_DISTANCE = 0.75;

/**
 * Points the camera at the face. A full body (1.0–2.3 m) is framed by its face as the viewer's
 * camera presets frame one: at {@link VIEW_TARGET} from the midpoint of its eyes (the head frame's
 * origin), from +z, here at {@link FACE_DISTANCE} — scroll to zoom out to the whole body. A body without
 * eyes is framed by its top 0.3 m, a head by its bounds (from +z, a little above the middle).
 */
function frameHead(view: EditorView, head: NonNullable<EditorState['head']>): void {
  const body = bodyScale(head.mesh.positions);
  const eyes = body && sourceEyes(head.source);
  if (body && eyes) {
    const u = 1 / body.scale; // metres to the file's units
    const mid = [0, 1, 2].map((d) => (eyes.left[d]! + eyes.right[d]!) / 2);
    view.frame(
      [mid[0]! + VIEW_TARGET[0] * u, mid[1]! + VIEW_TARGET[1] * u, mid[2]! + VIEW_TARGET[2] * u],
      FACE_DISTANCE * u,
    );
    return;
  }
  const positions = body
    ? headOfBody(head.mesh.positions, head.mesh.indices, HEAD_CROP / body.scale).positions
    : head.mesh.positions;
  const { min, max } = bounds(positions);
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

/** Draws the state into `view` after each change that shows, and wires picking and resizing. */
export function mountView(store: EditorStore, view: EditorView, canvas: HTMLCanvasElement): () => void {
  const meshesChanged = differ();
  const markersChanged = differ();
  const heatChanged = differ();
  const poseChanged = differ();
  let blink: { version: number; shape: BlinkShape } | null = null;

  const draw = (s: EditorState): void => {
    const current = currentFeature(s);
    const source = s.head?.source ?? null;
    let dirty = false;
    if (meshesChanged([source]) && s.head) {
      const L = s.head;
      const all = [...L.source.primitives, ...L.source.eyes.left, ...L.source.eyes.right];
      view.setMeshes(
        all.map((p) => ({
          positions: p.positions,
          indices: p.indices,
          color: p.color,
          vertexColors: p.vertexColors,
        })),
      );
      frameHead(view, L);
      const skins = skinInputs(L.source);
      skins.forEach((input, i) => {
        if (input) void view.setSkin(i, input).then(() => view.render());
      });
      // The avatar's own textures where the heads build's skin does not apply.
      baseTextures(all).forEach((input, i) => {
        if (input && !skins[i]) void view.setTexture(i, input).then(() => view.render());
      });
      dirty = true;
    }
    if (markersChanged([s.anchors, current])) {
      const markers: EditorMarker[] = FEATURES.filter((f) => s.anchors[f]).map((f) => ({
        position: s.anchors[f]!,
        color: f === current ? 0xffd54a : 0xff2bd6,
        selected: f === current,
      }));
      view.setMarkers(markers);
      dirty = true;
    }
    if (heatChanged([source, s.rigging, s.weightsVersion, s.heat, s.selected]) && source) {
      heatWeights(source, s.rigging, s.heat, s.selected).forEach((w, i) => view.setHeat(i, w));
      dirty = true;
    }
    if (
      poseChanged([source, s.rigging, s.weightsVersion, s.intensities, s.blink, s.blinkVersion]) &&
      source
    ) {
      if (s.rigging && s.blink > 0 && blink?.version !== s.blinkVersion)
        blink = { version: s.blinkVersion, shape: s.rigging.blink() };
      const disp = s.rigging ? expressionMix(s.intensities) : [];
      const shape = s.rigging && s.blink > 0 ? blink!.shape : null;
      posedPositions(source, s.rigging, disp, s.blink, shape).forEach((p, i) => view.setPositions(i, p));
      view.setWrinkles(tableField(disp));
      dirty = true;
    }
    if (dirty) view.render();
  };
  draw(store.getState());
  const off = store.subscribe((s) => draw(s));

  let down: { x: number; y: number } | null = null;
  canvas.addEventListener('pointerdown', (e) => (down = { x: e.clientX, y: e.clientY }));
  canvas.addEventListener('pointerup', (e) => {
    if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 4) {
      const head = store.getState().head;
      const r = canvas.getBoundingClientRect();
      // Only the rigged primitives are picked: through the eyeballs onto the lids.
      const hit = head && view.pick(e.clientX - r.left, e.clientY - r.top, head.source.primitives.length);
      if (hit) store.actions.place(hit.point);
    }
    down = null;
  });
  const resize = new ResizeObserver(() => {
    view.setSize(canvas.clientWidth, canvas.clientHeight);
    view.render();
  });
  resize.observe(canvas);
  return () => {
    off();
    resize.disconnect();
  };
}
