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

/** Sessions whose verified tokens {@link SessionTokens} keeps (about 100 bytes each: a study's active sessions). */
const VERIFIED_CACHE = 4096;

/**
 * Session write tokens: HMAC-SHA256 of the session id under a server secret (EMOFACE_SECRET, or kept
 * by the store). A token is bound to exactly one session and needs no storage, so any process that
 * has the secret verifies it; losing the secret invalidates every outstanding token (stored data is
 * unaffected).
 */
export class SessionTokens {
  readonly #secret: Buffer;
  /**
   * The tokens of sessions verified lately (UTF-8 bytes), so that a participant's next requests are
   * checked without computing the HMAC again; only tokens that verified are kept, up to
   * {@link VERIFIED_CACHE} sessions (the oldest dropped first).
   */
  readonly #verified = new Map<string, Buffer>();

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
   * Whether `token` is the write token of `sessionId`, compared in constant time: byte for byte
   * against the issued token, after a length check (every token is 43 characters, so its length
   * tells nothing).
   */
  verify(sessionId: string, token: string): boolean {
    const got = Buffer.from(token, 'utf8');
    const known = this.#verified.get(sessionId);
    const expected = known ?? Buffer.from(this.issue(sessionId), 'utf8');
    const ok = got.length === expected.length && timingSafeEqual(got, expected);
    if (ok && known === undefined) {
      if (this.#verified.size >= VERIFIED_CACHE) this.#verified.delete(this.#verified.keys().next().value!);
      this.#verified.set(sessionId, expected);
    }
    return ok;
  }
}

/** The bearer token of an Authorization header, or undefined. */
export function bearer(header: string | undefined): string | undefined {
  if (!header) return undefined;
  const m = /^Bearer\s+(\S+)\s*$/i.exec(header);
  return m?.[1];
}
