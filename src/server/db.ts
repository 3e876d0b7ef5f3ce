import Database from 'better-sqlite3';
import { closeSync, existsSync, mkdirSync, openSync, readSync, statSync } from 'node:fs';
import { join } from 'node:path';

/** File name of the database inside the data directory. */
export const DB_FILE = 'emoface.sqlite';

/** The schema version of this server; the PostgreSQL store (store-pg.ts) numbers its migrations the same. */
export const SCHEMA_VERSION = 2;

const MIGRATION_1 = `
CREATE TABLE sessions (
  id            TEXT PRIMARY KEY,
  idem_key_hash TEXT UNIQUE,          -- sha256 of the client's Idempotency-Key, when it sent one
  create_body   TEXT NOT NULL,        -- canonical JSON of the create request (replay check)
  doc           TEXT NOT NULL,        -- the results document without trials, as JSON
  protocol_id   TEXT NOT NULL,
  participant_id TEXT NOT NULL,
  planned_trials INTEGER NOT NULL,    -- practice + planned real trials: valid indices are 0 … planned-1
  created_at    TEXT NOT NULL,        -- server time, ISO
  completed_at  TEXT                  -- the client's completedAt, set once
) STRICT;
CREATE TABLE trials (
  session_id  TEXT NOT NULL REFERENCES sessions(id),
  idx         INTEGER NOT NULL,
  body        TEXT NOT NULL,          -- canonical JSON of the trial
  received_at TEXT NOT NULL,          -- server time, ISO
  PRIMARY KEY (session_id, idx)
) STRICT, WITHOUT ROWID;
`;

/** Keyset pagination of the admin list and the exports: sessions in (created_at, id) order. */
const MIGRATION_2 = `CREATE INDEX sessions_by_time ON sessions (created_at, id);`;

/** `PRAGMA application_id` of an emoface database ("EMOF"), set when it is created. */
export const APPLICATION_ID = 0x454d4f46;

const SQLITE_HEADER = 'SQLite format 3\0';
const OUR_TABLES = ['sessions', 'trials'];

function refuse(file: string, why: string): never {
  throw new Error(
    `${file} ${why}. The server did not change it; move it away or point EMOFACE_DATA at another directory.`,
  );
}

/** Refuses a file that is not an SQLite database, before SQLite touches it. */
function checkHeader(file: string): void {
  if (!existsSync(file) || statSync(file).size === 0) return;
  const fd = openSync(file, 'r');
  const buf = Buffer.alloc(16);
  try {
    readSync(fd, buf, 0, 16, 0);
  } finally {
    closeSync(fd);
  }
  if (buf.toString('latin1') !== SQLITE_HEADER)
    refuse(file, 'is not an SQLite database (its first bytes are not "SQLite format 3")');
}

/**
 * Opens (creating if needed) the database in `dataDir`: WAL journal with synchronous=FULL, so a
 * transaction that has returned is on disk before the server acknowledges it, and survives a crash
 * of the server process or of the machine. A file that is not SQLite, an SQLite database of another
 * application (tables but no emoface schema, or another application id), a newer schema, or a
 * corrupt file is refused with an error naming the file, before anything is written to it.
 */
export function openDatabase(dataDir: string): Database.Database {
  mkdirSync(dataDir, { recursive: true, mode: 0o700 });
  const file = join(dataDir, DB_FILE);
  checkHeader(file);
  let db: Database.Database;
  try {
    db = new Database(file);
  } catch (err) {
    const e = err as NodeJS.ErrnoException;
    if (e.code === 'ERR_DLOPEN_FAILED' || /bindings|better_sqlite3\.node/.test(e.message))
      throw new Error(
        `better-sqlite3's native module is missing or was built for another Node (${e.message.split('\n')[0]}). ` +
          'Run `npm rebuild better-sqlite3`; its install script must be allowed (package.json "allowScripts").',
      );
    throw err;
  }
  try {
    let version: number;
    let appId: number;
    let tables: string[];
    try {
      version = db.pragma('user_version', { simple: true }) as number;
      appId = db.pragma('application_id', { simple: true }) as number;
      tables = (
        db
          .prepare("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'")
          .all() as {
          name: string;
        }[]
      ).map((r) => r.name);
    } catch (err) {
      refuse(file, `cannot be read as a database (${(err as Error).message})`);
    }
    if (appId !== 0 && appId !== APPLICATION_ID)
      refuse(
        file,
        `belongs to another application (application_id ${appId}, not emoface's ${APPLICATION_ID})`,
      );
    if (version === 0 && tables.length > 0)
      refuse(file, `holds tables (${tables.slice(0, 5).join(', ')}) but no emoface schema version`);
    if (version > 0 && !OUR_TABLES.every((t) => tables.includes(t)))
      refuse(
        file,
        `has schema version ${version} but not emoface's tables (found: ${tables.join(', ') || 'none'})`,
      );
    if (version > SCHEMA_VERSION)
      throw new Error(`${file} has schema version ${version}; this server knows up to ${SCHEMA_VERSION}`);
    db.pragma('journal_mode = WAL');
    db.pragma('synchronous = FULL');
    db.pragma('foreign_keys = ON');
    db.pragma('busy_timeout = 5000');
    if (version < SCHEMA_VERSION) {
      db.transaction(() => {
        if (version < 1) db.exec(MIGRATION_1);
        if (version < 2) db.exec(MIGRATION_2);
        db.pragma(`application_id = ${APPLICATION_ID}`);
        db.pragma(`user_version = ${SCHEMA_VERSION}`);
      })();
    }
    const mode = db.pragma('journal_mode', { simple: true });
    if (mode !== 'wal') throw new Error(`could not switch ${DB_FILE} to WAL mode (got ${String(mode)})`);
    return db;
  } catch (err) {
    db.close();
    throw err;
  }
}
