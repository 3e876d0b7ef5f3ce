import type { ResultsDocument } from './session.js';

/** The part of the Web Storage API the study needs (localStorage, or a fake in tests). */
export interface KeyValueStorage {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem(key: string): void;
}

/** Storage key of a participant's session in a protocol. */
export function sessionKey(protocolId: string, participantId: string): string {
  return `emoface:study:${protocolId}:${participantId}`;
}

/**
 * Saves the results document synchronously. Called the moment a trial is rated, so a reload or a
 * closed tab resumes at the next trial. Throws when the storage refuses (e.g. quota), so the runner
 * can tell the participant instead of losing data silently.
 */
export function saveSession(storage: KeyValueStorage, doc: ResultsDocument): void {
  storage.setItem(sessionKey(doc.protocol.id, doc.participant.id), JSON.stringify(doc));
}

/** The saved session of a participant, or null. A corrupt entry throws (it is not discarded). */
export function loadSession(
  storage: KeyValueStorage,
  protocolId: string,
  participantId: string,
): ResultsDocument | null {
  const raw = storage.getItem(sessionKey(protocolId, participantId));
  if (raw === null) return null;
  try {
    return JSON.parse(raw) as ResultsDocument;
  } catch (err) {
    throw new Error(
      `saved session ${sessionKey(protocolId, participantId)} is not valid JSON: ${(err as Error).message}`,
    );
  }
}

/** An in-memory {@link KeyValueStorage}, for tests and simulations. */
export function memoryStorage(): KeyValueStorage & { readonly map: Map<string, string> } {
  const map = new Map<string, string>();
  return {
    map,
    getItem: (k) => map.get(k) ?? null,
    setItem: (k, v) => void map.set(k, v),
    removeItem: (k) => void map.delete(k),
  };
}
