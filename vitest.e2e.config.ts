import { defineConfig } from 'vitest/config';

// Browser tests: they drive Debian's chromium with playwright-core and run one file at a time
// (the machine has 2 cores and SwiftShader WebGL is CPU-heavy).
export default defineConfig({
  test: {
    environment: 'node',
    include: ['tests/e2e/**/*.test.ts'],
    fileParallelism: false,
    testTimeout: 120_000,
    hookTimeout: 180_000,
  },
});
