/** setupFile of the `postgres` project: every test is skipped (not passed) when there is no cluster (pg-setup.ts). */
import { beforeEach, inject } from 'vitest';

beforeEach((ctx) => {
  if (!inject('pgUrl')) ctx.skip('PostgreSQL is not installed (apt-get install postgresql)');
});
