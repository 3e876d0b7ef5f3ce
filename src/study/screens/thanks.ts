import type { Protocol } from '../protocol.js';
import type { ResultsDocument } from '../session.js';
import { esc, fromHtml, paragraphs, show } from './html.js';

/**
 * The thank-you screen: the protocol's `thanks` text, the completion code (if any), whether the
 * answers are saved, and a button to download the results document as JSON. With `save` (sending
 * everything to the results server) it says "Saving…", awaits it, then says it is saved on the
 * server; it resolves then (at once without `save`). A failed save rejects.
 */
export async function thanksScreen(
  root: HTMLElement,
  protocol: Protocol,
  doc: ResultsDocument,
  save: (() => Promise<void>) | null,
): Promise<void> {
  const code = protocol.completion?.code;
  const el = fromHtml(`<section class="screen"><h1>Thank you</h1>${paragraphs(protocol.texts.thanks!)}
      ${code ? `<p>Your completion code: <strong class="completion-code">${esc(code)}</strong></p>` : ''}
      <p class="save-status" role="status">${save ? 'Saving your answers…' : 'Your answers are saved in this browser.'}</p>
      <p><button type="button" class="download">Download my data (JSON)</button></p></section>`);
  show(root, el);
  el.querySelector('.download')!.addEventListener('click', () => download(doc));
  if (save) {
    await save();
    el.querySelector('.save-status')!.textContent = 'Your answers have been saved on the server.';
  }
}

/** Offers the results document as a file, emoface-<protocol id>-<participant id>.json. */
function download(doc: ResultsDocument): void {
  const blob = new Blob([JSON.stringify(doc, null, 2)], { type: 'application/json' });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = `emoface-${doc.protocol.id}-${doc.participant.id}.json`;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
