/**
 * JSON with object keys sorted at every level: equal values give equal strings, whatever the key order.
 * The server's replay checks (src/server/store.ts) and the browser's upload queue
 * (src/study/upload-outbox.ts) both compare bodies with it. Every own key is kept, `__proto__` and
 * `constructor` included (JSON.parse makes them ordinary own keys); otherwise it writes what
 * JSON.stringify writes (toJSON honoured, undefined and functions dropped from objects and written
 * as null in arrays, non-finite numbers as null). Pure: no Node APIs, so the study bundle can import it.
 */
export function canonicalJson(value: unknown): string {
  return write(value, false) ?? 'null';
}

function write(value: unknown, inArray: boolean): string | undefined {
  let v = value;
  if (v !== null && typeof v === 'object' && typeof (v as { toJSON?: unknown }).toJSON === 'function')
    v = (v as { toJSON: () => unknown }).toJSON();
  if (v === undefined || typeof v === 'function' || typeof v === 'symbol')
    return inArray ? 'null' : undefined;
  if (v === null || typeof v !== 'object') return JSON.stringify(v);
  if (Array.isArray(v)) return `[${v.map((x) => write(x, true)).join(',')}]`;
  const parts: string[] = [];
  for (const k of Object.keys(v).sort()) {
    const text = write((v as Record<string, unknown>)[k], false);
    if (text !== undefined) parts.push(`${JSON.stringify(k)}:${text}`);
  }
  return `{${parts.join(',')}}`;
}
