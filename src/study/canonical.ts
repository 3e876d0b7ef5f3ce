/**
 * JSON with object keys sorted at every level: equal values give equal strings, whatever the key order.
 * The server's replay checks (src/server/store.ts) and the browser's upload queue
 * (src/study/upload-outbox.ts) both compare bodies with it. Pure: no Node APIs, so the study bundle can
 * import it.
 */
export function canonicalJson(value: unknown): string {
  return JSON.stringify(value, (_key, v: unknown) => {
    if (v === null || typeof v !== 'object' || Array.isArray(v)) return v;
    const sorted: Record<string, unknown> = {};
    for (const k of Object.keys(v).sort()) sorted[k] = (v as Record<string, unknown>)[k];
    return sorted;
  });
}
