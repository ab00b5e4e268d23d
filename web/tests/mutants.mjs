// The page's mutation check: each mutation of web/tests/mutants.list applied to a copy of the built
// site, the browser tests run on it, and each must fail. Exit code: the number of survivors (100
// when a mutation no longer applies).
//   node web/tests/mutants.mjs SITE
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const site = path.resolve(process.argv[2]);
const mutants = fs.readFileSync(path.join(here, 'mutants.list'), 'utf8').split('\n---\n').map((block) => {
  const lines = block.split('\n').filter((l) => !l.startsWith('#'));
  const m = { old: [], new: [] };
  let part = null;
  for (const l of lines) {
    if (l.startsWith('file: ')) m.file = l.slice(6).trim();
    else if (l.startsWith('why: ')) m.why = l.slice(5).trim();
    else if (l === 'old:' || l === 'new:') part = l.slice(0, 3);
    else if (part) m[part].push(l);
  }
  return { ...m, old: m.old.join('\n'), new: m.new.join('\n') };
}).filter((m) => m.file);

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
  const r = spawnSync(process.execPath, ['--test', path.join(here)], { env: { ...process.env, MARSATT_SITE: copy,
    MARSATT_SHOTS: copy }, encoding: 'utf8' });
  fs.rmSync(copy, { recursive: true, force: true });
  const killed = r.status !== 0;
  survivors += killed ? 0 : 1;
  console.log(`${killed ? 'killed  ' : 'SURVIVED'} ${i + 1}. ${m.file}: ${m.why}`);
}
console.log(`web mutants: ${mutants.length - survivors} of ${mutants.length} killed`);
process.exit(survivors);
