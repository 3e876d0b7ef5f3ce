import type { ResultsDocument } from '../generated/schema-types.js';
import type { ResultsStore } from './store.js';

/** Columns of the tidy CSV export, in order: one row per trial × rated label. */
export const CSV_COLUMNS = [
  'server_session_id',
  'session_id',
  'participant_id',
  'protocol_id',
  'protocol_version',
  'started_at',
  'completed_at',
  'trial_index',
  'practice',
  'condition_id',
  'head',
  'head_id',
  'head_sex',
  'head_age',
  'head_ancestry',
  'distance_m',
  'view',
  'intensity',
  'expression',
  'label',
  'label_position',
  'rating',
  'scale_points',
  'naturalness',
  'nr_shows',
  'response_time_ms',
] as const;

/**
 * Characters that make a spreadsheet (Excel, LibreOffice, Google Sheets) run a cell as a formula or
 * DDE command when they start it, fullwidth forms included.
 */
const FORMULA_START = /^[\s\u00a0\u3000]*[=+\-@\uff1d\uff0b\uff0d\uff20]|^[\t\r\n]/;

/** Characters a spreadsheet may split a line on (comma, semicolon and tab locales, pipes) or break it. */
const NEEDS_QUOTES = /[",;\t|\r\n]/;

/**
 * One CSV cell (RFC 4180). Numbers and booleans are written as they are. Text that a spreadsheet
 * could run as a formula is made inert: a leading = + - @ (after any white space; fullwidth forms too),
 * tab, CR or LF gets a single-quote prefix; and text holding any separator a spreadsheet may split on
 * (, ; tab |) or a line break is quoted, so no part of it ever starts a cell of its own.
 */
export function csvCell(value: unknown): string {
  if (value === null || value === undefined) return '';
  if (typeof value === 'number' || typeof value === 'boolean') return String(value);
  let s = String(value);
  if (FORMULA_START.test(s)) s = `'${s}`;
  return NEEDS_QUOTES.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

/** Response headers of an export download: its type, no caching, and a dated file name. */
export function exportHeaders(contentType: string, exportedAt: string, ext: string): Record<string, string> {
  return {
    'Content-Type': contentType,
    'Cache-Control': 'no-store',
    'Content-Disposition': `attachment; filename="emoface-results-${exportedAt.slice(0, 10)}.${ext}"`,
  };
}

/**
 * The JSON export (schemas/results-export.schema.json) as text chunks: the opening, then each
 * session's document without trials, then its trials one at a time. Sessions come from one
 * snapshot ({@link ResultsStore.exportSessions}); memory holds one page of rows.
 */
export async function* jsonExportChunks(store: ResultsStore, exportedAt: string): AsyncGenerator<string> {
  yield `{"schemaVersion":"emoface-results-export/1","exportedAt":${JSON.stringify(exportedAt)},"results":[`;
  let first = true;
  for await (const s of store.exportSessions()) {
    const head = JSON.stringify(s.head);
    yield `${first ? '' : ','}${head.slice(0, -1)}${head.length > 2 ? ',' : ''}"trials":[`;
    first = false;
    let firstTrial = true;
    for await (const t of s.trials()) {
      yield (firstTrial ? '' : ',') + JSON.stringify(t);
      firstTrial = false;
    }
    yield ']}';
  }
  yield ']}';
}

/** One session's document without its trials: what a tidy row takes from the session. */
export type SessionHead = Omit<ResultsDocument, 'trials'>;

/**
 * The tidy rows of one trial: one per rated label, labels in the session's on-screen order (any label
 * outside that order after them, position empty), columns {@link CSV_COLUMNS} less `server_session_id`.
 * The one row layout of the CSV and Psych-DS exports.
 */
export function tidyRows(d: SessionHead, t: ResultsDocument['trials'][number]): unknown[][] {
  const order = d.session.labelOrder;
  const position = new Map(order.map((l, i) => [l, i + 1]));
  const labels = [
    ...order.filter((l) => Object.hasOwn(t.ratings, l)),
    ...Object.keys(t.ratings).filter((l) => !position.has(l)),
  ];
  return labels.map((label) => [
    d.session.id,
    d.participant.id,
    d.protocol.id,
    d.protocol.version,
    d.session.startedAt,
    d.session.completedAt,
    t.index,
    t.practice,
    t.conditionId,
    t.condition.head,
    t.identity?.id ?? null,
    t.identity?.sex ?? null,
    t.identity?.age ?? null,
    t.identity?.ancestry ?? null,
    t.condition.distance,
    t.condition.view,
    t.condition.intensity,
    t.expression,
    label,
    position.get(label) ?? null,
    t.ratings[label],
    d.protocol.scale.points,
    t.naturalness,
    t.nrShows,
    t.responseTimeMs,
  ]);
}

/**
 * The tidy CSV export as text chunks: a header row, then one row per trial × rated label (labels in
 * the session's on-screen order), sessions oldest first, one chunk per trial.
 */
export async function* csvExportChunks(store: ResultsStore): AsyncGenerator<string> {
  yield CSV_COLUMNS.join(',') + '\r\n';
  for await (const { sessionId, head, trials } of store.exportSessions()) {
    for await (const t of trials()) {
      let chunk = '';
      for (const row of tidyRows(head, t)) chunk += [sessionId, ...row].map(csvCell).join(',') + '\r\n';
      yield chunk;
    }
  }
}
