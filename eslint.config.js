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
  {
    files: ['src/**/*.ts'],
    ignores: ['src/render/**'],
    rules: {
      'no-restricted-imports': ['error', { patterns: [THREE_ONLY_IN_RENDER, NO_SCRIPTS_OR_TESTS] }],
    },
  },
  {
    files: ['src/render/**/*.ts', 'bench/**/*.ts'],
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
            {
              group: ['../render/*', '../study/*', '../server/*', '../cli/*'],
              message: 'src/engine/ depends on nothing else in emoface.',
            },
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
