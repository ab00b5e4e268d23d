#!/usr/bin/env bash
# The command line's outputs never destroy an input or each other (review R4-05), and a replaced
# output keeps its permissions and its hard links (R4-13); sweep options that do not apply are
# refused (R4-11).
#   outputs_test.sh MARSATT
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/lib.sh
source "$(dirname "$0")/lib.sh"
cd "$tmp" || exit 1

printf '[simulation]\nfinal_time_s = 60.0\n' > short.toml
printf '[simulation]\nfinal_time_s = 60.0\n[sweep]\ncases = 3\n' > tiny.toml
"$bin" run short.toml --out mine.csv --quiet || fail "run short.toml"
sum() { md5sum "$1" | cut -d' ' -f1; }

# 1. an output on an input: one line naming the option and the input, exit 2, the input intact,
# however the path is spelt (as given, ./path, a symbolic link, a hard link)
ln -s mine.csv link.csv
ln mine.csv hard.csv
before=$(sum mine.csv)
for spelt in mine.csv ./mine.csv link.csv hard.csv "$tmp/mine.csv"; do
  expect_rc=2 expect_error "validate --out $spelt" "^marsatt: error: --out $spelt names the input file mine.csv (the theirs argument)" \
    validate mine.csv --out "$spelt"
  [ "$(sum mine.csv)" = "$before" ] || fail "validate --out $spelt changed their file"
done
expect_rc=2 expect_error "validate --plot on theirs" "^marsatt: error: --plot link.csv names the input file mine.csv" \
  validate mine.csv --plot link.csv
cp short.toml victim.toml
expect_rc=2 expect_error "validate --out on the scenario" "--out victim.toml names the input file victim.toml (the scenario argument)" \
  validate mine.csv victim.toml --out victim.toml
expect_rc=2 expect_error "run --out on the scenario" "--out victim.toml names the input file victim.toml (the scenario argument)" \
  run victim.toml --out victim.toml
expect_rc=2 expect_error "run --plot on the scenario" "--plot ./victim.toml names the input file victim.toml" \
  run victim.toml --plot ./victim.toml
expect_rc=2 expect_error "sensitivity --out on the scenario" "--out victim.toml names the input file victim.toml" \
  sensitivity victim.toml --out victim.toml
expect_rc=2 expect_error "compare --out on the scenario" "--out victim.toml names the input file victim.toml" \
  compare victim.toml --out victim.toml
cmp -s victim.toml short.toml || fail "a refused output changed the scenario"
cp tiny.toml spec.toml
expect_rc=2 expect_error "sweep --out on the spec" "--out spec.toml names the input file spec.toml (the spec argument)" \
  sweep spec.toml --out spec.toml
expect_rc=2 expect_error "sweep --case --scenario-out on the spec" "--scenario-out spec.toml names the input file spec.toml" \
  sweep spec.toml --case 1 --scenario-out spec.toml
cmp -s spec.toml tiny.toml || fail "a refused output changed the spec"

# 2. two outputs on one file: refused before the run, nothing written (the review's spliced file)
expect_rc=2 expect_error "--out and --scenario-out on one path" \
  "^marsatt: error: --out both.out and --scenario-out both.out are the same file: give each output its own path$" \
  sweep tiny.toml --case 1 --out both.out --scenario-out both.out --quiet
[ -e both.out ] && fail "the refused pair left both.out"
ln -s both.csv both-link.csv
expect_rc=2 expect_error "--out and --plot on one file through a link" "--out both.csv and --plot both-link.csv are the same file" \
  run --out both.csv --plot both-link.csv --quiet
[ -e both.csv ] && fail "the refused pair left both.csv"
# standard output and a character device are no clash
"$bin" run short.toml --out - --plot /dev/null --quiet > /dev/null || fail "--out - with --plot /dev/null refused"
"$bin" validate mine.csv --out /dev/null --plot /dev/null > /dev/null || fail "--out and --plot both /dev/null refused"
# every output its own temporary: two outputs beside each other both land whole
"$bin" sweep tiny.toml --case 1 --out case.csv --scenario-out case.toml --quiet || fail "sweep --case --out --scenario-out"
"$bin" run case.toml --out case-run.csv --quiet || fail "run of the case's scenario"
grep -v '^#' case.csv | cmp -s - case-run.csv || fail "--case --out beside --scenario-out: not run's samples"
ls ./*.tmp.* > /dev/null 2>&1 && fail "a temporary was left: $(ls ./*.tmp.*)"

# 3. a replaced output keeps its mode, and writes through its hard links (R4-13)
echo old > perm.csv
chmod 600 perm.csv
ln -f perm.csv perm-hard.csv
"$bin" run short.toml --out perm.csv --quiet || fail "run --out perm.csv"
[ "$(stat -c '%a %h' perm.csv)" = "600 2" ] || fail "replaced perm.csv: mode and links $(stat -c '%a %h' perm.csv), expected 600 2"
cmp -s perm.csv mine.csv || fail "perm.csv does not hold the run"
cmp -s perm-hard.csv mine.csv || fail "the hard link perm-hard.csv does not see the new contents"
echo old > shared.csv
chmod 640 shared.csv
"$bin" run short.toml --out shared.csv --quiet || fail "run --out shared.csv"
[ "$(stat -c '%a %h' shared.csv)" = "640 1" ] || fail "replaced shared.csv: $(stat -c '%a %h' shared.csv), expected 640 1"
# a new file gets 0666 less the umask, as any program's
(umask 027 && "$bin" run short.toml --out new.csv --quiet) || fail "run --out new.csv"
[ "$(stat -c '%a' new.csv)" = "640" ] || fail "new.csv under umask 027: mode $(stat -c '%a' new.csv), expected 640"
if command -v gnuplot > /dev/null; then
  echo old > plot.png
  chmod 604 plot.png
  "$bin" run short.toml --plot plot.png --quiet || fail "run --plot plot.png"
  [ "$(stat -c '%a' plot.png)" = "604" ] && [ "$(head -c 4 plot.png | tail -c 3)" = "PNG" ] ||
    fail "replaced plot.png: mode $(stat -c '%a' plot.png) or not a PNG"
fi

# 4. sweep options that do not apply are refused, one line naming the option (R4-11)
expect_rc=2 expect_error "--lincov --engine" "^marsatt: error: sweep: --engine does not apply with --lincov" sweep tiny.toml --lincov --engine scalar
expect_rc=2 expect_error "--lincov --lanes" "^marsatt: error: sweep: --lanes does not apply with --lincov" sweep tiny.toml --lincov --lanes 4
expect_rc=2 expect_error "--case --threads" "^marsatt: error: sweep: --threads does not apply with --case" sweep tiny.toml --case 0 --threads 3
expect_rc=2 expect_error "--case --threads 0" "^marsatt: error: sweep: --threads does not apply with --case" sweep tiny.toml --case 0 --threads 0
expect_rc=2 expect_error "--case --lanes" "^marsatt: error: sweep: --lanes does not apply with --case" sweep tiny.toml --case 0 --lanes 2
expect_rc=2 expect_error "--case --engine" "^marsatt: error: sweep: --engine does not apply with --case" sweep tiny.toml --case 0 --engine batch
"$bin" sweep tiny.toml --lincov --threads 1 > /dev/null || fail "--lincov --threads refused (it applies: the Monte Carlo's threads)"

[ "$fails" -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "outputs: all checks passed"
