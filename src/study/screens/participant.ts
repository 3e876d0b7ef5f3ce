import type { Protocol } from '../protocol.js';
import { esc, fromHtml, show } from './html.js';

/** What the participant form asks, as entered (trimmed). */
export interface ParticipantAnswers {
  /** Age in whole years, 0–130. */
  readonly age: number;
  readonly gender: string;
  readonly culture: string;
}

/**
 * The participant form: age, gender and cultural background, all required. An incomplete form says
 * what is missing and stays; resolves with the answers once they are all valid.
 */
export function participantScreen(root: HTMLElement, texts: Protocol['texts']): Promise<ParticipantAnswers> {
  const el = fromHtml(`<section class="screen"><h1>${esc(texts.participantForm!)}</h1>
      <form class="participant-form" novalidate>
        <label>Age <input name="age" type="number" min="0" max="130" inputmode="numeric" required></label>
        <label>Gender <input name="gender" type="text" autocomplete="off" required></label>
        <label>Cultural background <input name="culture" type="text" autocomplete="off" required></label>
        <p class="form-error" role="alert" hidden></p>
        <button type="submit">${esc(texts.continue!)}</button>
      </form></section>`);
  const form = el.querySelector('form')!;
  show(root, el);
  return new Promise((resolve) =>
    form.addEventListener('submit', (e) => {
      e.preventDefault();
      const data = new FormData(form);
      const ageText = String(data.get('age') ?? '').trim();
      const age = ageText === '' ? NaN : Number(ageText);
      const gender = String(data.get('gender') ?? '').trim();
      const culture = String(data.get('culture') ?? '').trim();
      const err = el.querySelector<HTMLElement>('.form-error')!;
      const problems = [
        ...(!Number.isInteger(age) || age < 0 || age > 130 ? ['Age must be a whole number of years.'] : []),
        ...(gender ? [] : ['Please fill in Gender.']),
        ...(culture ? [] : ['Please fill in Cultural background.']),
      ];
      if (problems.length) {
        err.textContent = problems.join(' ');
        err.hidden = false;
        return;
      }
      resolve({ age, gender, culture });
    }),
  );
}
