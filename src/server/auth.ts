import { createHash, createHmac, randomBytes, timingSafeEqual } from 'node:crypto';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';

/**
 * Compares two secrets in time independent of where they differ (and of their lengths: both are
 * hashed to 32 bytes first, so the comparison never short-circuits on a length mismatch).
 */
export function safeEqual(a: string, b: string): boolean {
  const ha = createHash('sha256').update(a, 'utf8').digest();
  const hb = createHash('sha256').update(b, 'utf8').digest();
  return timingSafeEqual(ha, hb);
}

/** A new random token: 32 bytes, base64url (43 characters). */
export function randomToken(): string {
  return randomBytes(32).toString('base64url');
}

/** Reads a secret file, or creates it (mode 0600) with a new random token. `created` tells which. */
export function readOrCreateSecret(path: string): { value: string; created: boolean } {
  if (existsSync(path)) {
    const value = readFileSync(path, 'utf8').trim();
    if (value.length < 16) throw new Error(`${path} holds no usable secret (fewer than 16 characters)`);
    return { value, created: false };
  }
  const value = randomToken();
  writeFileSync(path, value + '\n', { mode: 0o600, flag: 'wx' });
  return { value, created: true };
}

/** The admin token and where it came from, for the start-up banner. */
export interface AdminToken {
  readonly token: string;
  /** 'env' (EMOFACE_ADMIN_TOKEN), 'file' (read from the store) or 'generated' (written now). */
  readonly source: 'env' | 'file' | 'generated';
  /** Where the token is kept when source is not 'env' (a file path, or the PostgreSQL table). */
  readonly path: string | undefined;
}

/** Where the server keeps its secrets: the store's database (files beside SQLite, a table in PostgreSQL). */
export interface SecretSource {
  secret(
    name: 'server-secret' | 'admin-token',
  ):
    | { value: string; created: boolean; where: string }
    | Promise<{ value: string; created: boolean; where: string }>;
}

/**
 * The admin token: EMOFACE_ADMIN_TOKEN when set, else the store's `admin-token` (`<dataDir>/admin-token`
 * on SQLite, a row of `emoface_meta` on PostgreSQL), generated on first start.
 */
export async function loadAdminToken(source: SecretSource, fromEnv: string | undefined): Promise<AdminToken> {
  if (fromEnv) return { token: fromEnv, source: 'env', path: undefined };
  const { value, created, where } = await source.secret('admin-token');
  return { token: value, source: created ? 'generated' : 'file', path: where };
}

/**
 * Session write tokens: HMAC-SHA256 of the session id under a server secret (EMOFACE_SECRET, or kept
 * by the store). A token is bound to exactly one session and needs no storage, so any process that
 * has the secret verifies it; losing the secret invalidates every outstanding token (stored data is
 * unaffected).
 */
export class SessionTokens {
  readonly #secret: Buffer;
  /** Recently verified sessions' tokens (bytes), oldest first: at most {@link TOKEN_CACHE}. */
  readonly #recent = new Map<string, Buffer>();

  constructor(secret: string) {
    this.#secret = Buffer.from(secret, 'utf8');
  }

  /**
   * The tokens under EMOFACE_SECRET when set (every process of a deployment the same), else under
   * the store's `server-secret` (`<dataDir>/server-secret` on SQLite; on PostgreSQL a row of
   * `emoface_meta`, created by the first process, so every process on the database verifies every
   * token).
   */
  static async load(source: SecretSource, fromEnv?: string): Promise<SessionTokens> {
    return new SessionTokens(fromEnv || (await source.secret('server-secret')).value);
  }

  /** The write token of a session. */
  issue(sessionId: string): string {
    return createHmac('sha256', this.#secret).update(`session:${sessionId}`).digest('base64url');
  }

  /**
   * Whether `token` is the write token of `sessionId`, in time independent of where they differ. Every
   * token has the same public length (43 characters), so one of another length is refused at once;
   * equal lengths are compared with `timingSafeEqual`. The HMAC of the {@link TOKEN_CACHE} sessions
   * verified last is kept, so a participant's trials cost one comparison each.
   */
  verify(sessionId: string, token: string): boolean {
    let expected = this.#recent.get(sessionId);
    if (expected) this.#recent.delete(sessionId);
    else {
      expected = Buffer.from(this.issue(sessionId), 'utf8');
      if (this.#recent.size >= TOKEN_CACHE) this.#recent.delete(this.#recent.keys().next().value!);
    }
    this.#recent.set(sessionId, expected);
    const given = Buffer.from(token, 'utf8');
    return given.length === expected.length && timingSafeEqual(expected, given);
  }
}

/** Sessions whose expected write token {@link SessionTokens.verify} keeps (≈ 100 B each). */
export const TOKEN_CACHE = 4096;

/** The bearer token of an Authorization header, or undefined. */
export function bearer(header: string | undefined): string | undefined {
  if (!header) return undefined;
  const m = /^Bearer\s+(\S+)\s*$/i.exec(header);
  return m?.[1];
}
