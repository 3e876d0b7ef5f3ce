// ESLint flat config. The engine purity rule is the important one: src/engine/
// must stay data, math and state, with time and randomness passed in. The import rules keep the arrows
// pointing down: only src/render/ imports three; src/ and bench/ never import scripts/ or tests/, and
// scripts/ never imports tests/ (tests/ may import anything). A file matched by several blocks gets the
// last block's no-restricted-imports, so each block lists every pattern that applies to it.
import js from '@eslint/js';
import tseslint from 'typescript-eslint';

const THREE_ONLY_IN_RENDER = { group: ['three', 'three/*'], message: 'Only src/render/ imports three.' };

// Relative imports that climb out to a top-level scripts/ or tests/ folder.
const NO_SCRIPTS_OR_TESTS = {
  regex: '^(\\.\\./)+(scripts|tests)(/|$)',
  message:
    'src/ and bench/ never import scripts/ or tests/ (arrows point down): move what both need into src/.',
};
const NO_TESTS = {
  regex: '^(\\.\\./)+tests(/|$)',
  message: 'scripts/ never imports tests/ (arrows point down): move what both need into scripts/ or src/.',
};

/**
 * The rooms of src/ and what each may import (docs/architecture.md): engine ← render ← (study,
 * element, app, rig ← rig-editor) ← cli; the server builds on the study's data contract; generated/
 * (types and validators from schemas/) is a leaf anyone may use.
 */
const LAYERS = {
  engine: [],
  generated: [],
  render: ['engine', 'generated'],
  study: ['engine', 'render', 'generated'],
  element: ['engine', 'render', 'generated'],
  app: ['engine', 'render', 'generated'],
  rig: ['engine', 'render', 'generated'],
  'rig-editor': ['engine', 'render', 'rig', 'generated'],
  server: ['engine', 'study', 'generated'],
  jspsych: ['engine', 'render', 'study', 'generated'],
  cli: ['engine', 'render', 'study', 'rig', 'element', 'server', 'jspsych', 'generated'],
};

/** A relative import into another src/ room that `layer` may not use. */
function layerRule(layer, allowed) {
  const others = Object.keys(LAYERS).filter((l) => l !== layer && !allowed.includes(l));
  return {
    regex: `^(\\.\\./)+(${others.join('|')})(/|$)`,
    message: `src/${layer}/ may import only ${allowed.length ? allowed.map((l) => `src/${l}/`).join(', ') : 'nothing else in src/'} (arrows point down; see docs/architecture.md).`,
  };
}

const ENGINE_FORBIDDEN_GLOBALS = [
  'window',
  'document',
  'navigator',
  'performance',
  'requestAnimationFrame',
  'cancelAnimationFrame',
  'setTimeout',
  'setInterval',
  'clearTimeout',
  'clearInterval',
  'localStorage',
  'sessionStorage',
  'fetch',
  'HTMLElement',
  'process',
].map((name) => ({
  name,
  message: `src/engine/ is pure: no DOM, clocks, timers or I/O (${name}). Pass time and data in.`,
}));

export default tseslint.config(
  {
    ignores: [
      'dist/**',
      'dist-lib/**',
      'dist-server/**',
      'release/**',
      'docs/api/**',
      '.cache/**',
      'src/generated/**',
      'node_modules/**',
      'public/**',
      'analysis/**',
      'coverage/**',
      'data/**',
    ],
  },
  js.configs.recommended,
  ...tseslint.configs.recommended,
  {
    languageOptions: { globals: { console: 'readonly', process: 'readonly', URL: 'readonly' } },
    rules: {
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_' }],
    },
  },
  ...Object.entries(LAYERS).map(([layer, allowed]) => ({
    files: [`src/${layer}/**/*.ts`],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            ...(layer === 'render' ? [] : [THREE_ONLY_IN_RENDER]),
            NO_SCRIPTS_OR_TESTS,
            layerRule(layer, allowed),
          ],
        },
      ],
    },
  })),
  {
    files: ['bench/**/*.ts'],
    rules: { 'no-restricted-imports': ['error', { patterns: [NO_SCRIPTS_OR_TESTS] }] },
  },
  {
    files: ['scripts/**/*.ts'],
    rules: { 'no-restricted-imports': ['error', { patterns: [THREE_ONLY_IN_RENDER, NO_TESTS] }] },
  },
  {
    files: ['tests/**/*.ts'],
    rules: { 'no-restricted-imports': ['error', { patterns: [THREE_ONLY_IN_RENDER] }] },
  },
  {
    files: ['src/engine/**/*.ts'],
    rules: {
      'no-restricted-globals': ['error', ...ENGINE_FORBIDDEN_GLOBALS],
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            THREE_ONLY_IN_RENDER,
            NO_SCRIPTS_OR_TESTS,
            {
              group: ['node:*', 'fs', 'path', 'os', 'child_process'],
              message: 'src/engine/ is pure: no Node I/O.',
            },
            layerRule('engine', LAYERS.engine),
          ],
        },
      ],
      'no-restricted-properties': [
        'error',
        { object: 'Math', property: 'random', message: 'Use a seeded generator passed in (createRng).' },
        { object: 'Date', property: 'now', message: 'The caller owns time.' },
      ],
      'no-restricted-syntax': [
        'error',
        { selector: "NewExpression[callee.name='Date']", message: 'The caller owns time.' },
      ],
    },
  },
);
