/** Drives one face from PAD sliders (the engine's factor mode) and shows the resulting intensities. */
import { BASIC_EXPRESSIONS, PAD_PROTOTYPES, padToIntensities, type PAD } from '../src/engine/index.js'; // 'emoface'
import '../src/element/index.js'; // in your project: import 'emoface/element'
import { createBars } from './bars.js';

const face = document.querySelector('emoface-head')!;
const sliders = (['p', 'a', 'd'] as const).map((k) => document.querySelector<HTMLInputElement>(`#${k}`)!);
const bars = createBars(document.querySelector('#intensities')!, BASIC_EXPRESSIONS, 2);

function apply(): void {
  const pad = sliders.map((s) => Number(s.value)) as unknown as PAD;
  sliders.forEach((s, i) => (s.nextElementSibling!.textContent = pad[i]!.toFixed(2)));
  face.setPAD(pad[0], pad[1], pad[2]);
  bars.update(padToIntensities(pad));
}
for (const s of sliders) s.addEventListener('input', apply);

const presets: [string, PAD][] = [['neutral', [0, 0, 0]], ...Object.entries(PAD_PROTOTYPES)];
for (const [name, pad] of presets) {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = name;
  b.addEventListener('click', () => {
    sliders.forEach((s, i) => (s.value = String(pad[i])));
    apply();
  });
  document.querySelector('#presets')!.append(b);
}
apply();
face.ready.then(
  () => (document.body.dataset.ready = 'true'),
  () => {},
);
