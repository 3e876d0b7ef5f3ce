/**
 * vitest globalSetup of the `postgres` project: one throwaway PostgreSQL cluster for the whole run
 * (src/server/pg-cluster.ts), shared by every test file (each server gets a database of its own,
 * helpers.ts storeEnv), stopped and removed afterwards. Without PostgreSQL installed it says so, and
 * vitest.config.ts marks every test of the project skipped: never passed.
 */
import type { TestProject } from 'vitest/node';
import { pgBinDir, startPgCluster, type PgCluster } from '../../src/server/pg-cluster.js';

declare module 'vitest' {
  export interface ProvidedContext {
    /** Admin URL of the run's cluster; '' when PostgreSQL is not installed. */
    pgUrl: string;
  }
}

let cluster: PgCluster | undefined;

export async function setup(project: TestProject): Promise<void> {
  if (!pgBinDir()) {
    console.warn(
      'postgres project: PostgreSQL is not installed (apt-get install postgresql): its server tests are SKIPPED, not passed',
    );
    project.provide('pgUrl', '');
    return;
  }
  cluster = await startPgCluster();
  project.provide('pgUrl', cluster.url);
}

export function teardown(): void {
  cluster?.stop();
}
