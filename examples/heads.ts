/** Several heads on one page: shared renderer, events on all of them, removing and re-adding one. */
import { BASIC_EXPRESSIONS } from '../src/engine/index.js'; // in your project: from 'emoface'
import { stage, type EmofaceHeadElement } from '../src/element/index.js'; // 'emoface/element'

const heads = [...document.querySelectorAll('emoface-head')];
const third = heads[2]!;
const box = document.querySelector('#heads')!;
const info = document.querySelector('#info')!;
const log = document.querySelector('#events-log')!;

for (const id of BASIC_EXPRESSIONS) {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = `${id} 1`;
  b.addEventListener('click', () => heads.forEach((h) => h.isConnected && h.trigger(id, 1)));
  document.querySelector('#events')!.append(b);
}
box.addEventListener('expressionstart', (e) => note(e, 'start'));
box.addEventListener('expressionend', (e) => note(e, 'end'));
function note(e: Event, what: string): void {
  const { id, intensity, time } = (e as CustomEvent<{ id: string; intensity: number; time: number }>).detail;
  const li = document.createElement('li');
  li.textContent = `${(e.target as EmofaceHeadElement).id}: ${what} ${id} ${intensity} at ${time.toFixed(2)} s`;
  log.prepend(li);
}

const toggle = document.querySelector<HTMLButtonElement>('#toggle')!;
toggle.addEventListener('click', () => {
  if (third.isConnected) third.remove();
  else box.append(third);
  toggle.textContent = third.isConnected ? 'Remove the third head' : 'Add the third head back';
});
setInterval(() => {
  const s = stage();
  info.textContent = `${s.size} heads on the shared stage; renderer ${s.hasRenderer ? 'on' : 'off'}.`;
}, 250);

Promise.all(heads.map((h) => h.ready)).then(
  () => (document.body.dataset.ready = 'true'),
  () => {},
);
