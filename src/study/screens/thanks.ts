import type { Protocol } from '../protocol.js';
import type { ResultsDocument } from '../session.js';
import { esc, fromHtml, paragraphs, show } from './html.js';

/** Progress of saving to the server: requests still unsent, and the last transient error (null when none). */
export type SaveProgress = (pending: number, lastError: string | null) => void;

/** The texts of the thank-you screen's save status (tests match them). */
export const SAVE_TEXT = Object.freeze({
  local:
    'Your answers are saved in this browser only; this study page has no results server to send them to.',
  saving: 'Saving your answers on the server… Please keep this page open.',
  retrying: (pending: number, error: string) =>
    `Not yet saved on the server (${pending} part${pending === 1 ? '' : 's'} left; ${error}). Retrying — please keep this page open; your answers are kept in this browser meanwhile.`,
  saved: 'Your answers have been saved on the server.',
  failed: (message: string) =>
    `Your answers could NOT be saved on the server (${message}). Please download your data below and send the file to the researcher.`,
});

/**
 * The thank-you screen: the protocol's `thanks` text, whether the answers reached the server, the
 * completion code, and a button to download the results document as JSON. It never claims more
 * than is true: with `save` (sending everything to the results server) it says it is saving, shows
 * each retry, and shows the completion code only once the server has everything; a save that fails
 * for good says so and asks for the download. Without `save` it says the answers are in this
 * browser only. Resolves with whether the answers are where the study keeps them (true without `save`).
 */
export async function thanksScreen(
  root: HTMLElement,
  protocol: Protocol,
  doc: ResultsDocument,
  save: ((progress: SaveProgress) => Promise<void>) | null,
): Promise<boolean> {
  const code = protocol.completion?.code;
  const codeHtml = code
    ? `<p class="completion"${save ? ' hidden' : ''}>Your completion code: <strong class="completion-code">${esc(code)}</strong></p>`
    : '';
  const el = fromHtml(`<section class="screen"><h1>Thank you</h1>${paragraphs(protocol.texts.thanks!)}
      <p class="save-status" role="status">${esc(save ? SAVE_TEXT.saving : SAVE_TEXT.local)}</p>${codeHtml}
      <p><button type="button" class="download">Download my data (JSON)</button></p></section>`);
  show(root, el);
  el.querySelector('.download')!.addEventListener('click', () => download(doc));
  if (!save) return true;
  const status = el.querySelector<HTMLElement>('.save-status')!;
  try {
    await save((pending, error) => {
      status.textContent = error === null ? SAVE_TEXT.saving : SAVE_TEXT.retrying(pending, error);
    });
  } catch (err) {
    status.textContent = SAVE_TEXT.failed(err instanceof Error ? err.message : String(err));
    status.setAttribute('role', 'alert');
    return false;
  }
  status.textContent = SAVE_TEXT.saved;
  el.querySelector<HTMLElement>('.completion')?.removeAttribute('hidden');
  return true;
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
