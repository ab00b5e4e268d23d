#!/usr/bin/env bash
# `marsatt validate` on independent RK4 solutions of the course's problem (made once per suite run
# by tests/independent/make_solutions.sh): the correct one is RK4 at dt, each known slip is
# diagnosed as that slip, and samples between the control updates are read.
#   validate_independent_test.sh MARSATT SOLUTIONS_DIR     exit 77 (skipped) without the solutions
set -uo pipefail
bin=$1
dir=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/lib.sh
source "$(dirname "$0")/lib.sh"
if [ ! -s "$dir/correct.csv" ]; then
  echo "SKIP: no independent solutions in $dir (they need NumPy: see the independent_solutions test)"
  exit 77
fi
for name in correct mu-rates stagewise-control gmo-backward-fd gmo-forward-fd gmo-central-fd gmo-dr-reversed no-mrp-switch rk4-step; do
  [ -s "$dir/$name.csv" ] || { fail "independent $name: no solution"; continue; }
  "$bin" validate "$dir/$name.csv" --json > "$tmp/$name.json" || { fail "validate independent $name"; continue; }
  want="modelling $name"
  [ "$name" = correct ] && want="consistent None"
  got=$(json "$tmp/$name.json" 'j["verdict"], j["best_variant"]')
  [ "$got" = "$want" ] || fail "independent $name diagnosed as '$got'"
done

# samples between the control updates: their RK4 at dt = 0.25 s, written after every step
"$bin" validate "$dir/quarter.csv" --dt 0.25 --json > "$tmp/i-quarter.json" || fail "validate off-grid samples"
[ "$(json "$tmp/i-quarter.json" 'j["verdict"]') $(($(wc -l < "$dir/quarter.csv") - 1))" = "consistent 4001" ] ||
  fail "samples every 0.25 s: $(json "$tmp/i-quarter.json" 'j["verdict"], j["rk4_difference_rad"]')"

if [ "$fails" -ne 0 ]; then echo "$fails independent validate check(s) failed"; exit 1; fi
echo "all independent validate checks passed"
