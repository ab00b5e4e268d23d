#!/usr/bin/env bash
# Wall time of `marsatt validate` on the 6500 s mission: a consistent trajectory (no search), one
# slip, two and three at once (the combined search), each the median of ROUNDS runs, the same
# files timed in one run side by side. The trajectories come from the independent solution
# (tests/independent/capstone_rk4.py, made here with NumPy). Prints the table and saves it, with
# the machine and build type.
#   benchmarks/validate_speed.sh [BUILD_DIR (build)] [OUT (docs/results/validate_speed.txt)] [ROUNDS (5)]
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=benchmarks/machine.sh
source benchmarks/machine.sh
build=${1:-build}
out=${2:-docs/results/validate_speed.txt}
rounds=${3:-5}
bin=$build/apps/marsatt
[ -x "$bin" ] || { echo "benchmarks/validate_speed.sh: $bin is not built (scripts/dev build)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=benchmarks/validate_cases.sh
source benchmarks/validate_cases.sh
make_validate_cases "$tmp"
{
  echo "# marsatt validate wall time: benchmarks/validate_speed.sh ($(date -u +%Y-%m-%d)), median of $rounds runs each"
  machine_line
  echo "# build: $(build_type "$build"); 6501 samples, 6500 s mission"
  printf '%-66s %9s %8s  %s\n' "trajectory" "wall [s]" "x cons." "diagnosis"
  base=""
  for k in "${!cases[@]}"; do
    times=()
    for ((r = 0; r < rounds; ++r)); do
      s=$(date +%s.%N)
      "$bin" validate "$tmp/$k.csv" --json > "$tmp/$k.json"
      e=$(date +%s.%N)
      times+=("$(awk -v a="$s" -v b="$e" 'BEGIN { print b - a }')")
    done
    med=$(printf '%s\n' "${times[@]}" | sort -g | sed -n "$(((rounds + 1) / 2))p")
    [ -z "$base" ] && base=$med
    found=$("$python" -c "import json,sys; j=json.load(open(sys.argv[1])); print((' + '.join(x['variant'] + (' (' + x['detail'] + ')' if x['detail'] else '') for x in j['diagnosis']) or j['verdict']) + ('; explained' if j['explained'] else ''))" "$tmp/$k.json")
    printf '%-66s %9.3f %8.1f  %s\n' "${cases[$k]%%|*}" "$med" "$(awk -v a="$med" -v b="$base" 'BEGIN { print a / b }')" "$found"
  done
} > "$tmp/table"
cat "$tmp/table"
mkdir -p "$(dirname "$out")"
mv "$tmp/table" "$out"
