import { runStudy, type ResultsSink } from './app.js';
import { createResultsSink } from './upload.js';
import './study.css';
import './trial.css';

/**
 * Uses the results server when the page was served by one (`GET /api/health` answers), unless the URL
 * says `upload=0`. Pilot mode (`pilot=1`) never uploads (runStudy drops the sink).
 */
async function findSink(): Promise<ResultsSink | null> {
  if (new URLSearchParams(location.search).get('upload') === '0') return null;
  try {
    const ctrl = new AbortController();
    const timer = setTimeout(() => ctrl.abort(), 5000);
    const res = await fetch('/api/health', { signal: ctrl.signal, cache: 'no-store' });
    clearTimeout(timer);
    // A static host may answer any path with index.html: only the server's JSON counts.
    if (
      !res.ok ||
      !(res.headers.get('content-type') ?? '').includes('json') ||
      (await res.json()).ok !== true
    )
      return null;
    return createResultsSink({ baseUrl: '', storage: window.localStorage });
  } catch {
    return null;
  }
}

const root = document.getElementById('app')!;
findSink()
  .then((sink) => runStudy(root, { sink }))
  .catch((err: unknown) => {
    console.error(err);
    const p = document.createElement('p');
    p.setAttribute('role', 'alert');
    p.textContent = `Something went wrong: ${err instanceof Error ? err.message : String(err)}. Your answers so far are saved in this browser; reload the page to continue.`;
    root.replaceChildren(p);
  });
