import type { Protocol } from '../protocol.js';
import { esc, fromHtml, paragraphs, show } from './html.js';

/**
 * The welcome and consent screen: the protocol's title, welcome and consent texts and a checkbox;
 * Continue is enabled once it is ticked. Resolves when the participant continues.
 */
export function consentScreen(root: HTMLElement, protocol: Protocol): Promise<void> {
  const t = protocol.texts;
  const el = fromHtml(`<section class="screen" aria-labelledby="h-welcome">
      <h1 id="h-welcome">${esc(protocol.title)}</h1>${paragraphs(t.welcome)}${paragraphs(t.consent)}
      <label class="consent"><input type="checkbox" name="consent"> ${esc(t.consentCheckbox)}</label>
      <button type="button" disabled>${esc(t.continue)}</button></section>`);
  const box = el.querySelector<HTMLInputElement>('input')!;
  const button = el.querySelector('button')!;
  box.addEventListener('change', () => (button.disabled = !box.checked));
  show(root, el);
  box.focus();
  return new Promise((resolve) => button.addEventListener('click', () => resolve(), { once: true }));
}
