/**
 * `window.emofaceRigEditor`: hooks for tests and scripting (tests/e2e/rig-editor.test.ts): where an
 * anchor is on the canvas, and a summary of the state.
 */
import type { FeatureName } from '../../engine/index.js';
import type { EditorView } from '../../render/editor.js';
import type { EditorStore } from '../actions.js';
import { placedFeatures } from '../state.js';

/** Installs the hooks on `window`. */
export function mountHooks(store: EditorStore, view: EditorView): void {
  const anchors = () => store.getState().anchors;
  (window as unknown as { emofaceRigEditor: unknown }).emofaceRigEditor = {
    anchors: () => ({ ...anchors() }),
    project: (f: FeatureName) => {
      const p = anchors()[f];
      return p ? view.project(p) : null;
    },
    state: () => {
      const s = store.getState();
      return {
        loaded: s.head?.name ?? null,
        placed: placedFeatures(s).length,
        fromFile: s.rigging ? [...s.rigging.fromFile] : [],
        transform: s.head?.transform ?? null,
        /** Vertices of the file's meshes as read (all primitives, eyes included). */
        vertices: s.head
          ? [...s.head.source.primitives, ...s.head.source.eyes.left, ...s.head.source.eyes.right].reduce(
              (n, p) => n + p.positions.length / 3,
              0,
            )
          : 0,
      };
    },
  };
}
