// ESLint flat config. The engine purity rule is the important one: src/engine/
// must stay data, math and state, with time and randomness passed in.
import js from '@eslint/js';
import tseslint from 'typescript-eslint';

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
    files: ['src/**/*.ts', 'tests/**/*.ts', 'scripts/**/*.ts'],
    ignores: ['src/render/**'],
    rules: {
      'no-restricted-imports': [
        'error',
        { patterns: [{ group: ['three', 'three/*'], message: 'Only src/render/ imports three.' }] },
      ],
    },
  },
  {
    files: ['src/engine/**/*.ts'],
    rules: {
      'no-restricted-globals': ['error', ...ENGINE_FORBIDDEN_GLOBALS],
      'no-restricted-imports': [
        'error',
        {
          patterns: [
            { group: ['three', 'three/*'], message: 'Only src/render/ imports three.' },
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
