/** Panel 2 · Scale and orientation: the two checks of the loaded head, *Rescale* and the rotations. */
import { bodyScale, headOfBody } from '../../rig/body.js';
import { checkOrientation, checkScale } from '../../rig/checks.js';
import type { EditorStore } from '../actions.js';
import { watch } from '../store.js';
import { byId, guard } from './dom.js';

/** Shows the checks whenever the head's geometry changes, and wires the correction buttons. */
export function mountChecks(store: EditorStore): () => void {
  const scaleMsg = byId('scale-msg');
  const orientMsg = byId('orient-msg');
  const rescale = byId<HTMLButtonElement>('rescale');
  rescale.addEventListener(
    'click',
    guard(store, () => store.actions.rescale()),
  );
  for (const b of document.querySelectorAll<HTMLButtonElement>('[data-rot]'))
    b.addEventListener(
      'click',
      guard(store, () => {
        const [axis, deg] = b.dataset['rot']!.split(':') as ['x' | 'y' | 'z', string];
        store.actions.rotate(axis, Number(deg));
      }),
    );
  return watch(
    store,
    (s) => [s.head?.mesh],
    ({ head }) => {
      if (!head) return; // the page's placeholders until a head is loaded
      const sc = checkScale(head.mesh.positions);
      // A full body is judged by its head (its top 0.3 m): arms and legs say nothing of the face.
      const body = bodyScale(head.mesh.positions);
      const or = checkOrientation(
        body
          ? headOfBody(head.mesh.positions, head.mesh.indices, 0.3 / body.scale).positions
          : head.mesh.positions,
      );
      scaleMsg.textContent = sc.message;
      scaleMsg.classList.toggle('warn', !sc.ok);
      rescale.disabled = sc.ok;
      rescale.textContent = `Rescale ×${sc.rescale.toPrecision(3)} to 0.25 m`;
      orientMsg.textContent = or.message;
      orientMsg.classList.toggle('warn', !or.ok);
    },
  );
}
