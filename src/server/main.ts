/**
 * The results server's entry point: builds the app when dist/ is missing or stale (a development
 * install; a production install serves the dist/ it was shipped), then serves the viewer, the study and
 * the results API on one port. `npm start` runs it (scripts/start.js: from source under tsx, or
 * compiled, dist-server/server/main.js, with plain node). Configuration: see config.ts and docs/server.md.
 */
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { ensureBuilt } from './build.js';
import { loadConfig } from './config.js';
import { startServer } from './server.js';
import { redactUrl } from './store-pg.js';

async function main(): Promise<void> {
  const root = process.cwd();
  const config = loadConfig();
  if (!config.noBuild) ensureBuilt(root, config.distDir, (line) => console.log(line));
  const running = await startServer(config);
  const { url, admin } = running;
  const study = ['study.html', join('study', 'index.html')].find((p) => existsSync(join(config.distDir, p)));
  const data = config.databaseUrl ? `PostgreSQL ${redactUrl(config.databaseUrl)}` : config.dataDir;
  console.log(`emoface results server listening on ${url} (data: ${data})`);
  console.log(`  viewer:  ${url}/`);
  console.log(
    study
      ? `  study:   ${url}/${study.replace(/index\.html$/, '')}`
      : '  study:   (no study page in this build)',
  );
  console.log(`  API:     ${url}/api/openapi.json`);
  if (admin.source === 'env') console.log('  admin token: from EMOFACE_ADMIN_TOKEN');
  else if (admin.source === 'generated')
    console.log(`  admin token (generated now, shown once; kept in ${admin.path}):\n    ${admin.token}`);
  else console.log(`  admin token: in ${admin.path}`);

  let stopping = false;
  const stop = (signal: string) => {
    if (stopping) return;
    stopping = true;
    console.log(`emoface: ${signal}, closing …`);
    const force = setTimeout(() => process.exit(1), 10_000);
    force.unref();
    running.close().then(
      () => process.exit(0),
      () => process.exit(1),
    );
  };
  process.on('SIGINT', () => stop('SIGINT'));
  process.on('SIGTERM', () => stop('SIGTERM'));
}

main().catch((err: unknown) => {
  console.error(`emoface: ${(err as Error).message}`);
  process.exit(1);
});
