import type { Protocol } from '../protocol.js';
import { esc, fromHtml, paragraphs, show } from './html.js';

/** The instructions screen (the protocol's `instructions` text); resolves when the participant continues. */
export function instructionsScreen(root: HTMLElement, texts: Protocol['texts']): Promise<void> {
  const el = fromHtml(
    `<section class="screen"><h1>Instructions</h1>${paragraphs(texts.instructions!)}<button type="button">${esc(texts.continue!)}</button></section>`,
  );
  show(root, el);
  return new Promise((resolve) =>
    el.querySelector('button')!.addEventListener('click', () => resolve(), { once: true }),
  );
}
