import type { ServerResponse } from 'node:http';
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

/** Streams the JSON export (schemas/results-export.schema.json), one document at a time. */
export function writeJsonExport(res: ServerResponse, store: ResultsStore, exportedAt: string): void {
  res.writeHead(200, {
    'Content-Type': 'application/json; charset=utf-8',
    'Cache-Control': 'no-store',
    'Content-Disposition': `attachment; filename="emoface-results-${exportedAt.slice(0, 10)}.json"`,
  });
  res.write(
    `{"schemaVersion":"emoface-results-export/1","exportedAt":${JSON.stringify(exportedAt)},"results":[`,
  );
  let first = true;
  for (const { doc } of store.documents()) {
    res.write((first ? '' : ',') + JSON.stringify(doc));
    first = false;
  }
  res.end(']}');
}

/** Streams the tidy CSV export: a header row, then one row per trial × label, sessions oldest first. */
export function writeCsvExport(res: ServerResponse, store: ResultsStore, exportedAt: string): void {
  res.writeHead(200, {
    'Content-Type': 'text/csv; charset=utf-8',
    'Cache-Control': 'no-store',
    'Content-Disposition': `attachment; filename="emoface-results-${exportedAt.slice(0, 10)}.csv"`,
  });
  res.write(CSV_COLUMNS.join(',') + '\r\n');
  for (const { sessionId, doc } of store.documents()) {
    const d = doc;
    const lines: string[] = [];
    for (const t of d.trials) {
      const labels = [
        ...d.session.labelOrder.filter((l) => l in t.ratings),
        ...Object.keys(t.ratings).filter((l) => !d.session.labelOrder.includes(l)),
      ];
      for (const label of labels) {
        const pos = d.session.labelOrder.indexOf(label);
        const row = [
          sessionId,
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
          t.condition.distance,
          t.condition.view,
          t.condition.intensity,
          t.expression,
          label,
          pos >= 0 ? pos + 1 : null,
          t.ratings[label],
          d.protocol.scale.points,
          t.naturalness,
          t.nrShows,
          t.responseTimeMs,
        ];
        lines.push(row.map(csvCell).join(','));
      }
    }
    if (lines.length > 0) res.write(lines.join('\r\n') + '\r\n');
  }
  res.end();
}
