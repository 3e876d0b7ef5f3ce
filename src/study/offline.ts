/**
 * Offline reloads of the study page: registers the service worker (public/sw.js, served at /sw.js)
 * and tells it every same-origin file the page has loaded — the app, the protocol, the heads — so
 * that a reload without network opens the study from the cache and resumes it. Browser-only; does
 * nothing where service workers are unavailable (http on another host than localhost, old browsers).
 */

/** Options of {@link enableOfflineReload}. */
export interface OfflineOptions {
  /** URL of the service worker script; default "/sw.js" (it controls the whole origin). */
  readonly scriptUrl?: string;
  /** How often the page reports newly loaded files to the worker, in ms; default 3000. */
  readonly reportEveryMs?: number;
}

/**
 * Registers the worker and keeps reporting the page's loaded files to it.
 * @returns a function that stops the reporting.
 */
export function enableOfflineReload(o: OfflineOptions = {}): () => void {
  if (!('serviceWorker' in navigator) || !window.isSecureContext) return () => undefined;
  const sent = new Set<string>();
  let timer: ReturnType<typeof setInterval> | undefined;
  const report = (worker: ServiceWorker | null | undefined) => {
    if (!worker) return;
    const urls = [location.href, ...performance.getEntriesByType('resource').map((e) => e.name)].filter(
      (u) =>
        !sent.has(u) && new URL(u).origin === location.origin && !new URL(u).pathname.startsWith('/api/'),
    );
    if (urls.length === 0) return;
    urls.forEach((u) => sent.add(u));
    worker.postMessage({ type: 'cache', urls });
  };
  navigator.serviceWorker
    .register(o.scriptUrl ?? '/sw.js')
    .then(async () => {
      const reg = await navigator.serviceWorker.ready;
      report(reg.active);
      timer = setInterval(() => report(reg.active), o.reportEveryMs ?? 3000);
    })
    .catch((err: unknown) => console.warn(`offline reloads are off: ${(err as Error).message}`));
  return () => clearInterval(timer);
}
