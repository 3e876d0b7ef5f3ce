/**
 * A chat-like web agent: the agent's replies carry emotion tags (`[joy, 0.3]`) that drive the face; the
 * mood (a running average, shown with gain 5) builds up over the conversation. The "agent" is a few
 * scripted rules; in your page the replies come from your dialogue system or language model.
 */
import { BASIC_EXPRESSIONS } from '../src/engine/index.js'; // in your project: from 'emoface'
import '../src/element/index.js'; // in your project: import 'emoface/element'
import { createBars } from './bars.js';
import { parseTags } from './tags.js';

const face = document.querySelector('emoface-head')!;
const log = document.querySelector<HTMLElement>('#log')!;
const input = document.querySelector<HTMLInputElement>('#message')!;

const RULES: [RegExp, string][] = [
  [/\b(hi|hello|hey)\b/i, 'Hello! Lovely to meet you. [joy, 1]'],
  [/\b(won|great|good news|happy|love)\b/i, 'That is wonderful news! [joy, 1.6] I am so happy for you.'],
  [/\b(lost|sad|died|miss|bad news)\b/i, 'Oh no. [sad, 1.4] I am really sorry to hear that.'],
  [/\b(unfair|angry|hate|cheated)\b/i, 'That is not fair at all! [angry, 1.2]'],
  [/\b(guess what|wow|really|believe)\b/i, 'No way, really? [surprised, 1.5]'],
  [/\b(spider|scary|dark|afraid|ghost)\b/i, '[afraid, 1.4] Please, let us talk about something else.'],
  [/\b(smell|gross|rotten)\b/i, 'Ugh, that sounds disgusting. [disgusted, 1.2]'],
];
const SAMPLES = [
  'Hello there!',
  'I won the lottery!',
  'I lost my keys again.',
  'Someone cheated in the game.',
  'Guess what happened today',
  'There is a spider on your desk.',
];

function reply(message: string): string {
  for (const [pattern, answer] of RULES) if (pattern.test(message)) return answer;
  return 'I see. Tell me more. [joy, 0.3]';
}

function show(who: 'user' | 'agent', message: string): void {
  const { text, tags } = parseTags(message);
  const p = document.createElement('p');
  p.className = `msg ${who}`;
  p.textContent = text;
  for (const tag of tags) {
    const chip = document.createElement('span');
    chip.className = 'tag';
    chip.textContent = `${tag.label} ${tag.intensity}`;
    p.append(chip);
  }
  log.append(p);
  log.scrollTop = log.scrollHeight;
  // The face reacts to every tag, one after the other.
  tags.forEach((tag, i) =>
    setTimeout(() => {
      try {
        face.trigger(tag.label, tag.intensity);
      } catch (e) {
        p.append(` (${e instanceof Error ? e.message : String(e)})`);
      }
    }, i * 600),
  );
}

function send(message: string): void {
  if (!message.trim()) return;
  show('user', message);
  setTimeout(() => show('agent', reply(message)), 500);
}

document.querySelector('#chat')!.addEventListener('submit', (e) => {
  e.preventDefault();
  send(input.value);
  input.value = '';
});
for (const sample of SAMPLES) {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = sample;
  b.addEventListener('click', () => send(sample));
  document.querySelector('#samples')!.append(b);
}

const mood = createBars(document.querySelector('#mood')!, BASIC_EXPRESSIONS, 2);
const tick = () => {
  mood.update(face.model.mood());
  requestAnimationFrame(tick);
};
requestAnimationFrame(tick);
face.ready.then(
  () => {
    show('agent', 'Hi, I am an emoface agent. How are you today? [joy, 0.3]');
    document.body.dataset.ready = 'true';
  },
  () => {}, // the element shows the error and logs it
);
