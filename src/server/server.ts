import type { AddressInfo } from 'node:net';
import type { Server } from 'node:http';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { createApp, loadHeadCatalogue, PACKAGE_HEAD_CATALOGUE } from './app.js';
import { loadAdminToken, SessionTokens, type AdminToken } from './auth.js';
import type { ServerConfig } from './config.js';
import { PgBackend } from './store-pg.js';
import { SqliteBackend } from './store-sqlite.js';
import { ResultsStore, type StoreBackend } from './store.js';

/** A listening results server. */
export interface RunningServer {
  readonly server: Server;
  /** e.g. http://127.0.0.1:8080 (the host it listens on; localhost for all interfaces). */
  readonly url: string;
  readonly port: number;
  readonly admin: AdminToken;
  readonly store: ResultsStore;
  /** 'sqlite' (the data directory) or 'postgres' (EMOFACE_DATABASE_URL). */
  readonly storeKind: 'sqlite' | 'postgres';
  /** Stops accepting connections, waits for open requests, closes the database. */
  close(): Promise<void>;
}

/**
 * The database of `config`: PostgreSQL when `databaseUrl` is set, else SQLite in `dataDir`. Opening
 * checks the schema and migrates it (db.ts, store-pg.ts).
 */
export async function openBackend(config: ServerConfig): Promise<StoreBackend> {
  if (config.databaseUrl !== undefined) return PgBackend.open(config.databaseUrl, quotaBytes(config));
  return new SqliteBackend(config.dataDir);
}

/** The data quota of `config` in bytes (`EMOFACE_MAX_DATA_MB`; 0 there: Infinity, none). */
export function quotaBytes(config: ServerConfig): number {
  return config.maxDataMb > 0 ? config.maxDataMb * 1048576 : Infinity;
}

/** The head catalogue file of `config` ({@link ServerConfig.headCatalogue}). */
export function headCatalogueFile(config: ServerConfig): string {
  if (config.headCatalogue !== undefined) return config.headCatalogue;
  const served = join(config.distDir, 'heads', 'heads.json');
  return existsSync(served) ? served : PACKAGE_HEAD_CATALOGUE;
}

/** Opens the database of `config` and starts listening. Does not build the app (see build.ts). */
export async function startServer(config: ServerConfig, log?: (m: string) => void): Promise<RunningServer> {
  const headCatalogue = loadHeadCatalogue(headCatalogueFile(config));
  const backend = await openBackend(config);
  try {
    const store = new ResultsStore(backend, undefined, quotaBytes(config));
    const admin = await loadAdminToken(backend, config.adminToken);
    const tokens = await SessionTokens.load(backend, config.sessionSecret);
    const server = createApp({
      store,
      tokens,
      adminToken: admin.token,
      distDir: config.distDir,
      rateLimitPerMinute: config.rateLimitPerMinute,
      trustProxy: config.trustProxy,
      sessionsPerHour: config.sessionsPerHour,
      maxConnectionsPerClient: config.maxConnectionsPerClient,
      corsOrigins: config.corsOrigins,
      headCatalogue,
      ...(log ? { log } : {}),
    });
    await new Promise<void>((resolve, reject) => {
      server.once('error', reject);
      server.listen(config.port, config.host, () => {
        server.off('error', reject);
        resolve();
      });
    });
    const port = (server.address() as AddressInfo).port;
    const host = config.host === '0.0.0.0' || config.host === '::' ? 'localhost' : config.host;
    return {
      server,
      url: `http://${host.includes(':') ? `[${host}]` : host}:${port}`,
      port,
      admin,
      store,
      storeKind: backend instanceof PgBackend ? 'postgres' : 'sqlite',
      close: () =>
        new Promise<void>((resolve, reject) => {
          // Kept-alive connections (75 s, app.ts) close as soon as their request is answered.
          const idle = setInterval(() => server.closeIdleConnections(), 50);
          server.close(() => {
            clearInterval(idle);
            store.close().then(resolve, reject);
          });
          server.closeIdleConnections();
        }),
    };
  } catch (err) {
    await backend.close().catch(() => undefined);
    throw err;
  }
}
