import { esc, fromHtml } from './html.js';

/** Shows why the study cannot start: every problem of an invalid protocol, one item each. */
export function protocolErrorScreen(root: HTMLElement, problems: readonly string[]): void {
  root.replaceChildren(
    fromHtml(
      `<section class="screen error" role="alert"><h1>This study cannot start</h1><p>The protocol is invalid:</p><ul>${problems.map((p) => `<li>${esc(p)}</li>`).join('')}</ul></section>`,
    ),
  );
}
