/**
 * The Psych-DS export: GET /api/admin/export.psychds.zip is a valid Psych-DS dataset (checked against the
 * specification's rules, tests/server/psychds-check.ts), its data are the tidy CSV export's, and the
 * analysis's `export --psych-ds` writes the same dataset from the same documents.
 */
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, relative } from 'node:path';
import { strToU8, unzipSync } from 'fflate';
import { afterEach, describe, expect, it } from 'vitest';
import { CSV_COLUMNS } from '../../src/server/export.js';
import { ADMIN, call, createSession, participant } from '../../src/server/harness.js';
import { PSYCHDS_COLUMNS, keywordValue, psychDsFiles } from '../../src/server/psychds.js';
import { ROOT, startTest } from './helpers.js';
import { checkPsychDs, parseCsv } from './psychds-check.js';

let server: Awaited<ReturnType<typeof startTest>> | undefined;
afterEach(async () => {
  await server?.cleanup();
  server = undefined;
});

async function zipOf(url: string): Promise<{ status: number; files: Map<string, Uint8Array>; type: string }> {
  const res = await fetch(`${url}/api/admin/export.psychds.zip`, {
    headers: { authorization: `Bearer ${ADMIN}` },
  });
  const bytes = new Uint8Array(await res.arrayBuffer());
  if (res.status !== 200)
    return { status: res.status, files: new Map(), type: res.headers.get('content-type') ?? '' };
  const entries = Object.entries(unzipSync(bytes));
  const root = entries[0]![0].split('/')[0]!;
  expect(entries.every(([p]) => p.startsWith(`${root}/`))).toBe(true);
  expect(root).toMatch(/^emoface-psychds-\d{4}-\d{2}-\d{2}$/);
  return {
    status: 200,
    files: new Map(entries.map(([p, b]) => [p.slice(root.length + 1), b])),
    type: res.headers.get('content-type') ?? '',
  };
}

const text = (b: Uint8Array) => new TextDecoder().decode(b);

describe('Psych-DS export', { timeout: 60_000 }, () => {
  it('is a valid Psych-DS dataset whose rows are the tidy CSV export’s', async () => {
    server = await startTest();
    const ids = ['psy-1', 'psy/2 (lab B)'];
    for (const id of ids) {
      const p = participant(id);
      const { sessionId, token } = await createSession(server.url, p.body);
      for (const t of p.trials.slice(0, 4))
        await call(server.url, 'PUT', `/api/sessions/${sessionId}/trials/${t.index}`, { token, body: t });
    }
    const { status, files, type } = await zipOf(server.url);
    expect(status).toBe(200);
    expect(type).toBe('application/zip');
    expect(checkPsychDs(files)).toEqual([]);
    expect([...files.keys()].sort()).toEqual([
      'data/study-broekens2010_subject-psy1_data.csv',
      'data/study-broekens2010_subject-psy2labB_data.csv',
      'dataset_description.json',
    ]);
    const meta = JSON.parse(text(files.get('dataset_description.json')!));
    expect(meta).toMatchObject({
      '@context': 'https://schema.org',
      '@type': 'Dataset',
      name: 'Dynamic facial expressions of emotion (Broekens, Qu & Brinkman)',
      schemaVersion: 'Psych-DS 0.1.0',
    });
    expect(meta.variableMeasured.map((v: { name: string }) => v.name)).toEqual(PSYCHDS_COLUMNS);
    for (const v of meta.variableMeasured) {
      expect(v['@type']).toBe('PropertyValue');
      expect(v.description.length).toBeGreaterThan(10);
    }
    expect(meta.variableMeasured.find((v: { name: string }) => v.name === 'response_time_ms').unitText).toBe(
      'millisecond',
    );
    // The same rows as GET /api/admin/export.csv, less its server-internal first column.
    expect(PSYCHDS_COLUMNS).toEqual(CSV_COLUMNS.slice(1));
    const csv = parseCsv((await call(server.url, 'GET', '/api/admin/export.csv', { token: ADMIN })).text);
    const fromCsv = csv
      .slice(1)
      .filter((r) => r.length > 1)
      .map((r) => r.slice(1));
    const fromPsychDs = [...files]
      .filter(([p]) => p.startsWith('data/'))
      .flatMap(([, b]) => parseCsv(text(b)).slice(1));
    expect(fromPsychDs.length).toBe(2 * 4 * 10);
    expect(new Set(fromPsychDs.map((r) => r.join('\u0001')))).toEqual(
      new Set(fromCsv.map((r) => r.join('\u0001'))),
    );
  });

  it('needs the admin token, and says so when nothing is stored yet', async () => {
    server = await startTest();
    const anon = await fetch(`${server.url}/api/admin/export.psychds.zip`);
    expect(anon.status).toBe(401);
    const empty = await call(server.url, 'GET', '/api/admin/export.psychds.zip', { token: ADMIN });
    expect(empty.status).toBe(409);
    expect(empty.json.message).toMatch(
      /no sessions stored yet: a Psych-DS dataset needs at least one data file/,
    );
  });

  it('keeps a second session of the same participant in its own file', () => {
    const a = participant('same').doc;
    const b = { ...a, session: { ...a.session, id: 'sim-same-2' } };
    const files = psychDsFiles([a, b], '2026-02-03T04:05:06.000Z');
    expect([...files.keys()]).toEqual([
      'dataset_description.json',
      'data/study-broekens2010_subject-same_data.csv',
      'data/study-broekens2010_subject-same_session-2_data.csv',
    ]);
    expect(keywordValue('-_-')).toBe('unknown');
    expect(() => psychDsFiles([], '2026-02-03T04:05:06.000Z')).toThrow(/needs at least one data file/);
  });

  it('the check fails on what the specification forbids', () => {
    const good = psychDsFiles([participant('chk').doc], '2026-02-03T04:05:06.000Z');
    const bytes = (m: Map<string, string>) => new Map([...m].map(([k, v]) => [k, strToU8(v)]));
    const meta = JSON.parse(good.get('dataset_description.json')!);
    const broken = (edit: (m: Map<string, string>) => void) => {
      const m = new Map(good);
      edit(m);
      return checkPsychDs(bytes(m));
    };
    expect(checkPsychDs(bytes(good))).toEqual([]);
    const [dataPath, dataText] = [...good].find(([p]) => p.startsWith('data/'))!;
    expect(broken((m) => m.delete('dataset_description.json'))).toContain(
      'dataset_description.json: missing from the root',
    );
    expect(
      broken((m) => m.set('dataset_description.json', JSON.stringify({ ...meta, description: undefined }))),
    ).toContain('dataset_description.json: description is missing or empty');
    expect(
      broken((m) => m.set('dataset_description.json', JSON.stringify({ ...meta, '@type': 'Thing' }))),
    ).toEqual(['dataset_description.json: @type is "Thing", not Dataset']);
    expect(
      broken((m) => {
        m.delete(dataPath);
        m.set('data/trials_data.csv', dataText);
      }),
    ).toEqual([
      'data/trials_data.csv: the name is not keyword formatted (key-value_…_data.csv, keys a-z, values a-zA-Z0-9)',
    ]);
    expect(broken((m) => m.set(dataPath, dataText + 'only,three,cells\r\n'))[0]).toMatch(
      /has 3 cells, the header 25/,
    );
    expect(broken((m) => m.set(dataPath, 'extra_column\r\n1\r\n'))).toEqual([
      `${dataPath}: column "extra_column" is not in variableMeasured`,
    ]);
    expect(broken((m) => m.delete(dataPath))).toEqual(['data/: missing or empty']);
  });

  it('emoface-analysis export --psych-ds writes the same dataset from the same documents', async (ctx) => {
    const python = join(ROOT, 'analysis/.venv/bin/python');
    if (!existsSync(python)) return ctx.skip(); // set up by the analysis tests (analysis/run-tests.sh)
    const dir = mkdtempSync(join(tmpdir(), 'emoface-psychds-'));
    try {
      const docs = [participant('py-1').doc, participant('py 2').doc];
      const exportedAt = '2026-02-03T04:05:06.000Z';
      writeFileSync(
        join(dir, 'export.json'),
        JSON.stringify({ schemaVersion: 'emoface-results-export/1', exportedAt, results: docs }),
      );
      execFileSync(
        python,
        [
          '-m',
          'emoface_analysis.cli',
          'export',
          '--psych-ds',
          join(dir, 'ds'),
          '--exported-at',
          exportedAt,
          '-q',
          join(dir, 'export.json'),
        ],
        { cwd: join(ROOT, 'analysis'), encoding: 'utf8' },
      );
      const walk = (d: string): string[] =>
        readdirSync(d).flatMap((f) => (statSync(join(d, f)).isDirectory() ? walk(join(d, f)) : [join(d, f)]));
      const py = new Map(
        walk(join(dir, 'ds')).map((f) => [relative(join(dir, 'ds'), f), new Uint8Array(readFileSync(f))]),
      );
      expect(checkPsychDs(py)).toEqual([]);
      const ts = psychDsFiles(docs, exportedAt);
      expect([...py.keys()].sort()).toEqual([...ts.keys()].sort());
      for (const [path, content] of ts) expect(text(py.get(path)!), path).toBe(content);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});
