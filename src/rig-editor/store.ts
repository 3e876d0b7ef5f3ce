/**
 * A minimal store, after zustand's vanilla core: state is replaced (never mutated) by `setState`, and
 * every `subscribe` listener hears each replacement. No DOM: the rig editor's state and actions
 * (state.ts, actions.ts) run and are tested in node; the page's panels subscribe to it.
 */

/** A listener: the state after and before a change. */
export type Listener<T> = (state: T, previous: T) => void;

/** State holder with change notification. */
export interface Store<T> {
  /** The current state. */
  getState(): T;
  /**
   * Replaces the state by `{ ...state, ...partial }` (or what `partial(state)` returns), then calls the
   * listeners. A partial that changes nothing still notifies (the rig editor mutates its weights in place
   * and bumps a version number instead; see `EditorState.weightsVersion`).
   */
  setState(partial: Partial<T> | ((state: T) => Partial<T>)): void;
  /** Calls `listener` after each change; returns the unsubscribe function. */
  subscribe(listener: Listener<T>): () => void;
}

/** Creates a store holding `initial`. */
export function createStore<T extends object>(initial: T): Store<T> {
  let state = initial;
  const listeners = new Set<Listener<T>>();
  return {
    getState: () => state,
    setState(partial) {
      const previous = state;
      const next = typeof partial === 'function' ? partial(state) : partial;
      state = { ...state, ...next };
      for (const l of listeners) l(state, previous);
    },
    subscribe(listener) {
      listeners.add(listener);
      return () => listeners.delete(listener);
    },
  };
}

/**
 * Calls `run(state)` now and after each change that alters what `select` picks out (its entries compared
 * with `Object.is`, as zustand's `shallow`). Returns the unsubscribe function. This is how a panel
 * redraws only when its part of the state changed.
 */
export function watch<T, D extends readonly unknown[]>(
  store: Store<T>,
  select: (state: T) => D,
  run: (state: T) => void,
): () => void {
  let deps = select(store.getState());
  run(store.getState());
  return store.subscribe((state) => {
    const next = select(state);
    if (next.length === deps.length && next.every((d, i) => Object.is(d, deps[i]))) return;
    deps = next;
    run(state);
  });
}
