import { readFileSync } from 'node:fs';

/** Table 1 as transcribed into tests/fixtures/table1.csv: rows of feature, prototype, z, x, y. */
export interface Table1Row {
  feature: string;
  prototype: string;
  z: number;
  x: number;
  y: number;
}

export function readTable1Csv(): Table1Row[] {
  const text = readFileSync(new URL('../fixtures/table1.csv', import.meta.url), 'utf8');
  const lines = text.split('\n').filter((l) => l && !l.startsWith('#'));
  const [header, ...rows] = lines;
  expectHeader(header);
  return rows.map((line) => {
    const [feature, prototype, z, x, y] = line.split(',');
    return { feature: feature!, prototype: prototype!, z: Number(z), x: Number(x), y: Number(y) };
  });
}

function expectHeader(h: string | undefined) {
  if (h !== 'feature,prototype,z,x,y') throw new Error(`unexpected fixture header ${h}`);
}

/** Table 1 column of each canonical basic expression (as in the paper's text). */
export const COLUMN: Record<string, string> = {
  joy: 'happy',
  sad: 'sad',
  angry: 'angry',
  surprised: 'surprise',
  disgusted: 'disgust',
  afraid: 'fear',
};

/** The fixture's [z, x, y] for a feature of a basic expression. */
export function fixtureVector(
  rows: Table1Row[],
  expression: string,
  feature: string,
): [number, number, number] {
  const r = rows.find((row) => row.prototype === COLUMN[expression] && row.feature === feature);
  if (!r) throw new Error(`fixture lacks ${expression}/${feature}`);
  return [r.z, r.x, r.y];
}
