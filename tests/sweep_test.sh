#!/usr/bin/env bash
# End-to-end tests of `marsatt sweep`: byte-identical files for any thread or rank count, no
# file after a failure or an interrupt, and one clear line for every bad spec.
#   sweep_test.sh MARSATT DATA_DIR MARSATT_MPI|OFF   (marsatt-mpi, when built with MPI)
set -uo pipefail
bin=$1
data=$2
mpi=${3:-OFF}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/lib.sh
source "$(dirname "$0")/lib.sh"

cat > "$tmp/spec.toml" <<'TOML'
[simulation]
final_time_s = 2000.0
[sweep]
cases = 24
seed = 3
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

# 1. one and two threads: the same bytes
"$bin" sweep "$tmp/spec.toml" --threads 1 --out "$tmp/t1.csv" --quiet || fail "sweep --threads 1"
"$bin" sweep "$tmp/spec.toml" --threads 2 --out "$tmp/t2.csv" > "$tmp/summary" 2> /dev/null || fail "sweep --threads 2"
cmp -s "$tmp/t1.csv" "$tmp/t2.csv" || fail "1 and 2 threads wrote different files"
rows=$(($(grep -vc '^#' "$tmp/t1.csv") - 1))
[ "$rows" -eq 48 ] || fail "sweep wrote $rows rows, expected 2 grid points x 24 cases"
# the grid order: the first 24 rows are dt = 0.5, the next 24 dt = 0.25, each case 0..23 in order
grep -v '^#' "$tmp/t1.csv" |
  awk -F, 'NR > 1 { want_dt = NR <= 25 ? "0.5" : "0.25"; if ($3 != want_dt || $2 != (NR - 2) % 24) bad = 1 } END { exit bad }' ||
  fail "rows not in grid-point, case order"
# the provenance: comment lines before the header, by their definition (sweep_summary.hpp)
python3 - "$tmp/t1.csv" "$tmp/spec.toml" "$("$bin" --version)" <<'PY' || fail "the CSV's provenance header"
import sys
lines = open(sys.argv[1]).read().split("\n")
spec = open(sys.argv[2]).read().rstrip("\n").split("\n")
head = [l for l in lines if l.startswith("#")]
assert lines[:len(head)] == head, "comments after the header"
want = ["# " + sys.argv[3], "# command: marsatt sweep " + sys.argv[2], "# seed: 3", "# spec: " + sys.argv[2] + ", as read:"]
want += ["#   " + l if l else "#" for l in spec]
assert head == want, (head, want)
assert lines[len(head)].startswith("grid_point,case,"), lines[len(head)]
PY
grep -q "grid point 2/2: integrator.dt_s = 0.25: 24 cases" "$tmp/summary" || fail "summary lacks the grid point"
grep -q "48 cases in .* s wall" "$tmp/summary" || fail "summary lacks the wall time and throughput"

# 2. two MPI ranks on this machine: the same bytes again
if [ "$mpi" != OFF ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  # the one-process marsatt under a launcher refuses, naming marsatt-mpi
  mpirun -np 1 "$bin" sweep "$tmp/spec.toml" --out "$tmp/m1.csv" > /dev/null 2> "$tmp/merr" &&
    fail "marsatt (no MPI) under mpirun: exit 0"
  grep -q "marsatt: error: started by an MPI launcher: this marsatt runs one process; use marsatt-mpi" "$tmp/merr" ||
    fail "marsatt (no MPI) under mpirun did not name marsatt-mpi: $(head -1 "$tmp/merr")"
  [ ! -e "$tmp/m1.csv" ] || fail "marsatt (no MPI) under mpirun wrote its output"
  mpirun -np 2 "$mpi" sweep "$tmp/spec.toml" --out "$tmp/m2.csv" > "$tmp/msummary" 2> "$tmp/merr" ||
    fail "mpirun -np 2: $(tail -3 "$tmp/merr")"
  cmp -s "$tmp/t1.csv" "$tmp/m2.csv" || fail "2 MPI ranks wrote a different file from 1 thread"
  grep -q "x 2 ranks" "$tmp/msummary" || fail "the MPI run did not say it used 2 ranks"
  # 3 ranks (uneven shares) gathering in messages of 7 numbers: the same bytes (the gather used
  # to be one MPI_Gatherv with int counts, refused past 2^31 - 1 numbers after every case ran)
  MARSATT_MPI_GATHER_CHUNK=7 mpirun -np 3 "$mpi" sweep "$tmp/spec.toml" --out "$tmp/m3.csv" > /dev/null 2> "$tmp/merr" ||
    fail "mpirun -np 3 in chunks: $(tail -3 "$tmp/merr")"
  cmp -s "$tmp/t1.csv" "$tmp/m3.csv" || fail "3 MPI ranks gathering in chunks wrote a different file"
  mpirun -np 2 "$mpi" sweep "$data/bad_sweep/zero_cases.toml" > /dev/null 2> "$tmp/merr" && fail "mpirun: bad spec exit 0"
  [ "$(grep -c "marsatt: error" "$tmp/merr")" -eq 1 ] || fail "mpirun: the error was not printed once"
else
  echo "note: marsatt was built without MPI; the rank comparison is skipped"
fi

# 3. truth: RK4's error against erk fehlberg8 drops ~16x per halving of dt (4th order)
cat > "$tmp/truth.toml" <<'TOML'
[simulation]
final_time_s = 600.0
[sweep]
cases = 4
[sweep.dispersion]
omega_BN_B0_sigma_deg_s = 0.5
[sweep.grid]
"integrator.dt_s" = [1.0, 0.5]
TOML
"$bin" sweep "$tmp/truth.toml" --truth erk:fehlberg8 --out "$tmp/truth.csv" --quiet || fail "sweep --truth"
python3 - "$tmp/truth.csv" <<'PY' || fail "truth errors do not fall as RK4's fourth order"
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")))
e = {(r["integrator.dt_s"], r["case"]): float(r["max_attitude_error_rad"]) for r in rows}
for c in "0123":
    ratio = e[("1", c)] / e[("0.5", c)]
    assert 12 < ratio < 20, (c, ratio)   # 2^4 = 16, within the pre-asymptotic spread
    assert 1e-10 < e[("1", c)] < 1e-5, e[("1", c)]
PY

# 3b. reruns: --case I writes case I's history, the samples `marsatt run` makes of its scenario
# (--scenario-out), and the case is the sweep's row I (its final pointing error). Case 2:5 of the
# spec above: grid point 2 (dt 0.25), a dispersed period, misaligned inertia, dispersed gains.
"$bin" sweep "$tmp/spec.toml" --case 2:5 --out "$tmp/case.csv" --scenario-out "$tmp/case.toml" --quiet ||
  fail "sweep --case 2:5"
"$bin" run "$tmp/case.toml" --out "$tmp/run.csv" --quiet || fail "run of the case's --scenario-out"
grep -v '^#' "$tmp/case.csv" | cmp -s - "$tmp/run.csv" || fail "--case 2:5 --out: not the samples of run --scenario-out"
grep -q "^# command: marsatt sweep $tmp/spec.toml --case 29 --out FILE$" "$tmp/case.csv" ||
  fail "the case's CSV lacks its provenance: $(head -3 "$tmp/case.csv")"
"$bin" sweep "$tmp/spec.toml" --case 29 --out "$tmp/case29.csv" --quiet || fail "sweep --case 29"
cmp -s "$tmp/case.csv" "$tmp/case29.csv" || fail "--case 29 and --case 2:5 are not the same case"
python3 - "$tmp/t1.csv" "$tmp/run.csv" <<'PY' || fail "--case 29 is not row 29 of the sweep"
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")))
run = list(csv.DictReader(open(sys.argv[2])))
r = rows[29]
assert (r["grid_point"], r["case"]) == ("2", "5"), r
assert float(r["final_pointing_error_deg"]) == float(run[-1]["pointing_error_deg"]), (r["final_pointing_error_deg"], run[-1])
PY
expect_error "--case beyond" "--case: 48 is beyond the sweep's 48 cases (0 to 47)" sweep "$tmp/spec.toml" --case 48 --out "$tmp/out.csv"
expect_error "--case G beyond" "--case: grid point 3 is not one of the sweep's 1 to 2" sweep "$tmp/spec.toml" --case 3:0 --out "$tmp/out.csv"
expect_error "--case C beyond" "--case: case 24 is beyond the 24 cases of a grid point" sweep "$tmp/spec.toml" --case 1:24 --out "$tmp/out.csv"
expect_error "--case junk" "--case: expected a case number I or grid point and case G:C, got '-1'" sweep "$tmp/spec.toml" --case -1 --out "$tmp/out.csv"
expect_error "--case with --truth" "--case reruns one case on one process and takes no --truth" sweep "$tmp/spec.toml" --case 1 --truth erk:fehlberg8 --out "$tmp/out.csv"
expect_error "--case with --truth-dt alone" "--truth-dt: applies with --truth only" sweep "$tmp/spec.toml" --case 1 --truth-dt 0.1 --out "$tmp/out.csv"
expect_error "--scenario-out without --case" "--scenario-out applies with --case only" sweep "$tmp/spec.toml" --scenario-out "$tmp/out.csv"

# 4. no finished-looking file after an interrupt or a failure
sed 's/cases = 24/cases = 100000/' "$tmp/spec.toml" > "$tmp/long.toml"
"$bin" sweep "$tmp/long.toml" --out "$tmp/long.csv" --quiet &
pid=$!
sleep 1
kill -INT "$pid"
wait "$pid" && fail "interrupted sweep exit 0"
ls "$tmp"/long.csv* > /dev/null 2>&1 && fail "an interrupted sweep left $(ls "$tmp"/long.csv*)"

# option values: one line naming the option and the rule (CLI11's own range printed 1.797e308 in full)
expect_error "--threads -1" "^marsatt: error: --threads: must be ≥ 0, got -1" sweep "$tmp/spec.toml" --threads -1 --out "$tmp/out.csv"
expect_error "--truth-dt 0" "^marsatt: error: --truth-dt: must be > 0, got 0" sweep "$tmp/spec.toml" --truth-dt 0 --out "$tmp/out.csv"
for f in "$data"/bad_sweep/*.toml; do
  expect_error "$(basename "$f")" "$(sed -n 's/^# expect: //p' "$f")" sweep "$f" --out "$tmp/out.csv" --quiet
done
cat > "$tmp/diverge.toml" <<'TOML'
[spacecraft]
inertia_kg_m2 = [[10.0, 0.0, 0.0], [0.0, 5.0, 0.0], [0.0, 0.0, 7.5]]
[sweep]
cases = 8
[sweep.dispersion]
inertia_rel_sigma = 3.0
TOML
expect_error "a case with a non-physical inertia" "case [0-9]* (grid point 1, case [0-9]*): .*inertia" \
  sweep "$tmp/diverge.toml" --out "$tmp/out.csv" --quiet
expect_error "no spec" "give a spec file" sweep --out "$tmp/out.csv"
expect_error "truth-dt without truth" "--truth-dt: applies with --truth only" sweep "$tmp/spec.toml" --truth-dt 0.1 --out "$tmp/out.csv"
expect_error "bad truth" "--truth" sweep "$tmp/spec.toml" --truth euler --out "$tmp/out.csv"
expect_error "unwritable output" "cannot write" sweep "$tmp/spec.toml" --out /nonexistent/dir/out.csv
# a thread that cannot start (here: 600 MB of address space for 500 threads' 8 MB stacks) is a
# clear error after the started ones are joined, not "terminate called", exit 134
cat > "$tmp/many.toml" <<'TOML'
[simulation]
final_time_s = 50.0
[sweep]
cases = 500
TOML
if [ -z "${MARSATT_SANITIZED:-}" ]; then
  (ulimit -v 600000 && "$bin" sweep "$tmp/many.toml" --threads 500 --quiet --out "$tmp/out.csv") 2> "$tmp/err"
  rc=$?
  [ "$rc" -eq 2 ] || fail "threads past the memory limit: exit $rc, stderr '$(cat "$tmp/err")'"
  grep -q "sweep: thread [0-9]* of 500 could not start (.*): use fewer threads" "$tmp/err" || fail "threads: '$(cat "$tmp/err")'"
  ls "$tmp"/out.csv* > /dev/null 2>&1 && fail "threads: left an output file"
fi
# a sweep too big to hold and write is refused before any case runs (at once, not in hours)
printf '[sweep]\ncases = 100000000\n' > "$tmp/huge.toml"
expect_error "a sweep larger than memory" "100000000 cases need about .* GB to hold and write their results, more than the .* GB of this machine" \
  sweep "$tmp/huge.toml" --out "$tmp/out.csv" --quiet
"$bin" sweep --example > "$tmp/example.toml" || fail "sweep --example"
sed -i 's/cases = 1000/cases = 2/' "$tmp/example.toml"
"$bin" sweep "$tmp/example.toml" --quiet || fail "the example spec does not run"

if [ "$fails" -ne 0 ]; then echo "$fails sweep check(s) failed"; exit 1; fi
echo "all sweep checks passed"
