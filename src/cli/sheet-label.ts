/**
 * Contact-sheet labels that fit their cell: a label wider than the cell is broken into lines at the
 * separators batch names use (`-`, `_`, space — not `.`, which sits inside numbers such as 2.4; the separator stays at the end of its line), and a
 * piece with no separator that is still too wide is broken between characters. No text is dropped.
 */

/** Width of a text in pixels (e.g. a canvas 2D context's `measureText(t).width`). */
export type MeasureText = (text: string) => number;

/** Splits after each separator: `"joy-2.4_male"` → `["joy-", "2.4_", "male"]`. */
function pieces(label: string): string[] {
  return label.match(/[^-_ ]*[-_ ]|[^-_ ]+$/g) ?? [label];
}

/** Breaks one piece that alone is wider than `width` between characters. */
function breakPiece(piece: string, width: number, measure: MeasureText): string[] {
  const out: string[] = [];
  let line = '';
  for (const ch of piece) {
    if (line && measure(line + ch) > width) {
      out.push(line);
      line = ch;
    } else line += ch;
  }
  if (line) out.push(line);
  return out;
}

/**
 * The lines of `label` so that each is at most `width` pixels wide (a single character wider than
 * `width` still gets its own line). Trailing spaces are trimmed from each line.
 *
 * @param label - the text, e.g. a batch job name
 * @param width - the cell width in pixels, > 0
 * @param measure - text width in pixels in the font the label is drawn with
 */
export function wrapLabel(label: string, width: number, measure: MeasureText): string[] {
  if (!(width > 0)) throw new RangeError(`wrapLabel: width must be > 0 pixels, got ${width}`);
  if (measure(label) <= width) return [label];
  const lines: string[] = [];
  let line = '';
  for (const piece of pieces(label)) {
    if (measure(line + piece) <= width) {
      line += piece;
      continue;
    }
    if (line) lines.push(line);
    line = '';
    if (measure(piece) <= width) line = piece;
    else {
      const parts = breakPiece(piece, width, measure);
      lines.push(...parts.slice(0, -1));
      line = parts.at(-1) ?? '';
    }
  }
  if (line) lines.push(line);
  return lines.map((l) => l.trimEnd()).filter((l) => l.length > 0);
}
