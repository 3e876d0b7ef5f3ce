/**
 * The deployment examples of docs/server.md (deploy/emoface.service, deploy/Caddyfile,
 * deploy/nginx.conf) against the server they front: shown verbatim in the docs, the unit accepted by
 * systemd-analyze, its variables the ones config.ts reads, and the proxies' body limit and keep-alive
 * in step with the server's own.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { LIMITS } from '../../src/server/api.js';
import { loadConfig } from '../../src/server/config.js';
import { SERVER_NODE_FLAGS } from '../../src/server/node-flags.js';
import { ROOT, startTest } from './helpers.js';

const read = (f: string) => readFileSync(join(ROOT, f), 'utf8');
const unit = read('deploy/emoface.service');
const caddy = read('deploy/Caddyfile');
const nginx = read('deploy/nginx.conf');
const tmp = mkdtempSync(join(tmpdir(), 'emoface-deploy-'));
afterAll(() => rmSync(tmp, { recursive: true, force: true }));

/** The values of `key=` lines of the unit, in order. */
const directives = (key: string) =>
  [...unit.matchAll(new RegExp(`^${key}=(.*)$`, 'gm'))].map((m) => m[1]!.trim());

const has = (cmd: string, arg: string) => spawnSync(cmd, [arg]).status === 0;
const HAVE_SYSTEMD_ANALYZE = has('systemd-analyze', '--version');
/** The proxies are not part of the project's install (Debian's nginx-light and caddy, where a person installed them). */
const HAVE_NGINX = has('nginx', '-v');
const HAVE_CADDY = has('caddy', 'version');

/** Seconds of an nginx/Caddy duration like `60s`, `2m`. */
function seconds(text: string): number {
  const m = /^(\d+)(s|m)$/.exec(text);
  if (!m) throw new Error(`not a duration: ${text}`);
  return Number(m[1]) * (m[2] === 'm' ? 60 : 1);
}

describe('the deployment examples', () => {
  it('are shown in docs/server.md exactly as in deploy/', () => {
    const doc = read('docs/server.md');
    for (const [lang, text] of [
      ['ini', unit],
      ['caddy', caddy],
      ['nginx', nginx],
    ])
      expect(doc, lang).toContain('```' + lang + '\n' + text + '```\n');
  });

  it.skipIf(!HAVE_SYSTEMD_ANALYZE)('the unit passes systemd-analyze verify without a warning', () => {
    // ExecStart must name an executable that exists: this machine's node where it is not /usr/bin/node.
    const path = join(tmp, 'emoface.service');
    writeFileSync(path, existsSync('/usr/bin/node') ? unit : unit.replace('/usr/bin/node', process.execPath));
    const r = spawnSync('systemd-analyze', ['verify', path], { encoding: 'utf8' });
    expect(r.status, r.stderr).toBe(0);
    expect(r.stderr.trim()).toBe('');
    const security = execFileSync('systemd-analyze', ['security', '--offline=yes', path], {
      encoding: 'utf8',
    });
    const exposure = Number(/Overall exposure level for \S+: ([\d.]+)/.exec(security)?.[1]);
    expect(exposure).toBeLessThanOrEqual(2); // docs/server.md: 1.3 "OK"; a dropped hardening line shows here
  });

  it.skipIf(!HAVE_NGINX)('nginx -t accepts the nginx example (with a self-signed certificate)', () => {
    execFileSync(
      'openssl',
      [
        'req',
        '-x509',
        '-newkey',
        'rsa:2048',
        '-nodes',
        '-days',
        '1',
        '-subj',
        '/CN=study.example.org',
        '-keyout',
        join(tmp, 'key.pem'),
        '-out',
        join(tmp, 'cert.pem'),
      ],
      { stdio: 'ignore' },
    );
    const site = nginx
      .replace(/\/etc\/letsencrypt\/live\/[^/]+\/fullchain\.pem/, join(tmp, 'cert.pem'))
      .replace(/\/etc\/letsencrypt\/live\/[^/]+\/privkey\.pem/, join(tmp, 'key.pem'));
    writeFileSync(join(tmp, 'emoface.conf'), site);
    writeFileSync(
      join(tmp, 'nginx.conf'),
      `pid ${tmp}/nginx.pid;\nerror_log ${tmp}/error.log;\nevents {}\nhttp {\n  access_log off;\n  include ${tmp}/emoface.conf;\n}\n`,
    );
    const r = spawnSync('nginx', ['-t', '-c', join(tmp, 'nginx.conf'), '-p', tmp], { encoding: 'utf8' });
    expect(r.status, r.stderr).toBe(0);
    expect(r.stderr).toMatch(/test is successful/);
  });

  it.skipIf(!HAVE_CADDY)('caddy validate accepts the Caddyfile', () => {
    const r = spawnSync(
      'caddy',
      ['validate', '--config', join(ROOT, 'deploy/Caddyfile'), '--adapter', 'caddyfile'],
      {
        encoding: 'utf8',
        env: { ...process.env, XDG_DATA_HOME: tmp, XDG_CONFIG_HOME: tmp },
      },
    );
    expect(r.status, r.stderr).toBe(0);
    expect(r.stdout + r.stderr).toMatch(/Valid configuration/);
  });

  it('the unit sets what config.ts reads: loopback, the port, the state directory, the proxy', () => {
    const env = Object.fromEntries(directives('Environment').map((e) => e.split(/=(.*)/s).slice(0, 2)));
    const config = loadConfig(env, '/opt/emoface');
    expect(config).toMatchObject({ host: '127.0.0.1', port: 8080, trustProxy: true });
    expect(config.dataDir).toBe(`/var/lib/${directives('StateDirectory')[0]}`);
    expect(directives('WorkingDirectory')).toEqual(['/opt/emoface']);
    expect(directives('ExecStart')).toEqual([
      `/usr/bin/node ${SERVER_NODE_FLAGS.join(' ')} dist-server/server/main.js`,
    ]);
    expect(read('scripts/start.js')).toContain("'dist-server/server/main.js'"); // what npm start runs in a release
    // Every variable the unit or its comments name is one the server reads.
    const source = read('src/server/config.ts');
    const names = new Set(unit.match(/\b(EMOFACE_[A-Z_]+|HOST|PORT)\b/g));
    expect(names.size).toBeGreaterThanOrEqual(7);
    for (const name of names) expect(source, name).toMatch(new RegExp(`env\\.${name}\\b|'${name}'`));
  });

  it('the proxies let bodies the server takes through and drop idle connections before it does', async () => {
    const server = await startTest();
    try {
      const keepAlive = server.server.keepAliveTimeout / 1000;
      expect(keepAlive).toBe(75); // as docs/server.md says
      const largest = Math.max(...Object.values(LIMITS));
      const nginxUpstream = /upstream emoface \{([^}]*)\}/.exec(nginx)![1]!;
      expect(seconds(/keepalive_timeout (\S+);/.exec(nginxUpstream)![1]!)).toBeLessThan(keepAlive);
      expect(Number(/client_max_body_size (\d+)m;/.exec(nginx)![1]) * 2 ** 20).toBeGreaterThanOrEqual(
        largest,
      );
      expect(nginx).toMatch(/proxy_set_header X-Forwarded-For \$remote_addr;/);
      expect(nginx).toMatch(/proxy_set_header Connection "";/); // keep-alive to the upstream at all
      expect(seconds(/^\s*keepalive (\S+)$/m.exec(caddy)![1]!)).toBeLessThan(keepAlive);
      expect(Number(/max_size (\d+)MB/.exec(caddy)![1]) * 1e6).toBeGreaterThanOrEqual(largest);
    } finally {
      await server.cleanup();
    }
  });
});
