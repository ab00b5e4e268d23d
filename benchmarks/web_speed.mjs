// The web page's validation time beside the native CLI's, on the same files in one run, rounds
// alternating: the CLI's whole process (`marsatt validate FILE --json`, its two threads) and the
// page's time from the drop to the result shown (one worker, one thread), in headless chromium;
// and the CLI held to one core (taskset -c 0), to compare the WebAssembly with native code.
// Also what the page loads (each file gzip -9), its time to be ready, and a fresh page's first
// result. Prints JSON.
//   node benchmarks/web_speed.mjs SITE CLI ROUNDS LABEL=FILE...
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { launch, openSite, serve, validateOnPage } from '../web/tests/harness.mjs';

const [site, cli, roundsArg, ...cases] = process.argv.slice(2);
const rounds = Number(roundsArg);
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

function siteBytes(dir) {
  let raw = 0, gz = 0;
  const walk = (d) => {
    for (const f of fs.readdirSync(d)) {
      const p = path.join(d, f);
      if (fs.statSync(p).isDirectory()) walk(p);
      // (not the licences, and not a browser test's screenshot left beside the page: it loads no image)
      else if (!f.endsWith('.LICENSE') && !f.endsWith('.png')) {
        const b = fs.readFileSync(p);
        raw += b.length;
        gz += zlib.gzipSync(b, { level: 9 }).length;
      }
    }
  };
  walk(dir);
  return { raw, gz };
}

const server = await serve(site);
const browser = await launch();
const loads = [], firsts = [];
const hardest = cases[cases.length - 1].slice(cases[cases.length - 1].lastIndexOf('=') + 1);
let page;
for (let r = 0; r < rounds; ++r) {
  // a fresh page each round: its time to be ready, then its first result, the last (hardest)
  // file dropped at once (it waits for the page's warm-up when that is still running)
  const t0 = performance.now();
  const opened = await openSite(browser, server.base);
  loads.push(performance.now() - t0);
  await validateOnPage(opened.page, hardest);
  firsts.push(Number(await opened.page.getAttribute('#timing', 'data-page-ms')));
  if (page) await page.close();
  page = opened.page;
}
const results = [];
for (const c of cases) {
  const cut = c.lastIndexOf('='), label = c.slice(0, cut), file = c.slice(cut + 1);  // labels hold '='
  const cliMs = [], oneCoreMs = [], pageMs = [], moduleMs = [];
  let verdict = '';
  for (let r = 0; r < rounds; ++r) {
    let t0 = performance.now();
    const out = execFileSync(cli, ['validate', file, '--json'], { encoding: 'utf8' });
    cliMs.push(performance.now() - t0);
    t0 = performance.now();  // the CLI held to one core (its two threads share it), as the page is
    execFileSync('taskset', ['-c', '0', cli, 'validate', file, '--json'], { encoding: 'utf8' });
    oneCoreMs.push(performance.now() - t0);
    await validateOnPage(page, file);
    pageMs.push(Number(await page.getAttribute('#timing', 'data-page-ms')));
    moduleMs.push(Number(await page.getAttribute('#timing', 'data-ms')));
    const j = JSON.parse(out);
    verdict = j.verdict + (j.best_variant ? ': ' + j.diagnosis.map((d) => d.variant).join(' + ') : '');
    const onPage = await page.getAttribute('#verdict', 'data-verdict');
    if (onPage !== j.verdict) throw new Error(`${label}: the page says ${onPage}, the CLI ${j.verdict}`);
  }
  results.push({ label, cli_s: median(cliMs) / 1e3, cli_one_core_s: median(oneCoreMs) / 1e3, page_s: median(pageMs) / 1e3, module_s: median(moduleMs) / 1e3, verdict });
}
await browser.close();
await server.close();
console.log(JSON.stringify({ rounds, chromium: browser.version(), load_s: median(loads) / 1e3, first_s: median(firsts) / 1e3, site: siteBytes(site), results }));
