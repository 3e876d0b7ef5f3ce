/**
 * The Psych-DS export (`GET /api/admin/export.psychds.zip`): a zip holding a Psych-DS dataset,
 * `dataset_description.json` (a schema.org Dataset whose `variableMeasured` describes every column) and
 * one tidy CSV per session under `data/`, named with Psych-DS keywords
 * (`data/study-broekens2010_subject-P001_data.csv`). The columns and their descriptions are the data
 * dictionary `schemas/psychds-variables.json`, which the analysis's `export --psych-ds` uses too.
 */
import { readFileSync } from 'node:fs';
import type { ServerResponse } from 'node:http';
import { strToU8, zipSync } from 'fflate';
import type { ResultsDocument } from '../study/session.js';
import { csvCell, tidyRows } from './export.js';
import { HttpError } from './http.js';
import { SCHEMA_DIR } from './schemas.js';
import type { ResultsStore } from './store.js';

/** One column of the dictionary. */
export interface PsychDsVariable {
  readonly name: string;
  readonly description: string;
  readonly unitText?: string;
}

const DICTIONARY = JSON.parse(readFileSync(new URL('psychds-variables.json', SCHEMA_DIR), 'utf8')) as {
  schemaVersion: string;
  variables: PsychDsVariable[];
};

/** The columns of every data file, in order. */
export const PSYCHDS_COLUMNS: readonly string[] = DICTIONARY.variables.map((v) => v.name);

/** A Psych-DS keyword value: letters and digits only (the spec's `[a-zA-Z0-9]+`). */
export function keywordValue(s: string): string {
  return s.replace(/[^a-zA-Z0-9]/g, '') || 'unknown';
}

/** The rows of one session: one per trial × rated label, in the session's label order ({@link tidyRows}). */
export function psychDsRows(d: ResultsDocument): unknown[][] {
  return d.trials.flatMap((t) => tidyRows(d, t));
}

/**
 * The dataset's files by path: `dataset_description.json` and `data/<keywords>_data.csv` per session,
 * in `docs` order (a second session of the same participant and protocol gets `_session-2`, …).
 * @throws Error when `docs` is empty: a Psych-DS dataset needs at least one data file.
 */
export function psychDsFiles(docs: Iterable<ResultsDocument>, exportedAt: string): Map<string, string> {
  const files = new Map<string, string>();
  const protocols = new Map<string, string>();
  let sessions = 0;
  let trials = 0;
  for (const d of docs) {
    protocols.set(d.protocol.id, d.protocol.title);
    const base = `study-${keywordValue(d.protocol.id)}_subject-${keywordValue(d.participant.id)}`;
    let name = `data/${base}_data.csv`;
    for (let k = 2; files.has(name); k++) name = `data/${base}_session-${k}_data.csv`;
    const lines = [PSYCHDS_COLUMNS.join(','), ...psychDsRows(d).map((r) => r.map(csvCell).join(','))];
    files.set(name, lines.join('\r\n') + '\r\n');
    sessions++;
    trials += d.trials.length;
  }
  if (sessions === 0) throw new Error('no sessions: a Psych-DS dataset needs at least one data file');
  const titles = [...protocols.values()];
  const description = {
    '@context': 'https://schema.org',
    '@type': 'Dataset',
    name: titles.length === 1 ? titles[0] : 'emoface results',
    description: `Ratings of dynamic facial expressions of emotion on virtual heads (emoface; Broekens, Qu & Brinkman), protocol ${[...protocols.keys()].join(', ')}: ${sessions} session(s), ${trials} trial(s). One row per trial and rated label; exported ${exportedAt}.`,
    schemaVersion: DICTIONARY.schemaVersion,
    dateCreated: exportedAt,
    keywords: ['emotion', 'facial expression', 'virtual character', 'perception'],
    variableMeasured: DICTIONARY.variables.map((v) => ({
      '@type': 'PropertyValue',
      name: v.name,
      description: v.description,
      ...(v.unitText ? { unitText: v.unitText } : {}),
    })),
  };
  return new Map([['dataset_description.json', JSON.stringify(description, null, 2) + '\n'], ...files]);
}

/**
 * Sends the whole store as a Psych-DS dataset in a zip (folder `emoface-psychds-<date>/`).
 * @throws HttpError 409 when no session is stored yet.
 */
export async function writePsychDsExport(
  res: ServerResponse,
  store: ResultsStore,
  exportedAt: string,
): Promise<void> {
  // Psych-DS files are written whole (one CSV per protocol and head, zipped), so the documents are
  // gathered from one export snapshot; the streamed JSON/CSV exports stay the bounded-memory path.
  const docs: ResultsDocument[] = [];
  // Each session's trials are read while the snapshot is open, i.e. inside the loop.
  for await (const s of store.exportSessions()) {
    const trials = [];
    for await (const t of s.trials()) trials.push(t);
    docs.push({ ...s.head, trials });
  }
  if (docs.length === 0)
    throw new HttpError(
      409,
      'empty',
      'no sessions stored yet: a Psych-DS dataset needs at least one data file',
    );
  const files = psychDsFiles(docs, exportedAt);
  const root = `emoface-psychds-${exportedAt.slice(0, 10)}/`;
  const mtime = new Date(exportedAt);
  const zip = zipSync(
    Object.fromEntries([...files].map(([path, text]) => [root + path, [strToU8(text), { mtime }]])),
    { level: 6 },
  );
  res.writeHead(200, {
    'Content-Type': 'application/zip',
    'Cache-Control': 'no-store',
    'Content-Disposition': `attachment; filename="emoface-psychds-${exportedAt.slice(0, 10)}.zip"`,
    'Content-Length': String(zip.byteLength),
  });
  res.end(zip);
}
