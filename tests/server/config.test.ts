import { mkdirSync, utimesSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterEach, describe, expect, it } from 'vitest';
import { buildReason, ensureBuilt } from '../../src/server/build.js';
import { loadConfig } from '../../src/server/config.js';
import { tempDir } from '../../src/server/harness.js';

const cleanups: (() => void)[] = [];
afterEach(() => cleanups.splice(0).forEach((c) => c()));

describe('loadConfig', () => {
  it('has the documented defaults', () => {
    expect(loadConfig({}, '/srv/app')).toEqual({
      port: 8080,
      host: '0.0.0.0',
      dataDir: '/srv/app/data',
      distDir: '/srv/app/dist',
      adminToken: undefined,
      rateLimitPerMinute: 600,
      sessionsPerHour: 60,
      maxDataMb: 1024,
      maxConnectionsPerClient: 64,
      trustProxy: false,
      corsOrigins: [],
      databaseUrl: undefined,
      sessionSecret: undefined,
      noBuild: false,
    });
  });

  it('reads every variable', () => {
    const c = loadConfig(
      {
        PORT: '9000',
        HOST: '127.0.0.1',
        EMOFACE_DATA: '/var/emoface',
        EMOFACE_ADMIN_TOKEN: 'a'.repeat(20),
        EMOFACE_RATE_LIMIT: '0',
        EMOFACE_TRUST_PROXY: '1',
        EMOFACE_CORS_ORIGINS: 'https://a.example, https://b.example',
        EMOFACE_NO_BUILD: '1',
        EMOFACE_DATABASE_URL: 'postgres://emoface:pw@db.example:5432/emoface',
        EMOFACE_SECRET: 's'.repeat(32),
      },
      '/srv/app',
    );
    expect(c).toMatchObject({
      port: 9000,
      host: '127.0.0.1',
      dataDir: '/var/emoface',
      adminToken: 'a'.repeat(20),
      rateLimitPerMinute: 0,
      trustProxy: true,
      corsOrigins: ['https://a.example', 'https://b.example'],
      databaseUrl: 'postgres://emoface:pw@db.example:5432/emoface',
      sessionSecret: 's'.repeat(32),
      noBuild: true,
    });
  });

  it('names a bad variable and its allowed values', () => {
    expect(() => loadConfig({ PORT: 'http' })).toThrow('PORT="http" is not an integer in [0, 65535]');
    expect(() => loadConfig({ EMOFACE_RATE_LIMIT: '-1' })).toThrow(/EMOFACE_RATE_LIMIT/);
    expect(() => loadConfig({ EMOFACE_ADMIN_TOKEN: 'short' })).toThrow(/at least 16 characters/);
    expect(() => loadConfig({ EMOFACE_DATABASE_URL: 'mysql://x/y' })).toThrow(
      /EMOFACE_DATABASE_URL must be a PostgreSQL URL \(postgres:\/\//,
    );
    expect(() => loadConfig({ EMOFACE_SECRET: 'short' })).toThrow(/EMOFACE_SECRET must be at least 16/);
  });
});

describe('buildReason (npm start builds only when needed)', () => {
  it('builds when dist/ is missing or older than a source, not otherwise', () => {
    const { dir, cleanup } = tempDir('emoface-build-');
    cleanups.push(cleanup);
    const dist = join(dir, 'dist');
    mkdirSync(join(dir, 'src/server'), { recursive: true });
    mkdirSync(join(dir, 'src/app'), { recursive: true });
    writeFileSync(join(dir, 'index.html'), '');
    writeFileSync(join(dir, 'src/app/main.ts'), '');
    writeFileSync(join(dir, 'src/server/main.ts'), '');
    expect(buildReason(dir, dist)).toMatch(/no build yet/);
    mkdirSync(dist);
    writeFileSync(join(dist, 'index.html'), '');
    const t = (s: number) => new Date(Date.UTC(2026, 0, 1, 0, 0, s));
    for (const f of ['index.html', 'src/app/main.ts', 'src/server/main.ts'])
      utimesSync(join(dir, f), t(0), t(0));
    utimesSync(join(dist, 'index.html'), t(10), t(10));
    expect(buildReason(dir, dist)).toBeUndefined();
    utimesSync(join(dir, 'src/server/main.ts'), t(20), t(20)); // the server is not part of the app
    expect(buildReason(dir, dist)).toBeUndefined();
    utimesSync(join(dir, 'src/app/main.ts'), t(20), t(20));
    expect(buildReason(dir, dist)).toMatch(/sources changed/);
  });
});

describe('ensureBuilt without vite (a production install)', () => {
  it('serves the dist/ it has, stale or not, and names the way to a build when there is none', () => {
    const { dir, cleanup } = tempDir('emoface-prod-');
    cleanups.push(cleanup);
    const dist = join(dir, 'dist');
    mkdirSync(join(dir, 'src/app'), { recursive: true });
    writeFileSync(join(dir, 'index.html'), '');
    const log: string[] = [];
    expect(() => ensureBuilt(dir, dist, (l) => log.push(l))).toThrow(
      /holds no built app and vite is not installed here .*npm run release/,
    );
    mkdirSync(dist);
    writeFileSync(join(dist, 'index.html'), '');
    const t = (s: number) => new Date(Date.UTC(2026, 0, 1, 0, 0, s));
    utimesSync(join(dist, 'index.html'), t(0), t(0));
    writeFileSync(join(dir, 'src/app/main.ts'), ''); // newer than the build: a development install would rebuild
    expect(buildReason(dir, dist)).toMatch(/sources changed/);
    expect(() => ensureBuilt(dir, dist, (l) => log.push(l))).not.toThrow();
    expect(log).toEqual([]); // no build attempted
  });
});
