#!/usr/bin/env bash
# RK4's own step among the slips named from their steps (issue 40.7): one step cannot tell RK4's
# step (below their floor every finer step fits one step as well), so it is fitted over the whole
# run on top of the slips their steps name, and the set is still named from their steps
# (diagnosis_from "steps", docs/validate.md), with the step their code took.
#   validate_rk4_step_test.sh MARSATT SOLUTIONS_DIR    exit 77 (skipped) without the solutions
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
d='sorted((x["variant"], x["parameter"]) for x in j["diagnosis"])'
check() {  # NAME 'expected diagnosis' WHAT
  "$bin" validate "$dir/$1.csv" --json > "$tmp/$1.json" || { fail "validate $1"; return; }
  json "$tmp/$1.json" "j['explained'] and j['diagnosis_from'] == 'steps' and $d == $2" | grep -q True ||
    fail "$1: $3: $(json "$tmp/$1.json" 'j["diagnosis_from"], j["diagnosis"], j["residual_rad"]')"
}
# (the independent solutions of tests/independent/make_solutions.sh: RK4 at 0.5 s; the torque
# held 0.2 s over RK4 at 0.1 s)
check rk4-step "[('rk4-step', 0.5)]" "RK4 at 0.5 s, named from their steps"
check control-period-and-step "[('control-period', 0.2), ('rk4-step', 0.1)]" "a 0.2 s control period over RK4 at 0.1 s"
if [ "$fails" -ne 0 ]; then echo "$fails failure(s)"; exit 1; fi
echo "rk4 step: all checks passed"
