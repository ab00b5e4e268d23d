// The page's mutation check: each mutation of web/tests/mutants.list applied to a copy of the built
// site, the browser tests run on it, and each must fail. A mutation with its killer on record
// (`test:` in the list) runs that browser test alone (5 s, against 17 s for the whole file), and
// the whole file where that one no longer fails; each recorded killer first passes alone on the
// site as built, so that a test that cannot run alone kills nothing. Exit code: the number of survivors (100 when a
// mutation no longer applies or a killer fails unmutated).
//   node web/tests/mutants.mjs SITE             the check
//   node web/tests/mutants.mjs SITE --record    each mutation against the whole file, and the first
//                                               test that fails on it (what `test:` records)
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const site = path.resolve(process.argv[2]);
const record = process.argv.includes('--record');
const mutants = fs.readFileSync(path.join(here, 'mutants.list'), 'utf8').split('\n---\n').map((block) => {
  const lines = block.split('\n').filter((l) => !l.startsWith('#'));
  const m = { old: [], new: [] };
  let part = null;
  for (const l of lines) {
    if (l.startsWith('file: ')) m.file = l.slice(6).trim();
    else if (l.startsWith('test: ')) m.test = l.slice(6).trim();
    else if (l.startsWith('why: ')) m.why = l.slice(5).trim();
    else if (l === 'old:' || l === 'new:') part = l.slice(0, 3);
    else if (part) m[part].push(l);
  }
  return { ...m, old: m.old.join('\n'), new: m.new.join('\n') };
}).filter((m) => m.file);

// The browser tests on a site; only: the one test of that name. Its TAP output's first failing test.
function browserTests(where, only) {
  const args = ['--test', '--test-reporter=tap'];
  // (a name pattern is a regular expression: the name's own characters escaped, anchored)
  if (only) args.push(`--test-name-pattern=^${only.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}$`);
  const r = spawnSync(process.execPath, [...args, path.join(here)], { env: { ...process.env, MARSATT_SITE: where,
    MARSATT_SHOTS: where }, encoding: 'utf8', maxBuffer: 64 << 20 });
  const failed = (r.stdout.match(/^not ok \d+ - (.*)$/m) || [])[1];
  const ran = (r.stdout.match(/^(?:not )?ok \d+ - .*$/mg) || []).filter((l) => !l.endsWith('# SKIP test name does not match pattern')).length;
  // (the first failure's TAP block, to say why)
  const why = (r.stdout.match(/^not ok \d+ - .*\n(?:  .*\n){0,24}/m) || [''])[0];
  return { failed: r.status !== 0, first: failed, ran, why };
}

// every killer on record passes alone on the site as built. A failure is shown, and the test run
// once more: one that fails twice cannot run alone; one that passes the second time failed once
// on a loaded machine (a CI run saw it, where six runs alone after it passed), and is said so.
if (!record) {
  for (const name of new Set(mutants.map((m) => m.test).filter(Boolean))) {
    let r = browserTests(site, name);
    if (r.failed && r.ran > 0) {
      console.error(`web mutants: the test '${name}' failed alone on the site as built; once more:\n${r.why}`);
      r = browserTests(site, name);
      if (!r.failed) console.error(`web mutants: the test '${name}' passed alone the second time`);
    }
    if (r.failed || r.ran === 0) {
      console.error(`web mutants: the test '${name}' ${r.ran === 0 ? 'is not in the browser tests' : 'fails alone on the site as built'}`);
      process.exit(100);
    }
  }
}

let survivors = 0;
for (const [i, m] of mutants.entries()) {
  const copy = fs.mkdtempSync(path.join(os.tmpdir(), 'marsatt-site-'));
  fs.cpSync(site, copy, { recursive: true });
  const file = path.join(copy, m.file);
  const text = fs.readFileSync(file, 'utf8');
  if (text.split(m.old).length !== 2) {
    console.error(`web mutants: ${i + 1}. ${m.file}: its old text does not occur exactly once`);
    process.exit(100);
  }
  fs.writeFileSync(file, text.replace(m.old, m.new));
  let r = m.test && !record ? browserTests(copy, m.test) : { failed: false };
  let by = m.test;
  if (!r.failed) {
    if (m.test && !record) console.log(`         ${i + 1}. its test on record ('${m.test}') no longer fails: the whole file`);
    r = browserTests(copy);
    by = r.first;
  }
  fs.rmSync(copy, { recursive: true, force: true });
  survivors += r.failed ? 0 : 1;
  console.log(`${r.failed ? 'killed  ' : 'SURVIVED'} ${i + 1}. ${m.file}: ${m.why}${r.failed && by ? `\n           by: ${by}` : ''}`);
}
console.log(`web mutants: ${mutants.length - survivors} of ${mutants.length} killed`);
process.exit(survivors);
