#!/usr/bin/env bash
# Scale benchmarks of the streaming outputs and `marsatt sweep`, measured side by side in one
# run (this VM's absolute times move by +-10 %; the ratios are what to compare):
#   1. cold `marsatt run` of the built-in mission: the simulation's wall time as the run reports
#      it, median of 21 fresh processes;
#   2. peak memory (max RSS) of a 1e6 s run writing its CSV, against a 1e4 s one: flat means
#      the samples stream to disk;
#   3. sweep throughput: the scalar and batch engines on 1 and 2 threads, interleaved, median of 5 each;
#   4. a 1000-case RK4 mission sweep on every core;
#   5. 2 MPI ranks against 2 threads (when built with MPI), interleaved, median of 5 each;
#   6. a 1e6-case RK4 mission sweep on every core with its CSV: the whole process's time and memory.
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
  for e in scalar batch; do
    for t in 1 2; do "$bin" sweep "$tmp/sweep.toml" --engine "$e" --threads "$t" 2> /dev/null | wall >> "$tmp/$e$t"; done
  done
done
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
s1=$(median < "$tmp/scalar1") s2=$(median < "$tmp/scalar2") b1=$(median < "$tmp/batch1") b2=$(median < "$tmp/batch2")
log "3. 1000-case RK4 mission sweep (median of 5, interleaved):"
log "   scalar engine: 1 thread $s1 s, 2 threads $s2 s: speed-up $(ratio "$s1" "$s2")x"
log "   batch engine:  1 thread $b1 s, 2 threads $b2 s: speed-up $(ratio "$b1" "$b2")x; $(ratio "$s1" "$b1")x the scalar engine per core"
log "4. 1000-case RK4 mission sweep on $(nproc) cores: $b2 s wall (batch engine), $s2 s (scalar)"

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
sed 's/cases = 1000$/cases = 1000000/' "$tmp/sweep.toml" > "$tmp/million.toml"
/usr/bin/time -f "%e %M" -o "$tmp/million.time" "$bin" sweep "$tmp/million.toml" --out "$tmp/million.csv" > "$tmp/million.txt" 2> /dev/null
read -r secs kb < "$tmp/million.time"
log "6. 1e6-case RK4 mission sweep on $(nproc) cores, batch engine, writing its CSV ($(du -m "$tmp/million.csv" | cut -f1) MB): $secs s for the whole process, peak memory $((kb / 1024)) MB ($(grep -o '[0-9.]* s wall' "$tmp/million.txt") in the sweep)"
rm -f "$tmp/million.csv"
if [ -n "$out" ]; then cp "$tmp/report" "$out"; echo "wrote $out" >&2; fi
