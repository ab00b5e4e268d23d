#!/usr/bin/env bash
# Scale benchmarks of the streaming outputs and `marsatt sweep`, measured side by side in one
# run (this VM's absolute times move by +-10 %; the ratios are what to compare):
#   1. cold `marsatt run` of the built-in mission: the simulation's wall time as the run reports
#      it, median of 21 fresh processes;
#   2. peak memory (max RSS) of a 1e6 s run writing its CSV, against a 1e4 s one: flat means
#      the samples stream to disk;
#   3. sweep throughput: 1 and 2 threads, interleaved, median of 5 each;
#   4. a 1000-case RK4 mission sweep on every core;
#   5. 2 MPI ranks against 2 threads (when built with MPI), interleaved, median of 5 each.
#   benchmarks/scale.sh [BUILD_DIR] [OUT_FILE]
set -euo pipefail
build=${1:-build}
out=${2:-}
bin=$build/apps/marsatt
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
log() { echo "$*" | tee -a "$tmp/report"; }

log "marsatt scale benchmarks, $(date -u +%Y-%m-%dT%H:%MZ)"
log "machine: $(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1); build type $(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$build/CMakeCache.txt")"
log ""

for _ in $(seq 21); do "$bin" run | sed -n 's/.*wall time: \([0-9.]*\) ms/\1/p'; done > "$tmp/cold"
log "1. cold marsatt run, simulation wall time: median $(median < "$tmp/cold") ms over 21 processes (min $(sort -g "$tmp/cold" | head -1), max $(sort -g "$tmp/cold" | tail -1))"

printf '[simulation]\nfinal_time_s = 10000.0\n' > "$tmp/short.toml"
printf '[simulation]\nfinal_time_s = 1000000.0\n' > "$tmp/long.toml"
for f in short long; do
  /usr/bin/time -f "%M" -o "$tmp/$f.rss" "$bin" run "$tmp/$f.toml" --quiet --out "$tmp/$f.csv"
done
log "2. peak memory writing the CSV: 1e4 s run $(( $(cat "$tmp/short.rss") / 1024 )) MB ($(du -m "$tmp/short.csv" | cut -f1) MB of CSV), 1e6 s run $(( $(cat "$tmp/long.rss") / 1024 )) MB ($(du -m "$tmp/long.csv" | cut -f1) MB of CSV)"
rm -f "$tmp"/*.csv

cat > "$tmp/sweep.toml" <<'TOML'
[sweep]
cases = 1000
seed = 1
[sweep.dispersion]
sigma_BN0 = "uniform"
omega_BN_B0_sigma_deg_s = [0.5, 0.5, 0.5]
inertia_rel_sigma = 0.05
TOML
wall() { sed -n 's/.* cases in \([0-9.]*\) s wall.*/\1/p'; }
for _ in 1 2 3 4 5; do
  for t in 1 2; do "$bin" sweep "$tmp/sweep.toml" --threads "$t" 2> /dev/null | wall >> "$tmp/threads$t"; done
done
t1=$(median < "$tmp/threads1")
t2=$(median < "$tmp/threads2")
log "3. 1000-case RK4 mission sweep: 1 thread $t1 s, 2 threads $t2 s: speed-up $(awk -v a="$t1" -v b="$t2" 'BEGIN { printf "%.2f", a / b }')x (median of 5, interleaved)"
log "4. 1000-case RK4 mission sweep on $(nproc) cores: $t2 s wall"

if [ -x "$build/apps/marsatt-mpi" ] && command -v mpirun > /dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  for _ in 1 2 3 4 5; do
    "$bin" sweep "$tmp/sweep.toml" --threads 2 2> /dev/null | wall >> "$tmp/mt2"
    mpirun -np 2 "$build/apps/marsatt-mpi" sweep "$tmp/sweep.toml" 2> /dev/null | wall >> "$tmp/mpi2"
  done
  m=$(median < "$tmp/mpi2")
  t=$(median < "$tmp/mt2")
  log "5. 2 MPI ranks (1 thread each) $m s against 2 threads $t s: ratio $(awk -v a="$m" -v b="$t" 'BEGIN { printf "%.2f", a / b }') (median of 5, interleaved; the sweep's own wall time, without mpirun's start-up)"
else
  log "5. MPI: not built with MPI or no mpirun; skipped"
fi
if [ -n "$out" ]; then cp "$tmp/report" "$out"; echo "wrote $out" >&2; fi
