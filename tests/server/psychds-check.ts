/**
 * A Psych-DS dataset check built from the published specification's rules (Psych-DS docs, "Rules and
 * Conventions", psychds-docs `docs/reference/rules_and_conventions.md`); no validator package is on
 * the registries. Every rule that fails gives one message; an empty list means the dataset is valid.
 *
 * 1. `dataset_description.json` in the root: valid JSON, a JSON-LD object using the schema.org namespace
 *    (`@context` https://schema.org, or prefixed keys), `@type`/`type` Dataset, with `name`,
 *    `description` and `variableMeasured`.
 * 2. A `data` folder with at least one data file: `.csv`, name in keyword format `key-value(_key-value)*`
 *    (keys `[a-z]+`, values `[a-zA-Z0-9]+`) with the suffix `_data`.
 * 3. Each data file: UTF-8, a header row, every row as many cells as the header, commas quoted; a
 *    `row_id` column holds unique values.
 * 4. `variableMeasured` lists every column header of every data file (strings or PropertyValue objects).
 */

const SCHEMA_ORG = /^https?:\/\/schema\.org\/?$/;
const DATAFILE = /^([a-z]+-[a-zA-Z0-9]+)(_[a-z]+-[a-zA-Z0-9]+)*_data\.csv$/;

/** RFC 4180 rows of a CSV text; throws on an unterminated quote or a quote inside a bare cell. */
export function parseCsv(text: string): string[][] {
  const rows: string[][] = [];
  let row: string[] = [];
  let cell = '';
  let i = 0;
  let quoted = false;
  let wasQuoted = false;
  while (i < text.length) {
    const c = text[i]!;
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') {
        cell += '"';
        i += 2;
      } else {
        if (c === '"') quoted = false;
        else cell += c;
        i++;
      }
      continue;
    }
    if (c === '"') {
      if (cell !== '' || wasQuoted) throw new Error(`a quote inside an unquoted cell at offset ${i}`);
      quoted = wasQuoted = true;
      i++;
    } else if (c === ',') {
      row.push(cell);
      cell = '';
      wasQuoted = false;
      i++;
    } else if (c === '\r' || c === '\n') {
      row.push(cell);
      rows.push(row);
      row = [];
      cell = '';
      wasQuoted = false;
      i += c === '\r' && text[i + 1] === '\n' ? 2 : 1;
    } else {
      cell += c;
      i++;
    }
  }
  if (quoted) throw new Error('an unterminated quoted cell');
  if (cell !== '' || row.length) rows.push([...row, cell]);
  return rows;
}

/** Problems of a dataset given as its files (path relative to the dataset root → bytes). */
export function checkPsychDs(files: ReadonlyMap<string, Uint8Array>): string[] {
  const problems: string[] = [];
  const utf8 = new TextDecoder('utf-8', { fatal: true });
  const desc = files.get('dataset_description.json');
  let meta: Record<string, unknown> | null = null;
  if (!desc) problems.push('dataset_description.json: missing from the root');
  else {
    try {
      const parsed = JSON.parse(utf8.decode(desc)) as unknown;
      if (typeof parsed !== 'object' || parsed === null || Array.isArray(parsed))
        problems.push('dataset_description.json: not a JSON object');
      else meta = parsed as Record<string, unknown>;
    } catch (e) {
      problems.push(`dataset_description.json: not valid UTF-8 JSON (${(e as Error).message})`);
    }
  }
  const field = (name: string): unknown => {
    if (!meta) return undefined;
    if (SCHEMA_ORG.test(String(meta['@context'] ?? ''))) return meta[name];
    return meta[`https://schema.org/${name}`] ?? meta[`http://schema.org/${name}`];
  };
  if (meta) {
    const ctx = meta['@context'];
    const prefixed = Object.keys(meta).some((k) => /^https?:\/\/schema\.org\//.test(k));
    if (!SCHEMA_ORG.test(String(ctx ?? '')) && !prefixed)
      problems.push(`dataset_description.json: @context is ${JSON.stringify(ctx)}, not https://schema.org`);
    const type = meta['@type'] ?? meta.type;
    if (type !== 'Dataset' && !/^https?:\/\/schema\.org\/Dataset$/.test(String(type)))
      problems.push(`dataset_description.json: @type is ${JSON.stringify(type)}, not Dataset`);
    for (const name of ['name', 'description'])
      if (typeof field(name) !== 'string' || !(field(name) as string).trim())
        problems.push(`dataset_description.json: ${name} is missing or empty`);
    if (!Array.isArray(field('variableMeasured')))
      problems.push('dataset_description.json: variableMeasured is missing or not an array');
  }
  const measured = new Set<string>();
  for (const v of (Array.isArray(field('variableMeasured')) ? field('variableMeasured') : []) as unknown[]) {
    if (typeof v === 'string') measured.add(v);
    else if (v && typeof v === 'object') {
      const o = v as Record<string, unknown>;
      const t = o['@type'] ?? o.type;
      if (t !== 'PropertyValue' && t !== 'https://schema.org/PropertyValue')
        problems.push(
          `variableMeasured: ${JSON.stringify(o.name)} has @type ${JSON.stringify(t)}, not PropertyValue`,
        );
      if (typeof o.name === 'string') measured.add(o.name);
      else problems.push(`variableMeasured: an entry without a name: ${JSON.stringify(o)}`);
    } else problems.push(`variableMeasured: ${JSON.stringify(v)} is neither a string nor a PropertyValue`);
  }
  const data = [...files.keys()].filter((p) => p.startsWith('data/'));
  if (data.length === 0) problems.push('data/: missing or empty');
  const datafiles = data.filter((p) => p.endsWith('.csv'));
  if (data.length && datafiles.length === 0) problems.push('data/: no .csv data file');
  for (const path of datafiles) {
    const name = path.split('/').pop()!;
    if (!DATAFILE.test(name))
      problems.push(
        `${path}: the name is not keyword formatted (key-value_…_data.csv, keys a-z, values a-zA-Z0-9)`,
      );
    let rows: string[][];
    try {
      rows = parseCsv(utf8.decode(files.get(path)!));
    } catch (e) {
      problems.push(`${path}: not valid UTF-8 CSV (${(e as Error).message})`);
      continue;
    }
    const header = rows[0];
    if (!header || header.every((h) => h === '')) {
      problems.push(`${path}: no header row`);
      continue;
    }
    rows.slice(1).forEach((r, k) => {
      if (r.length !== header.length)
        problems.push(`${path}: row ${k + 2} has ${r.length} cells, the header ${header.length}`);
    });
    for (const h of header)
      if (!measured.has(h)) problems.push(`${path}: column ${JSON.stringify(h)} is not in variableMeasured`);
    const rowId = header.indexOf('row_id');
    if (rowId >= 0) {
      const ids = rows.slice(1).map((r) => r[rowId]);
      if (new Set(ids).size !== ids.length) problems.push(`${path}: row_id values are not unique`);
    }
  }
  return problems;
}
