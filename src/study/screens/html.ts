/** Small DOM helpers the study screens share: markup to an element, escaping, showing a screen. */

/** The first element of an HTML snippet (trimmed). */
export function fromHtml<T extends HTMLElement = HTMLElement>(html: string): T {
  const t = document.createElement('template');
  t.innerHTML = html.trim();
  return t.content.firstElementChild as T;
}

/** `s` with &, <, >, " and ' escaped as character references, safe inside markup and attributes. */
export function esc(s: string): string {
  return s.replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
}

/** Plain text with blank lines between paragraphs, as escaped `<p>` elements. */
export function paragraphs(s: string): string {
  return s
    .split(/\n\n+/)
    .map((p) => `<p>${esc(p)}</p>`)
    .join('');
}

/** Makes `el` the only content of `root` and focuses its first `[autofocus]`, button or input. */
export function show(root: HTMLElement, el: HTMLElement): void {
  root.replaceChildren(el);
  el.querySelector<HTMLElement>('[autofocus], button, input')?.focus();
}
