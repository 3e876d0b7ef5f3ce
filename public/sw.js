/**
 * emoface's service worker (registered by the study page, src/study/offline.ts): keeps the study app,
 * its protocol and the heads in a cache, so a reload while offline still opens the study and resumes
 * it; the answers wait in the browser's upload queue until the network is back. Network first (a
 * fresh app whenever the server answers), the cache when it does not. The results API (/api/) is
 * never cached: the upload queue handles it.
 */
const CACHE = 'emoface-study-v1';

self.addEventListener('install', () => self.skipWaiting());
self.addEventListener('activate', (event) => event.waitUntil(self.clients.claim()));

/** Only same-origin GETs outside /api/ are kept. */
function cacheable(request) {
  if (request.method !== 'GET') return false;
  const url = new URL(request.url);
  return url.origin === self.location.origin && !url.pathname.startsWith('/api/');
}

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (!cacheable(request)) return;
  event.respondWith(
    (async () => {
      const cache = await caches.open(CACHE);
      try {
        const response = await fetch(request);
        if (response.ok && response.type === 'basic')
          await cache.put(request, response.clone()).catch(() => undefined);
        return response;
      } catch (err) {
        const hit =
          (await cache.match(request)) ??
          (request.mode === 'navigate' ? await cache.match(request, { ignoreSearch: true }) : undefined);
        if (hit) return hit;
        throw err;
      }
    })(),
  );
});

/** The page sends the URLs it loaded before this worker controlled it: { type: 'cache', urls }. */
self.addEventListener('message', (event) => {
  const data = event.data;
  if (!data || data.type !== 'cache' || !Array.isArray(data.urls)) return;
  event.waitUntil(
    (async () => {
      const cache = await caches.open(CACHE);
      for (const u of data.urls) {
        if (typeof u !== 'string') continue;
        const request = new Request(u);
        if (!cacheable(request) || (await cache.match(request))) continue;
        try {
          const response = await fetch(request);
          if (response.ok) await cache.put(request, response);
        } catch {
          /* offline: it is cached when next fetched */
        }
      }
    })(),
  );
});
