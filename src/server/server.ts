import type Database from 'better-sqlite3';
import type { AddressInfo } from 'node:net';
import type { Server } from 'node:http';
import { createApp } from './app.js';
import { loadAdminToken, SessionTokens, type AdminToken } from './auth.js';
import type { ServerConfig } from './config.js';
import { openDatabase } from './db.js';
import { ResultsStore } from './store.js';

/** A listening results server. */
export interface RunningServer {
  readonly server: Server;
  /** e.g. http://127.0.0.1:8080 (the host it listens on; localhost for all interfaces). */
  readonly url: string;
  readonly port: number;
  readonly admin: AdminToken;
  readonly store: ResultsStore;
  /** The database connection (diagnostics and fault tests). */
  readonly db: Database.Database;
  /** Stops accepting connections, waits for open requests, closes the database. */
  close(): Promise<void>;
}

/** Opens the database in `config.dataDir` and starts listening. Does not build the app (see build.ts). */
export async function startServer(config: ServerConfig, log?: (m: string) => void): Promise<RunningServer> {
  const db = openDatabase(config.dataDir);
  const store = new ResultsStore(db, undefined, config.maxDataMb > 0 ? config.maxDataMb * 1048576 : Infinity);
  const admin = loadAdminToken(config.dataDir, config.adminToken);
  const tokens = SessionTokens.load(config.dataDir);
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
    db,
    close: () =>
      new Promise<void>((resolve) => {
        server.close(() => {
          db.close();
          resolve();
        });
        server.closeIdleConnections();
      }),
  };
}
