#!/usr/bin/env bash
# The batch engine writes the scalar engine's bytes: `marsatt sweep --engine batch` against
# `--engine scalar` by cmp, at every lane count this machine runs, on 1 to 3 threads and 2 MPI
# ranks, for specs that take every path: rk4 and erk's three tables, dispersed control periods
# and misaligned (non-diagonal) inertias, torque-free and constant-torque cases, a truth, and
# grid points the batch engine hands to the scalar one (cvode, splitting, continuous control).
#   sweep_engines_test.sh MARSATT MARSATT_MPI|OFF
set -uo pipefail
bin=$1
mpi=${2:-OFF}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/lib.sh
source "$(dirname "$0")/lib.sh"

# The lane counts this machine runs, from the refusal of one it cannot ("runs 8, 4, 2 lanes").
"$bin" sweep "$tmp/none.toml" --lanes 3 > /dev/null 2> "$tmp/lanes" && fail "--lanes 3 was accepted"
widths=$(sed -n 's/.*this machine runs \([0-9, ]*\) lanes.*/\1/p' "$tmp/lanes" | tr -d ,)
[ -n "$widths" ] || fail "--lanes 3: no list of the lane counts: $(cat "$tmp/lanes")"

cat > "$tmp/mission.toml" <<'TOML'
[simulation]
final_time_s = 2500.0   # through the sun -> nadir switch at 1918 s: an interval's end
[sweep]
cases = 21
seed = 5
[sweep.dispersion]
sigma_BN0 = "uniform"
omega_BN_B0_sigma_deg_s = [0.5, 0.5, 0.5]
inertia_rel_sigma = 0.05
inertia_misalignment_sigma_deg = 1.0
gains_rel_uniform = 0.1
control_period_s = [0.5, 1.0]
[sweep.grid]
"integrator.dt_s" = [0.5, 0.25]
TOML
cat > "$tmp/erk.toml" <<'TOML'
[simulation]
final_time_s = 1200.0
[integrator]
kind = "erk"
dt_s = 1.0
[sweep]
cases = 19
[sweep.dispersion]
sigma_BN0 = "uniform"
omega_BN_B0_sigma_deg_s = [1.0, 1.0, 1.0]
inertia_rel_uniform = 0.2
[sweep.grid]
"integrator.method" = ["dopri5", "verner6", "fehlberg8"]
TOML
# one mode held for the whole run (the guidance's fixed mode), PD on each
cat > "$tmp/fixed.toml" <<'TOML'
[simulation]
final_time_s = 700.0
[sweep]
cases = 10
[sweep.dispersion]
sigma_BN0 = "uniform"
omega_BN_B0_sigma_deg_s = [0.5, 0.5, 0.5]
[sweep.grid]
"control.mode" = ["nadir", "gmo"]
TOML
# torque-free and constant-torque bodies tumbling through the MRP switch, diagonal inertias
cat > "$tmp/free.toml" <<'TOML'
[simulation]
final_time_s = 600.0
[sweep]
cases = 13
[sweep.dispersion]
sigma_BN0 = "uniform"
omega_BN_B0_sigma_deg_s = [20.0, 20.0, 20.0]
inertia_rel_uniform = 0.3
[sweep.grid]
"control.law" = ["none", "constant"]
"integrator.kind" = ["rk4", "erk"]
TOML
# a slip the batch engine does not take (the reference frames one step ahead), beside one it does
# (nadir pointing: the sun frame is fixed, an offset moves nothing there)
cat > "$tmp/offset.toml" <<'TOML'
[simulation]
final_time_s = 300.0
[control]
mode = "nadir"
[sweep]
cases = 5
[sweep.dispersion]
sigma_BN0 = "uniform"
[sweep.grid]
"control.reference_offset_steps" = [0.0, 1.0]
TOML
# grid points the batch engine does not take, between ones it does
cat > "$tmp/mixed.toml" <<'TOML'
[simulation]
final_time_s = 800.0
[sweep]
cases = 9
[sweep.dispersion]
sigma_BN0 = "uniform"
omega_BN_B0_sigma_deg_s = [0.5, 0.5, 0.5]
[sweep.grid]
"integrator.kind" = ["rk4", "cvode", "splitting", "erk"]
TOML
cat > "$tmp/continuous.toml" <<'TOML'
[simulation]
final_time_s = 400.0
[control]
timing = "continuous"
[integrator]
kind = "cvode"
[sweep]
cases = 5
[sweep.dispersion]
sigma_BN0 = "uniform"
TOML

# Under the sanitizers (MARSATT_SANITIZED; 30 times slower) every width and every spec still runs,
# on 1 and 3 threads (one chunk, and uneven chunks: 2 threads take no other path), and the truth
# (RK7(8) at 0.125 s for every case, 30 s a run there) over the first 600 s: the same paths.
threads="1 2 3" truth_spec="$tmp/mission.toml"
if [ -n "${MARSATT_SANITIZED:-}" ]; then
  threads="1 3" truth_spec="$tmp/truth.toml"
  sed 's/^final_time_s = .*/final_time_s = 600.0/' "$tmp/mission.toml" > "$truth_spec"
fi

same() {  # same NAME SPEC [OPTIONS...]: scalar against batch at every width and thread count
  local name=$1 spec=$2
  shift 2
  "$bin" sweep "$spec" --engine scalar --threads 1 --out "$tmp/$name.scalar.csv" --quiet "$@" ||
    fail "$name: --engine scalar failed"
  local w t
  for w in $widths; do
    for t in $threads; do
      "$bin" sweep "$spec" --engine batch --lanes "$w" --threads "$t" --out "$tmp/$name.batch.csv" --quiet "$@" ||
        fail "$name: --engine batch --lanes $w --threads $t failed"
      cmp "$tmp/$name.scalar.csv" "$tmp/$name.batch.csv" ||
        fail "$name: --lanes $w --threads $t wrote other bytes than --engine scalar"
    done
  done
  [ "$(wc -l < "$tmp/$name.scalar.csv")" -gt 2 ] || fail "$name: the sweep wrote no cases"
}
same mission "$tmp/mission.toml"
same truth "$truth_spec" --truth erk:fehlberg8 --truth-dt 0.125
grep -q "^# command: marsatt sweep $truth_spec --truth erk:fehlberg8 --truth-dt 0.125$" "$tmp/truth.scalar.csv" ||
  fail "the truth sweep's provenance is not its command: $(grep '^# command' "$tmp/truth.scalar.csv")"
same fixed "$tmp/fixed.toml"
# a fixed mode is that mode's run, not the mode rules' (the scalar run of the scenario)
"$bin" sweep "$tmp/fixed.toml" --case 1:3 --out "$tmp/fixed3.csv" --quiet || fail "--case of the fixed-mode spec"
[ "$(grep -v '^#' "$tmp/fixed3.csv" | cut -d, -f2 | sort -u | grep -v mode)" = nadir ] ||
  fail "the fixed-mode case left nadir pointing"
same erk "$tmp/erk.toml"
same free "$tmp/free.toml"
same mixed "$tmp/mixed.toml"
same offset "$tmp/offset.toml"
same continuous "$tmp/continuous.toml"

# the default engine is the batch engine, and the summary names it with its width and target
"$bin" sweep "$tmp/mission.toml" --threads 1 --out "$tmp/default.csv" > "$tmp/summary" 2> /dev/null ||
  fail "sweep with the default engine failed"
cmp "$tmp/mission.scalar.csv" "$tmp/default.csv" || fail "the default engine wrote other bytes"
first=$(echo "$widths" | awk '{ print $1 }')
grep -q "batch ($first lanes, [a-z0-9]*) engine" "$tmp/summary" ||
  fail "the summary does not name the batch engine at $first lanes: $(tail -1 "$tmp/summary")"

# a case gone non-finite fails with the scalar engine's error, lowest case first, and no file
cat > "$tmp/diverge.toml" <<'TOML'
[simulation]
final_time_s = 300.0
[control]
law = "none"
[sweep]
cases = 11
[sweep.dispersion]
omega_BN_B0_uniform_deg_s = 400000.0
TOML
"$bin" sweep "$tmp/diverge.toml" --engine scalar --out "$tmp/d.csv" --quiet 2> "$tmp/scalar.err" &&
  fail "the diverging spec ran through with --engine scalar"
grep -q "non-finite" "$tmp/scalar.err" || fail "the diverging spec: $(cat "$tmp/scalar.err")"
for w in $widths; do
  "$bin" sweep "$tmp/diverge.toml" --lanes "$w" --out "$tmp/d.csv" --quiet 2> "$tmp/batch.err" &&
    fail "the diverging spec ran through at $w lanes"
  cmp "$tmp/scalar.err" "$tmp/batch.err" || fail "at $w lanes the error is not the scalar engine's: $(cat "$tmp/batch.err")"
  [ ! -e "$tmp/d.csv" ] || fail "a failed batch sweep left its file"
done

if [ "$mpi" != OFF ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  mpirun -np 2 "$mpi" sweep "$tmp/mission.toml" --engine batch --out "$tmp/m2.csv" --quiet 2> "$tmp/merr" ||
    fail "mpirun -np 2 --engine batch: $(tail -3 "$tmp/merr")"
  cmp "$tmp/mission.scalar.csv" "$tmp/m2.csv" || fail "2 MPI ranks of the batch engine wrote other bytes"
fi

expect_error "an unknown engine" "--engine: .*scalar" sweep "$tmp/mission.toml" --engine simd --out "$tmp/x.csv"
expect_error "--lanes with the scalar engine" "--lanes: applies with --engine batch only" \
  sweep "$tmp/mission.toml" --engine scalar --lanes 2 --out "$tmp/x.csv"
[ "$fails" -eq 0 ] && echo "sweep engines: all passed"
exit "$fails"
