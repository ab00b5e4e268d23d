#!/usr/bin/env bash
# The independent solutions validate is tested against, made once per suite run (a CTest fixture):
# tests/independent/capstone_rk4.py, written from the spec and not from marsatt, correct and with
# each known slip of the course's problem, through the GMO interval (4100 s); and one at
# dt = 0.25 s written after every step (samples between the control updates).
#   make_solutions.sh OUT_DIR PYTHON      exit 77 (CTest: skipped) when PYTHON has no NumPy
set -euo pipefail
out=$1
python=$2
indep=$(dirname "$0")/capstone_rk4.py
if ! "$python" -c "import numpy" 2> /dev/null; then
  echo "SKIP: the independent solutions need NumPy, and $python has none (apt-get install python3-numpy," \
       "or configure with -DPython3_EXECUTABLE=an interpreter that has it)"
  exit 77
fi
mkdir -p "$out"
rm -f "$out"/*.csv
tmp=$(mktemp -d "$out/.making.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
pids=()
while read -r name args; do
  # shellcheck disable=SC2086
  "$python" "$indep" "$tmp/$name.csv" $args & pids+=($!)
done <<'LIST'
correct --final 4100
mu-rates --final 4100 --mu-rates
stagewise-control --final 4100 --stagewise
gmo-backward-fd --final 4100 --gmo-fd backward --h 0.1
gmo-forward-fd --final 4100 --gmo-fd forward --h 0.01
gmo-central-fd --final 4100 --gmo-fd central --h 0.1
gmo-dr-reversed --final 4100 --dr-reversed
no-mrp-switch --final 4100 --no-switch
rk4-step --final 4100 --dt 0.5
quarter --final 1000 --dt 0.25 --every-step
LIST
for p in "${pids[@]}"; do wait "$p"; done
mv "$tmp"/*.csv "$out"/
echo "made $(ls "$out"/*.csv | wc -l) independent solutions in $out"
