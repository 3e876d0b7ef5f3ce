import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    environment: 'node',
    // Some tests spawn the CLIs (tsx start-up) or a server; generous on a loaded 2-core machine.
    testTimeout: 30_000,
    include: ['tests/**/*.test.ts'],
    exclude: ['tests/e2e/**', 'node_modules/**'],
    // jsPsych's ESM build imports 'seedrandom/lib/alea' without an extension, which node cannot
    // resolve: let Vite bundle it for the tests (in a page a bundler does the same).
    server: { deps: { inline: ['jspsych'] } },
  },
});
