import Database from 'better-sqlite3';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';

/** File name of the database inside the data directory. */
export const DB_FILE = 'emoface.sqlite';

const SCHEMA_VERSION = 1;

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

/**
 * Opens (creating if needed) the database in `dataDir`: WAL journal with synchronous=FULL, so a
 * transaction that has returned is on disk before the server acknowledges it, and survives a crash
 * of the server process or of the machine.
 */
export function openDatabase(dataDir: string): Database.Database {
  mkdirSync(dataDir, { recursive: true, mode: 0o700 });
  let db: Database.Database;
  try {
    db = new Database(join(dataDir, DB_FILE));
  } catch (err) {
    const e = err as NodeJS.ErrnoException;
    if (e.code === 'ERR_DLOPEN_FAILED' || /bindings|better_sqlite3\.node/.test(e.message))
      throw new Error(
        `better-sqlite3's native module is missing or was built for another Node (${e.message.split('\n')[0]}). ` +
          'Run `npm rebuild better-sqlite3`; its install script must be allowed (package.json "allowScripts").',
      );
    throw err;
  }
  db.pragma('journal_mode = WAL');
  db.pragma('synchronous = FULL');
  db.pragma('foreign_keys = ON');
  db.pragma('busy_timeout = 5000');
  const version = db.pragma('user_version', { simple: true }) as number;
  if (version > SCHEMA_VERSION)
    throw new Error(
      `${join(dataDir, DB_FILE)} has schema version ${version}; this server knows up to ${SCHEMA_VERSION}`,
    );
  if (version < 1) {
    db.transaction(() => {
      db.exec(MIGRATION_1);
      db.pragma(`user_version = ${SCHEMA_VERSION}`);
    })();
  }
  const mode = db.pragma('journal_mode', { simple: true });
  if (mode !== 'wal') throw new Error(`could not switch ${DB_FILE} to WAL mode (got ${String(mode)})`);
  return db;
}
