/**
 * The CSV export's formula guard: no cell a spreadsheet could run, whichever separator it splits on.
 * Checked with an independent RFC 4180 reader that honours quotes, for comma, semicolon, tab and pipe.
 */
import { describe, expect, it } from 'vitest';
import { csvCell } from '../../src/server/export.js';

/** Splits one CSV line into fields on `sep`, honouring double quotes (RFC 4180). */
function readLine(line: string, sep: string): string[] {
  const out: string[] = [];
  let cur = '';
  let quoted = false;
  for (let i = 0; i < line.length; i++) {
    const ch = line[i]!;
    if (quoted) {
      if (ch === '"' && line[i + 1] === '"') {
        cur += '"';
        i++;
      } else if (ch === '"') quoted = false;
      else cur += ch;
    } else if (ch === '"') quoted = true;
    else if (ch === sep) {
      out.push(cur);
      cur = '';
    } else cur += ch;
  }
  out.push(cur);
  return out;
}

/** What spreadsheets run: a cell starting (after blanks) with = + - @ or their fullwidth forms, or a tab/CR. */
const RUNS = /^[\s\u00a0\u3000]*[=+\-@\uff1d\uff0b\uff0d\uff20]/;

const HOSTILE = [
  '=1+1',
  '+1+1',
  '-1+1',
  '@SUM(A1)',
  '\t=1',
  '\r=1',
  ' =1+1',
  '\u00a0=1',
  '\uff1d1+1',
  'x;=1+1',
  'x,=1+1',
  'x\t=1+1',
  'x|=1+1',
  'x\n=1+1',
  'x\r\n@A1',
  'a";=HYPERLINK("http://e")',
  "=cmd|' /C calc'!A0",
  'x;  -2+3',
];

describe('csvCell makes every cell inert', () => {
  for (const sep of [',', ';', '\t', '|']) {
    it(`for a spreadsheet splitting on ${JSON.stringify(sep)}`, () => {
      for (const v of HOSTILE) {
        const line = ['ok', csvCell(v), 'ok'].join(',');
        // a line break inside quotes stays in the cell: read the line as one record
        for (const field of readLine(line, sep))
          expect(field, `${JSON.stringify(v)} → ${line}`).not.toMatch(RUNS);
      }
    });
  }

  it('keeps the text: reading the cell back gives the value, with one leading quote when it would run', () => {
    for (const v of HOSTILE) {
      const [back] = readLine(csvCell(v), ',');
      expect(back === v || back === `'${v}`).toBe(true);
      if (RUNS.test(v) || /^[\t\r\n]/.test(v)) expect(back).toBe(`'${v}`);
    }
    expect(csvCell('joy')).toBe('joy');
    expect(csvCell('a "b"')).toBe('"a ""b"""');
    expect(csvCell('a, "b"')).toBe('"a, ""b"""');
    expect(csvCell(-3)).toBe('-3');
    expect(csvCell(null)).toBe('');
  });
});
