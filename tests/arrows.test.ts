import { ESLint } from 'eslint';
import { describe, expect, it } from 'vitest';

const root = new URL('..', import.meta.url).pathname;
const eslint = new ESLint({ cwd: root });
/** Lint messages of `code` as if it were the file at `path` (relative to the repo root). */
const lint = async (path: string, code: string) => {
  const [result] = await eslint.lintText(code, { filePath: `${root}${path}` });
  return result!.messages.map((m) => m.message).join('\n');
};
const importing = (from: string) => `import { x } from '${from}';\nexport const y = x;\n`;

describe('arrows point down (lint rule)', { timeout: 60_000 }, () => {
  it.each([
    [
      'src/cli/__probe__.ts',
      '../../tests/server/helpers.js',
      /src\/ and bench\/ never import scripts\/ or tests\//,
    ],
    ['src/rig/__probe__.ts', '../../scripts/heads/geometry.js', /never import scripts\/ or tests\//],
    ['src/render/__probe__.ts', '../../tests/e2e/browser.js', /never import scripts\/ or tests\//],
    ['src/engine/__probe__.ts', '../../scripts/goldens.js', /never import scripts\/ or tests\//],
    ['bench/__probe__.ts', '../tests/server/helpers.js', /never import scripts\/ or tests\//],
    ['bench/lib/__probe__.ts', '../../scripts/goldens.js', /never import scripts\/ or tests\//],
    ['scripts/__probe__.ts', '../tests/e2e/browser.js', /scripts\/ never imports tests\//],
    ['scripts/heads/__probe__.ts', '../../tests/e2e/browser.js', /scripts\/ never imports tests\//],
  ])('%s may not import %s', async (path, from, message) => {
    expect(await lint(path, importing(from))).toMatch(message);
  });

  it.each([
    ['src/cli/__probe__.ts', '../engine/index.js'],
    ['bench/lib/__probe__.ts', '../../src/server/harness.js'],
    ['scripts/__probe__.ts', '../src/cli/render.js'],
    ['tests/e2e/__probe__.ts', '../../scripts/goldens.js'],
    ['tests/__probe__.ts', '../bench/lib/stats.js'],
  ])('%s may import %s', async (path, from) => {
    expect(await lint(path, importing(from))).toBe('');
  });

  it('keeps the three rule beside it: only src/render/ imports three', async () => {
    expect(await lint('src/cli/__probe__.ts', importing('three'))).toMatch(
      /Only src\/render\/ imports three/,
    );
    expect(await lint('scripts/__probe__.ts', importing('three'))).toMatch(
      /Only src\/render\/ imports three/,
    );
    expect(await lint('src/render/__probe__.ts', importing('three'))).toBe('');
  });

  it.each([
    ['src/engine/__probe__.ts', '../render/index.js'],
    ['src/render/__probe__.ts', '../study/session.js'],
    ['src/render/__probe__.ts', '../rig/params.js'],
    ['src/study/screens/__probe__.ts', '../../rig-editor/store.js'],
    ['src/rig/__probe__.ts', '../rig-editor/store.js'],
    ['src/element/__probe__.ts', '../cli/render.js'],
    ['src/server/__probe__.ts', '../render/index.js'],
    ['src/study/__probe__.ts', '../server/static.js'],
    ['src/study/__probe__.ts', '../jspsych/plugin.js'],
    ['src/jspsych/__probe__.ts', '../element/index.js'],
  ])('the rooms of src/: %s may not import %s', async (path, from) => {
    expect(await lint(path, importing(from))).toMatch(/may import only .*arrows point down/);
  });

  it.each([
    ['src/render/__probe__.ts', '../engine/index.js'],
    ['src/study/screens/__probe__.ts', '../../render/index.js'],
    ['src/study/screens/__probe__.ts', '../html.js'],
    ['src/rig-editor/panels/__probe__.ts', '../../rig/params.js'],
    ['src/server/__probe__.ts', '../study/canonical.js'],
    ['src/cli/__probe__.ts', '../server/static.js'],
    ['src/rig/__probe__.ts', '../generated/schema-types.js'],
    ['src/jspsych/__probe__.ts', '../study/respond.js'],
  ])('the rooms of src/: %s may import %s', async (path, from) => {
    expect(await lint(path, importing(from))).toBe('');
  });

  it('keeps the three rule in every room but render', async () => {
    expect(await lint('src/study/__probe__.ts', importing('three'))).toMatch(
      /Only src\/render\/ imports three/,
    );
    expect(await lint('src/rig/__probe__.ts', importing('three'))).toMatch(
      /Only src\/render\/ imports three/,
    );
  });
});
