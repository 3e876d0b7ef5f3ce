import { runStudy, type ResultsSink } from './app.js';
import { enableOfflineReload } from './offline.js';
import { createResultsSink } from './upload.js';
import './study.css';
import './trial.css';

/**
 * Whether the page's origin is the results server: "yes" when `GET /api/health` answers its JSON,
 * "no" when something else answers (a static host's 404 or index.html), "unknown" when nothing does
 * in time (offline, a timeout, 5xx, 429).
 */
async function probe(timeoutMs = 5000): Promise<'yes' | 'no' | 'unknown'> {
  const ctrl = new AbortController();
  const timer = setTimeout(() => ctrl.abort(), timeoutMs);
  try {
    const res = await fetch('/api/health', { signal: ctrl.signal, cache: 'no-store' });
    if (res.status === 408 || res.status === 429 || res.status >= 500) return 'unknown';
    if (!res.ok || !(res.headers.get('content-type') ?? '').includes('json')) return 'no';
    return ((await res.json()) as { ok?: unknown }).ok === true ? 'yes' : 'no';
  } catch {
    return 'unknown';
  } finally {
    clearTimeout(timer);
  }
}

/**
 * Uses the results server unless the URL says `upload=0` or the page's host answers that it is not
 * one (a static host). When the server does not answer in time the study still uses it: the upload
 * queue keeps every answer in the browser and retries until the server has them, and the thank-you
 * screen says truthfully where the answers are. Pilot mode (`pilot=1`) never uploads (runStudy drops
 * the sink).
 */
async function findSink(): Promise<ResultsSink | null> {
  if (new URLSearchParams(location.search).get('upload') === '0') return null;
  let answer = await probe();
  for (let i = 0; answer === 'unknown' && i < 2; i++) answer = await probe();
  return answer === 'no' ? null : createResultsSink({ baseUrl: '', storage: window.localStorage });
}

const root = document.getElementById('app')!;
enableOfflineReload();
findSink()
  .then((sink) => runStudy(root, { sink }))
  .catch((err: unknown) => {
    console.error(err);
    const p = document.createElement('p');
    p.setAttribute('role', 'alert');
    p.textContent = `Something went wrong: ${err instanceof Error ? err.message : String(err)}. Your answers so far are saved in this browser; reload the page to continue.`;
    root.replaceChildren(p);
  });
