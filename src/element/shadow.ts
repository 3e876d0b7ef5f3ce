/**
 * The shadow DOM of `<emoface-head>`: a canvas the shared stage copies the face into, and a status line
 * (`role="status"`) for loading and error messages. Both are styleable from outside as `::part(canvas)`
 * and `::part(status)`.
 */

const STYLE = `
:host { display: inline-block; position: relative; width: 300px; height: 300px; contain: content; }
:host([hidden]) { display: none; }
canvas { display: block; width: 100%; height: 100%; }
p { position: absolute; inset: auto 0 0 0; margin: 0; padding: 0.25em 0.5em; font: 12px system-ui, sans-serif;
    color: #fff; background: rgb(0 0 0 / 0.55); }
p:empty { display: none; }
`;

let sheet: CSSStyleSheet | null = null;

/**
 * Styles the shadow root with one constructed stylesheet shared by every element: unlike a `<style>`
 * element it is allowed under a strict Content-Security-Policy (`style-src 'self'`, as the app's server
 * sends). Falls back to `<style>` where constructed stylesheets are missing.
 */
function adoptStyle(root: ShadowRoot): void {
  if (
    'adoptedStyleSheets' in root &&
    typeof CSSStyleSheet === 'function' &&
    'replaceSync' in CSSStyleSheet.prototype
  ) {
    if (!sheet) {
      sheet = new CSSStyleSheet();
      sheet.replaceSync(STYLE);
    }
    root.adoptedStyleSheets = [sheet];
    return;
  }
  const style = document.createElement('style');
  style.textContent = STYLE;
  root.append(style);
}

/** The parts of the element's shadow root. */
export interface HeadShadow {
  /** Where the face is drawn; width/height are device pixels. */
  readonly canvas: HTMLCanvasElement;
  /** Loading and error messages; empty (and hidden) while the face shows. */
  readonly status: HTMLParagraphElement;
}

/** Attaches an open shadow root to `host` with the styles, the canvas and the status line. */
export function createShadow(host: HTMLElement): HeadShadow {
  const root = host.attachShadow({ mode: 'open' });
  const canvas = document.createElement('canvas');
  canvas.setAttribute('part', 'canvas');
  const status = document.createElement('p');
  status.setAttribute('role', 'status');
  status.setAttribute('part', 'status');
  adoptStyle(root);
  root.append(canvas, status);
  return { canvas, status };
}
