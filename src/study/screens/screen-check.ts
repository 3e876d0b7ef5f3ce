import type { Protocol } from '../protocol.js';
import { fromHtml, show } from './html.js';

/** The window the screen check measures and listens to ("resize"): the page's window. */
export type Viewport = Pick<
  Window,
  'innerWidth' | 'innerHeight' | 'addEventListener' | 'removeEventListener'
>;

/**
 * The screen check: resolves at once, showing nothing, when the viewport is at least the protocol's
 * `screen.minWidth` × `minHeight` (CSS px). Otherwise says so (the `screenTooSmall` text, with the
 * sizes filled in) and resolves once the window is resized or "Check again" finds it large enough.
 */
export function screenCheck(root: HTMLElement, protocol: Protocol, viewport: Viewport): Promise<void> {
  const { minWidth, minHeight } = protocol.screen;
  const fits = () => viewport.innerWidth >= minWidth && viewport.innerHeight >= minHeight;
  if (fits()) return Promise.resolve();
  const el = fromHtml(
    `<section class="screen" role="alert"><h1>Window too small</h1><p class="msg"></p><button type="button">Check again</button></section>`,
  );
  const msg = el.querySelector('.msg')!;
  const update = () =>
    (msg.textContent = protocol.texts
      .screenTooSmall!.replace('{minWidth}', String(minWidth))
      .replace('{minHeight}', String(minHeight))
      .replace('{width}', String(viewport.innerWidth))
      .replace('{height}', String(viewport.innerHeight)));
  update();
  show(root, el);
  return new Promise((resolve) => {
    const check = () => {
      update();
      if (fits()) {
        viewport.removeEventListener('resize', check);
        resolve();
      }
    };
    viewport.addEventListener('resize', check);
    el.querySelector('button')!.addEventListener('click', check);
  });
}
