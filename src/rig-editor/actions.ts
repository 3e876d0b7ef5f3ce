/**
 * What the rig editor can do, as transitions of its {@link EditorState}: open a head (and its rig),
 * correct its scale and orientation, place anchors (automatically, in the guided order, or one at a
 * time), edit regions, and set the preview. {@link createEditorStore} binds them to a {@link Store}.
 * Pure apart from the weights, which {@link HeadRigging} recomputes in place (the state then bumps
 * `weightsVersion`). No DOM: the page's panels call these and draw the state.
 */
import type { Document } from '@gltf-transform/core';
import { EXPRESSION_IDS, FEATURES, type FeatureName } from '../engine/index.js';
import { applyPoint, compose, IDENTITY, rotation, scaling, type Affine } from '../rig/affine.js';
import { arkitAnchorPositions, arkitFaceOf, fitEditorArkit } from '../rig/arkit-edit.js';
import { autoPlace, eyeCentres, mirrorAnchor, snapToVertex } from '../rig/autoplace.js';
import { bodyScale, headOfBody } from '../rig/body.js';
import { checkScale } from '../rig/checks.js';
import type { ImportedRig } from '../rig/format.js';
import { readHead } from '../rig/gltf.js';
import { bounds, weldPrimitives, type WeldedMesh } from '../rig/mesh.js';
import { ANCHOR_HINTS, DEFAULT_REGIONS, isLid, mirrorFeature, type RegionSettings } from '../rig/params.js';
import { HeadRigging } from '../rig/rigging.js';
import type { AnchorPositions, Vec3 } from '../rig/weights.js';
import {
  complete,
  currentFeature,
  initialState,
  placementOrder,
  type EditorState,
  type HeatMode,
  type LoadedHead,
} from './state.js';
import { createStore, type Store } from './store.js';

/** The intensity an expression button previews: the paper's high intensity. */
export const SHOW_INTENSITY = 2.4;

const withStatus = (s: EditorState, message: string, warn = false): EditorState => ({
  ...s,
  status: { message, warn },
});

/** Reads `doc` under `transform`: the source, its welded mesh, and the mirror plane at its middle. */
function readLoaded(
  name: string,
  reload: () => Promise<Document>,
  doc: Document,
  transform: Affine,
): LoadedHead {
  const source = readHead(doc, transform);
  const mesh = weldPrimitives(source.primitives);
  const { min, max } = bounds(mesh.positions);
  return { name, reload, doc, transform, source, mesh, midlineX: (min[0] + max[0]) / 2 };
}

const reread = (h: LoadedHead, transform: Affine): LoadedHead =>
  readLoaded(h.name, h.reload, h.doc, transform);

function requireHead(s: EditorState): LoadedHead {
  if (!s.head) throw new Error('no head loaded: load a .glb first');
  return s.head;
}

/**
 * Builds the weights once all anchors are placed, keeping the file's for the features in `fromFile` when
 * the file has weights for every primitive.
 */
function buildRigging(s: EditorState, fromFile: ReadonlySet<FeatureName>): EditorState {
  const L = requireHead(s);
  if (!complete(s.anchors)) return s;
  const keep = fromFile.size > 0 && L.source.primitives.every((p) => p.fileWeights);
  const rigging = new HeadRigging(L.source, s.anchors, s.regions, { keepFileWeights: keep });
  if (keep) rigging.recompute(FEATURES.filter((f) => !fromFile.has(f)));
  return {
    ...s,
    rigging,
    fileFeatures: new Set(rigging.fromFile),
    weightsVersion: s.weightsVersion + 1,
    blinkVersion: s.blinkVersion + 1,
  };
}

/** Takes a rig's anchors and regions (and its correction, unless the file has pivots), then builds. */
function applyRig(s: EditorState, rig: ImportedRig): EditorState {
  let head = requireHead(s);
  if (rig.sourceTransform && !head.source.pivots) head = reread(head, rig.sourceTransform);
  let n: EditorState = { ...s, head, regions: { ...rig.regions }, anchors: { ...rig.anchors } };
  n = buildRigging(n, rig.fromFile);
  return withStatus(
    n,
    `rig imported (${rig.kind} format): ${n.rigging ? n.rigging.fromFile.size : 0} region(s) kept from the glb, the rest computed.`,
  );
}

/** The mesh auto-placement works on: the head of a full body (its top 0.3 m), else the mesh itself. */
function faceOf(mesh: WeldedMesh): WeldedMesh {
  const body = bodyScale(mesh.positions);
  if (!body) return mesh;
  return weldPrimitives([headOfBody(mesh.positions, mesh.indices, 0.3 / body.scale)]);
}

/** After a head opened: its pending rig, or guessed anchors for a rigged file, or the next step. */
function settleOpened(s: EditorState, rig: ImportedRig | null): EditorState {
  const L = requireHead(s);
  const name = L.name;
  if (rig) return applyRig(s, rig);
  if (L.source.primitives.every((p) => p.fileWeights)) {
    // Already rigged but no rig JSON: guess the anchors, keep the file's weights.
    let n = s;
    try {
      n = { ...n, anchors: { ...autoPlace(faceOf(L.mesh), { eyes: eyeCentres(L.source) }).anchors } };
      n = buildRigging(n, new Set(FEATURES));
      return withStatus(
        n,
        `${name}: rigged file; anchors guessed, weights kept from the file. Import its rig JSON for the real anchors.`,
      );
    } catch {
      return withStatus(n, `${name}: rigged file; place the anchors.`);
    }
  }
  return withStatus(
    s,
    `${name}: ${L.source.primitives.length} primitive(s), ${L.mesh.positions.length / 3} vertices. Check scale and orientation, then place the anchors.`,
  );
}

/** Moves `feature`'s anchor to the vertex nearest `p` (and its mirror image, with *mirror L/R*). */
function placeAt(s: EditorState, feature: FeatureName, p: readonly number[]): EditorState {
  const L = requireHead(s);
  const snapped = snapToVertex(L.mesh, p);
  const anchors: Partial<Record<FeatureName, Vec3>> = { ...s.anchors, [feature]: snapped };
  const partner = mirrorFeature(feature);
  const mirror = s.mirror && partner !== feature;
  if (mirror) anchors[partner] = mirrorAnchor(L.mesh, snapped, L.midlineX);
  const n: EditorState = { ...s, anchors };
  if (!complete(anchors)) return n;
  if (!n.rigging) return buildRigging(n, new Set());
  n.rigging.anchors = { ...anchors } as AnchorPositions;
  n.rigging.recompute(mirror ? [feature, partner] : [feature]);
  return { ...n, weightsVersion: n.weightsVersion + 1, blinkVersion: n.blinkVersion + 1 };
}

/** The editor's actions; each replaces the store's state (see the module comment). */
export interface EditorActions {
  /**
   * Opens a head: `reload()` reads the file (again for the export). Anchors, regions and weights start
   * afresh, then a pending rig is applied, or a rigged file's anchors are guessed.
   */
  openHead(name: string, reload: () => Promise<Document>): Promise<void>;
  /** A rig JSON: applied to the open head, or kept for the next one. */
  openRig(rig: ImportedRig): void;
  /** Keeps `rig` for the head about to open (no status). */
  queueRig(rig: ImportedRig): void;
  /** Applies a scale or orientation correction `op` (working frame) to the head and the anchors. */
  transformBy(op: Affine): void;
  /** Rescales the head to 0.25 m tall (no-op without a head). */
  rescale(): void;
  /** Rotates the head by `degrees` about `axis`. */
  rotate(axis: 'x' | 'y' | 'z', degrees: number): void;
  /** Guesses all 18 anchors from the mesh and computes the weights. */
  autoPlace(): void;
  /** Starts *Place in order*: each click places the next anchor. */
  startGuided(): void;
  /** Selects an anchor (ends *Place in order*). */
  select(feature: FeatureName): void;
  /** A click on the head at `point` (m): places the current anchor (see {@link currentFeature}). */
  place(point: readonly number[]): void;
  /** Sets the selected anchor's region (and its mirror's, with *mirror L/R*); recomputes its weights. */
  setRegion(region: RegionSettings): void;
  setMirror(on: boolean): void;
  setHeat(mode: HeatMode): void;
  /** Preview blink, 0–1. */
  setBlink(amount: number): void;
  /** Preview intensity of one expression (gain 0–3). */
  setIntensity(id: string, intensity: number): void;
  /** Previews only `id` at {@link SHOW_INTENSITY}, or neutral for null. */
  showOnly(id: string | null): void;
  /** ARKit avatar: places the 18 anchors where the fit located them (then correct any by clicking). */
  useArkitAnchors(): void;
  /** ARKit avatar: refits the map, taking the placed anchors that were moved as corrections. */
  refitArkit(): void;
  setStatus(message: string, warn?: boolean): void;
  /** Shows an error (its message) as a warning in the status line. */
  fail(error: unknown): void;
}

/** The editor's store with its actions. */
export interface EditorStore extends Store<EditorState> {
  readonly actions: EditorActions;
}

/** A store holding {@link initialState} (with `overrides`), and its actions. */
export function createEditorStore(overrides: Partial<EditorState> = {}): EditorStore {
  const store = createStore<EditorState>({ ...initialState(), ...overrides });
  const get = store.getState;
  const set = (s: EditorState) => store.setState(s);

  const actions: EditorActions = {
    async openHead(name, reload) {
      set(withStatus(get(), `reading ${name}…`));
      const doc = await reload();
      const s = get();
      const head = readLoaded(name, reload, doc, IDENTITY);
      const opened: EditorState = {
        ...s,
        head,
        anchors: {},
        rigging: null,
        guided: null,
        regions: { ...DEFAULT_REGIONS },
        pendingRig: null,
        arkit: null,
      };
      let settled: EditorState;
      try {
        settled = settleOpened(opened, s.pendingRig);
      } catch (e) {
        set(opened); // the head shows even when its rig cannot be applied
        throw e;
      }
      // An ARKit avatar: fit its map at once (tens of ms); an anchor its shapes cannot place is reported.
      const face = arkitFaceOf(doc);
      if (face) {
        try {
          const arkit = fitEditorArkit(face, name, settled.head!.transform);
          settled = withStatus(
            { ...settled, arkit },
            `${name}: ARKit avatar, ${arkit.fit.retarget.map.shapes.length} shapes fitted (rank ${arkit.fit.retarget.rank}); see 7 · ARKit map.`,
          );
        } catch (e) {
          settled = withStatus(settled, `${name}: ${e instanceof Error ? e.message : String(e)}`, true);
        }
      }
      set({ ...settled, arkit: settled.arkit ?? null });
    },

    openRig(rig) {
      const s = get();
      set(
        s.head
          ? applyRig(s, rig)
          : withStatus({ ...s, pendingRig: rig }, 'rig JSON read; now load its head.'),
      );
    },

    queueRig(rig) {
      set({ ...get(), pendingRig: rig });
    },

    transformBy(op) {
      const s = get();
      if (!s.head) return;
      const head = reread(s.head, compose(op, s.head.transform));
      const moved: Partial<Record<FeatureName, Vec3>> = {};
      for (const f of FEATURES) {
        const p = s.anchors[f];
        if (!p) continue;
        const o = [0, 0, 0];
        applyPoint(op, p[0], p[1], p[2], o);
        moved[f] = snapToVertex(head.mesh, o);
      }
      const keep = s.rigging?.fromFile.size ?? 0;
      let n: EditorState = { ...s, head, anchors: moved, rigging: null };
      if (complete(moved)) n = buildRigging(n, keep > 0 ? s.fileFeatures : new Set());
      set(n);
    },

    rescale() {
      const head = get().head;
      if (head) actions.transformBy(scaling(checkScale(head.mesh.positions).rescale));
    },

    rotate(axis, degrees) {
      actions.transformBy(rotation(axis, degrees));
    },

    autoPlace() {
      const s = get();
      const a = autoPlace(faceOf(requireHead(s).mesh), { eyes: eyeCentres(requireHead(s).source) });
      let n: EditorState = {
        ...s,
        head: { ...requireHead(s), midlineX: a.midlineX },
        anchors: { ...a.anchors },
      };
      n = buildRigging(n, new Set());
      set(
        withStatus(
          { ...n, guided: null },
          `anchors placed automatically (template scale ${a.scale.toFixed(2)}). Check each and move what is off.`,
        ),
      );
    },

    startGuided() {
      const s: EditorState = { ...get(), guided: 0 };
      const first = placementOrder(s)[0]!;
      set(withStatus(s, `Click: ${first} — ${ANCHOR_HINTS[first]}`));
    },

    select(feature) {
      set(
        withStatus(
          { ...get(), selected: feature, guided: null },
          `${feature}: ${ANCHOR_HINTS[feature]}. Click on the head to move it.`,
        ),
      );
    },

    place(point) {
      const s = get();
      if (!s.head) return;
      const f = currentFeature(s);
      let n: EditorState = { ...placeAt(s, f, point), selected: f };
      if (n.guided === null) n = withStatus(n, `${f} moved.`);
      else if (n.guided + 1 < placementOrder(n).length) n = { ...n, guided: n.guided + 1 };
      else
        n = withStatus(
          { ...n, guided: null },
          'all 18 anchors placed (the right side mirrored). Select one to move it or edit its region.',
        );
      set(n);
    },

    setRegion(region) {
      const s = get();
      const sel = s.selected;
      const partner = mirrorFeature(sel);
      const both = s.mirror && partner !== sel;
      // The form edits only some settings: keep the rest (kind, midlineFade) of each region.
      const regions = { ...s.regions, [sel]: { ...s.regions[sel], ...region } };
      if (both) regions[partner] = { ...s.regions[partner], ...region };
      let n: EditorState = { ...s, regions };
      if (n.rigging) {
        n.rigging.regions = { ...regions };
        n.rigging.recompute(both ? [sel, partner] : [sel]);
        n = {
          ...n,
          weightsVersion: n.weightsVersion + 1,
          blinkVersion: isLid(sel) ? n.blinkVersion + 1 : n.blinkVersion,
        };
      }
      set(n);
    },

    setMirror: (mirror) => set({ ...get(), mirror }),
    setHeat: (heat) => set({ ...get(), heat }),
    setBlink: (blink) => set({ ...get(), blink }),

    setIntensity(id, intensity) {
      const s = get();
      set({ ...s, intensities: { ...s.intensities, [id]: intensity } });
    },

    showOnly(id) {
      set({
        ...get(),
        intensities: Object.fromEntries(EXPRESSION_IDS.map((e) => [e, e === id ? SHOW_INTENSITY : 0])),
      });
    },

    useArkitAnchors() {
      const s = get();
      if (!s.arkit) return;
      const anchors = arkitAnchorPositions(s.arkit.fit, requireHead(s).transform);
      const n = buildRigging({ ...s, anchors: { ...anchors }, guided: null }, new Set());
      set(
        withStatus(
          n,
          'anchors placed where the ARKit fit located them. Select one and click the head to correct it, then Refit.',
        ),
      );
    },

    refitArkit() {
      const s = get();
      if (!s.arkit) return;
      const head = requireHead(s);
      const arkit = fitEditorArkit(s.arkit.face, head.name, head.transform, s.anchors);
      const which = arkit.corrected.length
        ? ` with ${arkit.corrected.length} corrected anchor(s): ${arkit.corrected.join(', ')}`
        : ' (no anchor corrected)';
      set(withStatus({ ...s, arkit }, `ARKit map refitted${which}.`));
    },

    setStatus: (message, warn = false) => set(withStatus(get(), message, warn)),
    fail: (error) => set(withStatus(get(), error instanceof Error ? error.message : String(error), true)),
  };
  return { ...store, actions };
}
