import { defineConfig } from 'vitest/config';
import { pgBinDir } from './src/server/pg-cluster.js';

/** Without PostgreSQL the `postgres` project's tests are all SKIPPED (a name pattern nothing matches), never passed. */
const HAVE_PG = pgBinDir() !== undefined;

/**
 * Server test files that run on SQLite only: its own database and faults, and the production install
 * (once per run is enough: it compiles better-sqlite3).
 */
const SQLITE_ONLY = [
  'tests/server/db.test.ts',
  'tests/server/faults.test.ts',
  'tests/server/sqlite-durability.test.ts',
  'tests/server/production.test.ts',
];
/** Tests of what only PostgreSQL has: its migrations, several app processes on one database. */
const POSTGRES_ONLY = ['tests/server/pg.test.ts', 'tests/server/cluster.test.ts'];

export default defineConfig({
  test: {
    environment: 'node',
    // Some tests spawn the CLIs (tsx start-up) or a server; generous on a loaded 2-core machine.
    testTimeout: 30_000,
    // jsPsych's ESM build imports 'seedrandom/lib/alea' without an extension, which node cannot
    // resolve: let Vite bundle it for the tests (in a page a bundler does the same).
    server: { deps: { inline: ['jspsych'] } },
    projects: [
      {
        // every test; the server's on SQLite (the default store)
        extends: true,
        test: {
          name: 'sqlite',
          include: ['tests/**/*.test.ts'],
          exclude: ['tests/e2e/**', 'node_modules/**', ...POSTGRES_ONLY],
        },
      },
      {
        // the server's tests again, on PostgreSQL: a throwaway cluster for the run (pg-setup.ts)
        extends: true,
        test: {
          name: 'postgres',
          include: ['tests/server/**/*.test.ts'],
          exclude: [
            ...SQLITE_ONLY,
            // no store in these
            'tests/server/config.test.ts',
            'tests/server/csv-guard.test.ts',
            'tests/server/static-server.test.ts',
          ],
          env: { EMOFACE_TEST_STORE: 'postgres' },
          globalSetup: ['tests/server/pg-setup.ts'],
          ...(HAVE_PG ? {} : { testNamePattern: '^(?!)' }),
        },
      },
    ],
  },
});
