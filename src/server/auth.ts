import { createHash, createHmac, randomBytes, timingSafeEqual } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

/** File names inside the data directory. */
export const SECRET_FILE = 'server-secret';
export const ADMIN_TOKEN_FILE = 'admin-token';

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
function readOrCreate(path: string): { value: string; created: boolean } {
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
  /** 'env' (EMOFACE_ADMIN_TOKEN), 'file' (read from the data directory) or 'generated' (written now). */
  readonly source: 'env' | 'file' | 'generated';
  /** Path of the token file when source is not 'env'. */
  readonly path: string | undefined;
}

/** The admin token: EMOFACE_ADMIN_TOKEN when set, else `<dataDir>/admin-token`, generated on first start. */
export function loadAdminToken(dataDir: string, fromEnv: string | undefined): AdminToken {
  if (fromEnv) return { token: fromEnv, source: 'env', path: undefined };
  mkdirSync(dataDir, { recursive: true, mode: 0o700 });
  const path = join(dataDir, ADMIN_TOKEN_FILE);
  const { value, created } = readOrCreate(path);
  return { token: value, source: created ? 'generated' : 'file', path };
}

/**
 * Session write tokens: HMAC-SHA256 of the session id under a server secret kept in the data
 * directory. A token is bound to exactly one session and needs no storage; losing the secret file
 * invalidates every outstanding token (stored data is unaffected).
 */
export class SessionTokens {
  readonly #secret: Buffer;

  constructor(secret: string) {
    this.#secret = Buffer.from(secret, 'utf8');
  }

  /** Loads `<dataDir>/server-secret`, creating it on first start. */
  static load(dataDir: string): SessionTokens {
    mkdirSync(dataDir, { recursive: true, mode: 0o700 });
    return new SessionTokens(readOrCreate(join(dataDir, SECRET_FILE)).value);
  }

  /** The write token of a session. */
  issue(sessionId: string): string {
    return createHmac('sha256', this.#secret).update(`session:${sessionId}`).digest('base64url');
  }

  /** Whether `token` is the write token of `sessionId` (constant time). */
  verify(sessionId: string, token: string): boolean {
    return safeEqual(this.issue(sessionId), token);
  }
}

/** The bearer token of an Authorization header, or undefined. */
export function bearer(header: string | undefined): string | undefined {
  if (!header) return undefined;
  const m = /^Bearer\s+(\S+)\s*$/i.exec(header);
  return m?.[1];
}
