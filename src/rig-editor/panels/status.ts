/** The status line (`#status`) and the page's `data-state` (empty, loaded, rigged) on `<body>`. */
import type { EditorStore } from '../actions.js';
import { watch } from '../store.js';
import { byId } from './dom.js';

/** Shows the store's status and state; returns the unsubscribe function. */
export function mountStatus(store: EditorStore): () => void {
  const line = byId('status');
  const offStatus = watch(
    store,
    (s) => [s.status],
    ({ status }) => {
      if (!status) return; // the page's own prompt until something happens
      line.textContent = status.message;
      line.classList.toggle('warn', status.warn);
    },
  );
  const offState = watch(
    store,
    (s) => [s.rigging, s.head],
    (s) => (document.body.dataset['state'] = s.rigging ? 'rigged' : s.head ? 'loaded' : 'empty'),
  );
  return () => {
    offStatus();
    offState();
  };
}
