import { resolve } from 'node:path';

/** Everything the server reads from its environment, resolved once at start. */
export interface ServerConfig {
  /** TCP port; 0 picks a free one (tests). Env PORT, default 8080. */
  readonly port: number;
  /** Interface to listen on. Env HOST, default 0.0.0.0 (all interfaces: participants reach it). */
  readonly host: string;
  /** Directory of the database, the server secret and the generated admin token. Env EMOFACE_DATA, default ./data. */
  readonly dataDir: string;
  /** Built app to serve (vite's outDir). Default ./dist. */
  readonly distDir: string;
  /** Admin token from EMOFACE_ADMIN_TOKEN; when absent one is generated into the data directory. */
  readonly adminToken: string | undefined;
  /** Requests per minute per client IP (token bucket, burst of the same size). Env EMOFACE_RATE_LIMIT, default 600; 0 disables. */
  readonly rateLimitPerMinute: number;
  /** New sessions per client IP per hour. Env EMOFACE_SESSIONS_PER_HOUR, default 60; 0 disables. */
  readonly sessionsPerHour: number;
  /** Total size of the stored data (MiB) past which writes get 507. Env EMOFACE_MAX_DATA_MB, default 1024; 0 disables. */
  readonly maxDataMb: number;
  /** Open connections per client IP (not behind a proxy). Env EMOFACE_MAX_CONNECTIONS, default 64; 0 disables. */
  readonly maxConnectionsPerClient: number;
  /** Take the client IP from X-Forwarded-For (behind a reverse proxy only). Env EMOFACE_TRUST_PROXY=1. */
  readonly trustProxy: boolean;
  /** Origins allowed to call the participant API cross-origin. Env EMOFACE_CORS_ORIGINS (comma-separated); default none (CORS off). */
  readonly corsOrigins: readonly string[];
  /**
   * PostgreSQL instead of SQLite: env EMOFACE_DATABASE_URL (postgres://user:password@host:port/db).
   * Unset: the SQLite database in the data directory.
   */
  readonly databaseUrl: string | undefined;
  /**
   * Secret of the session write tokens: env EMOFACE_SECRET (at least 16 characters), the same for
   * every process of a deployment. Unset: kept by the store (`server-secret` in the data directory,
   * or a row of the PostgreSQL database that every process reads).
   */
  readonly sessionSecret: string | undefined;
  /**
   * The head catalogue (schemas/heads.schema.json) that sessions of protocols sampling heads are checked
   * against: env EMOFACE_HEAD_CATALOGUE (a path). Unset: the catalogue the server serves
   * (`<distDir>/heads/heads.json`) when there is one, else the package's `public/heads/heads.json`.
   */
  readonly headCatalogue: string | undefined;
  /** Skip the build-if-needed step. Env EMOFACE_NO_BUILD=1 (tests, or a deploy that ships dist/). */
  readonly noBuild: boolean;
}

function intVar(env: NodeJS.ProcessEnv, name: string, fallback: number, min: number, max: number): number {
  const raw = env[name];
  if (raw === undefined || raw === '') return fallback;
  const n = Number(raw);
  if (!Number.isInteger(n) || n < min || n > max)
    throw new Error(`${name}=${JSON.stringify(raw)} is not an integer in [${min}, ${max}]`);
  return n;
}

/** Reads the configuration from `env` (default process.env), relative paths against `cwd`. Throws naming a bad variable. */
export function loadConfig(env: NodeJS.ProcessEnv = process.env, cwd: string = process.cwd()): ServerConfig {
  const adminToken = env.EMOFACE_ADMIN_TOKEN;
  if (adminToken !== undefined && adminToken !== '' && adminToken.length < 16)
    throw new Error('EMOFACE_ADMIN_TOKEN must be at least 16 characters long');
  const databaseUrl = env.EMOFACE_DATABASE_URL || undefined;
  if (databaseUrl !== undefined && !/^postgres(ql)?:\/\//.test(databaseUrl))
    throw new Error(
      'EMOFACE_DATABASE_URL must be a PostgreSQL URL (postgres://user:password@host:port/database); unset it for SQLite in EMOFACE_DATA',
    );
  const sessionSecret = env.EMOFACE_SECRET || undefined;
  if (sessionSecret !== undefined && sessionSecret.length < 16)
    throw new Error('EMOFACE_SECRET must be at least 16 characters long');
  return {
    port: intVar(env, 'PORT', 8080, 0, 65535),
    host: env.HOST || '0.0.0.0',
    dataDir: resolve(cwd, env.EMOFACE_DATA || 'data'),
    distDir: resolve(cwd, 'dist'),
    adminToken: adminToken || undefined,
    rateLimitPerMinute: intVar(env, 'EMOFACE_RATE_LIMIT', 600, 0, 10_000_000),
    sessionsPerHour: intVar(env, 'EMOFACE_SESSIONS_PER_HOUR', 60, 0, 10_000_000),
    maxDataMb: intVar(env, 'EMOFACE_MAX_DATA_MB', 1024, 0, 100_000_000),
    maxConnectionsPerClient: intVar(env, 'EMOFACE_MAX_CONNECTIONS', 64, 0, 1_000_000),
    trustProxy: env.EMOFACE_TRUST_PROXY === '1',
    corsOrigins: (env.EMOFACE_CORS_ORIGINS ?? '')
      .split(',')
      .map((s) => s.trim())
      .filter((s) => s !== ''),
    databaseUrl,
    sessionSecret,
    headCatalogue: env.EMOFACE_HEAD_CATALOGUE ? resolve(cwd, env.EMOFACE_HEAD_CATALOGUE) : undefined,
    noBuild: env.EMOFACE_NO_BUILD === '1',
  };
}
