// Keeps the site's own files so that the page works offline once loaded. The network first:
// a newer build is always taken when the site can be reached; the kept copy otherwise.
const CACHE = 'marsatt-site-v1';
const FILES = ['./', 'index.html', 'app.js', 'plots.js', 'worker.js', 'style.css', 'marsatt.js', 'marsatt.wasm',
  'vendor/uPlot.esm.js', 'vendor/uPlot.min.css'];
self.addEventListener('install', (e) => e.waitUntil(caches.open(CACHE).then((c) => c.addAll(FILES)).then(() => self.skipWaiting())));
self.addEventListener('activate', (e) => e.waitUntil(self.clients.claim()));
self.addEventListener('fetch', (e) => {
  if (e.request.method !== 'GET' || new URL(e.request.url).origin !== self.location.origin) return;
  e.respondWith(fetch(e.request).then((r) => {
    const copy = r.clone();
    caches.open(CACHE).then((c) => c.put(e.request, copy));
    return r;
  }).catch(() => caches.match(e.request)));
});
