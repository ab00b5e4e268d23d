#!/usr/bin/env bash
# Whole-process start-up of the command line against a C++ hello world: paired runs (each round
# runs every command once, in an order that rotates), medians of the times and of the paired
# differences. Prints the table and saves it, with the machine and build type.
#   benchmarks/startup.sh [BUILD_DIR (build)] [OUT (docs/results/startup.txt)] [ROUNDS (31)]
# BEFORE=path/to/an/older/marsatt adds its --version and run, paired in the same rounds (the
# figures of docs/performance.md: BEFORE = marsatt built at 5b3ca5e, before the start-up work).
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=benchmarks/machine.sh
source benchmarks/machine.sh
build=${1:-build}
out=${2:-docs/results/startup.txt}
rounds=${3:-31}
timer=$build/benchmarks/startup_timer
for f in "$timer" "$build/benchmarks/startup_hello" "$build/benchmarks/startup_hello_libs" \
         "$build/benchmarks/startup_hello_static_runtime" "$build/apps/marsatt"; do
  [ -x "$f" ] || { echo "benchmarks/startup.sh: $f is not built (scripts/dev build)" >&2; exit 2; }
done
commands=("hello=$build/benchmarks/startup_hello"
          "marsatt_version=$build/apps/marsatt --version"
          "marsatt_run=$build/apps/marsatt run"
          "marsatt_tasks=$build/apps/marsatt tasks")
if [ -n "${BEFORE:-}" ]; then
  commands+=("before_version=$BEFORE --version" "before_run=$BEFORE run")
fi
[ -x "$build/benchmarks/startup_hello_mpi" ] && commands+=("hello_loading_mpi=$build/benchmarks/startup_hello_mpi")
commands+=("hello_loading_sundials_toml_fmt=$build/benchmarks/startup_hello_libs"
           "hello_static_cxx_runtime=$build/benchmarks/startup_hello_static_runtime")
[ -x "$build/apps/marsatt-mpi" ] && commands+=("marsatt-mpi_version=$build/apps/marsatt-mpi --version")
tmp=$(mktemp)
trap 'rm -f "$tmp" "$tmp.csv"' EXIT
{
  echo "# start-up: benchmarks/startup.sh ($(date -u +%Y-%m-%d))"
  machine_line
  echo "# build: $(build_type "$build"), shared libraries of marsatt: $(ldd "$build/apps/marsatt" | grep -c '=>')"
  "$timer" --rounds "$rounds" --csv "$tmp.csv" "${commands[@]}"
} > "$tmp"
cat "$tmp"
mkdir -p "$(dirname "$out")"
mv "$tmp" "$out"
cp "$tmp.csv" "${out%.txt}.csv"
echo "wrote $out and ${out%.txt}.csv" >&2
