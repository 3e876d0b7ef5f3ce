/** Small DOM helpers shared by the rig editor's panels. */
import type { EditorStore } from '../actions.js';

/** The element of rig.html with this id. @throws Error naming the id when the page lacks it */
export function byId<T extends HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`rig.html has no element #${id}`);
  return el as T;
}

/** Wraps a handler so that what it throws (or rejects with) shows in the status line as a warning. */
export const guard = (store: EditorStore, fn: () => Promise<void> | void) => async (): Promise<void> => {
  try {
    await fn();
  } catch (e) {
    store.actions.fail(e);
  }
};
