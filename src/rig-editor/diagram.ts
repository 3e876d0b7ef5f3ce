/**
 * The small picture of where each anchor goes: a face outline with the 18 anchors at the bundled male
 * head's positions (front view; the character's left is on the right of the picture).
 */
import { FEATURES, type FeatureName } from '../engine/index.js';
import { ANCHOR_TEMPLATE } from '../rig/params.js';

const SVG = 'http://www.w3.org/2000/svg';

/** Draws the diagram into `svg`; returns a function that highlights one feature (and shows placed ones). */
export function drawDiagram(
  svg: SVGSVGElement,
): (current: FeatureName | null, placed: ReadonlySet<FeatureName>) => void {
  const el = (name: string, attrs: Record<string, string | number>) => {
    const e = document.createElementNS(SVG, name);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
    svg.appendChild(e);
    return e;
  };
  // Outline (mm, y down in SVG): face oval, eyes, nose, mouth.
  el('ellipse', { cx: 0, cy: 25, rx: 62, ry: 85, class: 'd-face' });
  for (const s of [1, -1]) {
    el('ellipse', { cx: 30 * s, cy: 1, rx: 11, ry: 5, class: 'd-eye' });
    el('path', { d: `M ${12 * s} -20 Q ${32 * s} -27 ${52 * s} -20`, class: 'd-brow' });
  }
  el('path', { d: 'M -4 -5 L -8 52 Q 0 62 8 52 L 4 -5', class: 'd-line' });
  el('path', { d: 'M -25 72 Q 0 62 25 72 Q 0 84 -25 72', class: 'd-line' });
  const dots = new Map<FeatureName, SVGElement>();
  for (const f of FEATURES) {
    const p = ANCHOR_TEMPLATE[f];
    // Front view: the character's left (+x) on the picture's right; SVG y grows downwards.
    const c = el('circle', {
      cx: (p[0] * 1000).toFixed(1),
      cy: (-p[1] * 1000).toFixed(1),
      r: 3.2,
      class: 'd-dot',
    });
    const title = document.createElementNS(SVG, 'title');
    title.textContent = f;
    c.appendChild(title);
    dots.set(f, c);
  }
  return (current, placed) => {
    for (const [f, c] of dots)
      c.setAttribute('class', `d-dot${placed.has(f) ? ' placed' : ''}${f === current ? ' current' : ''}`);
  };
}
