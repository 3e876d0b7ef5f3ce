/**
 * The rig editor's state, and what is read from it (which anchor is current, the export). Pure: no DOM,
 * no three.js; the actions that change it are in actions.ts, the page panels that show it in panels/.
 */
import type { Document } from '@gltf-transform/core';
import { EXPRESSION_IDS, FEATURES, type FeatureName } from '../engine/index.js';
import { compose, translation, type Affine } from '../rig/affine.js';
import { editorRigJson, type EditorRigJson, type ImportedRig } from '../rig/format.js';
import { readHead, writeRiggedHead, type HeadSource } from '../rig/gltf.js';
import type { WeldedMesh } from '../rig/mesh.js';
import { DEFAULT_REGIONS, guidedOrder, type RegionSettings } from '../rig/params.js';
import type { HeadRigging } from '../rig/rigging.js';
import type { AnchorPositions, Vec3 } from '../rig/weights.js';
import type { EditorArkit } from '../rig/arkit-edit.js';

/** The head being rigged. Replaced (not mutated) whenever it is re-read under a new correction. */
export interface LoadedHead {
  /** File name, e.g. `plainhead.glb`. */
  readonly name: string;
  /** Reads the file again (the export rewrites a fresh copy). */
  readonly reload: () => Promise<Document>;
  readonly doc: Document;
  /** Scale and orientation correction applied after the file's node transforms. */
  readonly transform: Affine;
  readonly source: HeadSource;
  /** The rigged primitives welded into one surface. */
  readonly mesh: WeldedMesh;
  /** x of the mirror plane (m): the middle of the bounds, or the auto-placement's midline. */
  readonly midlineX: number;
}

/** What the heat map shows: the selected region, the largest weight of all, or nothing. */
export type HeatMode = 'selected' | 'all' | 'off';

/** The status line. */
export interface Status {
  readonly message: string;
  /** Shown as a warning (errors). */
  readonly warn: boolean;
}

/** Everything the editor knows. */
export interface EditorState {
  readonly head: LoadedHead | null;
  /** Anchors placed so far (m, working frame). */
  readonly anchors: Partial<Record<FeatureName, Vec3>>;
  readonly regions: Readonly<Record<FeatureName, RegionSettings>>;
  /**
   * The weights, once all 18 anchors are placed. Recomputed in place (a region's weights take seconds to
   * redo from scratch), so a change bumps {@link weightsVersion} rather than replacing it.
   */
  readonly rigging: HeadRigging | null;
  /** Bumped whenever {@link rigging}'s weights change (new rigging, or an in-place recompute). */
  readonly weightsVersion: number;
  /** Bumped when the blink shape must be recomputed (new rigging, a moved anchor, a lid region edit). */
  readonly blinkVersion: number;
  /** The features whose weights were the file's when the rigging was last built. */
  readonly fileFeatures: ReadonlySet<FeatureName>;
  /** The anchor the list, the region panel and a click on the head apply to. */
  readonly selected: FeatureName;
  /** Position in {@link placementOrder} during *Place in order*, else null. */
  readonly guided: number | null;
  /** A rig JSON read before its head, applied when the head opens. */
  readonly pendingRig: ImportedRig | null;
  /** *mirror L/R*: left-side edits apply to the right side too. */
  readonly mirror: boolean;
  /** Preview intensity per expression id (gain 0–3). */
  readonly intensities: Readonly<Record<string, number>>;
  /** Preview blink, 0 (open) to 1 (closed). */
  readonly blink: number;
  readonly heat: HeatMode;
  /** The status line; null before anything happened (the page's own text shows). */
  readonly status: Status | null;
  /** For an ARKit avatar: its fitted map (src/rig/arkit-edit.ts), refitted after anchor corrections; else null. */
  readonly arkit: EditorArkit | null;
}

/** The state of a fresh editor (page defaults: mirror on, heat map of the selected region). */
export function initialState(): EditorState {
  return {
    head: null,
    anchors: {},
    regions: { ...DEFAULT_REGIONS },
    rigging: null,
    weightsVersion: 0,
    blinkVersion: 0,
    fileFeatures: new Set(),
    selected: 'Nostrils',
    guided: null,
    pendingRig: null,
    mirror: true,
    intensities: Object.fromEntries(EXPRESSION_IDS.map((e) => [e, 0])),
    blink: 0,
    heat: 'selected',
    status: null,
    arkit: null,
  };
}

/** True when all 18 anchors are placed. */
export function complete(a: Partial<Record<FeatureName, Vec3>>): a is AnchorPositions {
  return FEATURES.every((f) => a[f]);
}

/** The order of *Place in order* (10 clicks with mirroring, 18 without). */
export const placementOrder = (s: EditorState): readonly FeatureName[] => guidedOrder(s.mirror);

/** The anchor a click places now: the next one in the guided order, else the selected one. */
export function currentFeature(s: EditorState): FeatureName {
  return s.guided !== null ? placementOrder(s)[s.guided]! : s.selected;
}

/** The features with an anchor, in Table 1 order. */
export function placedFeatures(s: EditorState): FeatureName[] {
  return FEATURES.filter((f) => s.anchors[f]);
}

/** The file name without extension or `-rigged`, e.g. `plainhead`; `head` before a head is loaded. */
export function baseName(s: EditorState): string {
  return (s.head?.name ?? 'head').replace(/\.(glb|gltf)$/i, '').replace(/-rigged$/, '');
}

function rigged(s: EditorState): { head: LoadedHead; rigging: HeadRigging } {
  if (!s.head || !s.rigging) throw new Error('nothing to export: load a head and place all 18 anchors first');
  return { head: s.head, rigging: s.rigging };
}

/** The rigged head as a fresh glTF document (the file re-read, rigged, and ready to write). */
export async function riggedDocument(s: EditorState): Promise<Document> {
  const { head, rigging } = rigged(s);
  const doc = await head.reload();
  const source = readHead(doc, head.transform);
  writeRiggedHead(source, rigging.output());
  return doc;
}

/** The rig JSON of the export (positions in the exported head frame: origin between the eye pivots). */
export function rigJson(s: EditorState): EditorRigJson {
  const { head, rigging } = rigged(s);
  const out = rigging.output();
  const p = out.pivots;
  const mid: Vec3 = [
    (p.eyeLeft[0] + p.eyeRight[0]) / 2,
    (p.eyeLeft[1] + p.eyeRight[1]) / 2,
    (p.eyeLeft[2] + p.eyeRight[2]) / 2,
  ];
  const rel = (q: Vec3): Vec3 => [q[0] - mid[0], q[1] - mid[1], q[2] - mid[2]];
  const name = baseName(s);
  return editorRigJson({
    head: name.toLowerCase().replace(/[^a-z0-9-]+/g, '-') || 'head',
    glb: `${name}-rigged.glb`,
    sourceTransform: compose(translation(-mid[0], -mid[1], -mid[2]), head.transform),
    anchors: Object.fromEntries(
      FEATURES.map((f) => [f, rel(rigging.anchors[f])]),
    ) as unknown as AnchorPositions,
    regions: rigging.regions,
    fromFile: rigging.fromFile,
    pivots: { neck: rel(p.neck), eyeLeft: rel(p.eyeLeft), eyeRight: rel(p.eyeRight) },
    eyeRadius: out.eyeRadius,
    lidAngles: rigging.lidAngles(),
  });
}
