#!/usr/bin/env bash
# End-to-end tests of the marsatt command line: default run, dump -> run, tasks, bad input.
set -u
bin=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/lib.sh
source "$(dirname "$0")/lib.sh"

# 1. the default mission runs and reports the mode timeline, all five intervals (capstone spec)
out=$("$bin" run) || fail "default run exited non-zero"
grep -q "mode timeline" <<<"$out" || fail "run: no mode timeline"
for interval in "0.0 ..    1918.0 s  sun" "1918.0 ..    3057.0 s  nadir" "3057.0 ..    4067.0 s  gmo" \
                "4067.0 ..    5469.0 s  nadir" "5469.0 ..    6500.0 s  sun"; do
  grep -qF "$interval" <<<"$out" || fail "run: timeline lacks '$interval'"
done
[ "$(grep -cE '^ +[0-9.]+ \.\. +[0-9.]+ s  (sun|nadir|gmo)$' <<<"$out")" -eq 5 ] || fail "run: not exactly five intervals"

# 2. dump -> run gives identical results (CSV byte for byte), and twice the same file
"$bin" scenario > "$tmp/default.toml" || fail "scenario dump failed"
"$bin" run --quiet --out "$tmp/a.csv" || fail "run --out failed"
"$bin" run "$tmp/default.toml" --quiet --out "$tmp/b.csv" || fail "run dumped scenario failed"
cmp -s "$tmp/a.csv" "$tmp/b.csv" || fail "dumped scenario does not reproduce the default run"
"$bin" run --quiet --out "$tmp/c.csv" && cmp -s "$tmp/a.csv" "$tmp/c.csv" || fail "run is not deterministic"
"$bin" run --quiet --integrator cvode --out "$tmp/d.csv" && "$bin" run --quiet --integrator cvode --out "$tmp/e.csv" \
  && cmp -s "$tmp/d.csv" "$tmp/e.csv" || fail "cvode run is not deterministic"
"$bin" run --quiet --control continuous --integrator cvode --out "$tmp/f.csv" \
  && "$bin" run --quiet --control continuous --integrator cvode --out "$tmp/g.csv" \
  && cmp -s "$tmp/f.csv" "$tmp/g.csv" || fail "continuous-control run is not deterministic"
header="t,mode,sigma_BN_1,sigma_BN_2,sigma_BN_3,omega_BN_B_1,omega_BN_B_2,omega_BN_B_3,sigma_BR_1,sigma_BR_2,sigma_BR_3,omega_BR_B_1,omega_BR_B_2,omega_BR_B_3,u_B_1,u_B_2,u_B_3,H_N_1,H_N_2,H_N_3,T,pointing_error_deg,sigma_RN_1,sigma_RN_2,sigma_RN_3,omega_RN_N_1,omega_RN_N_2,omega_RN_N_3"
[ "$(head -1 "$tmp/a.csv")" = "$header" ] || fail "csv header: $(head -1 "$tmp/a.csv")"
rows=$(($(wc -l < "$tmp/a.csv") - 1))
[ "$rows" -eq 6501 ] || fail "csv has $rows rows, expected 6501 (t = 0..6500 s every 1 s)"
awk -F, 'NR > 1 && NF != 28 { bad = 1 } END { exit bad }' "$tmp/a.csv" || fail "csv: a row without 28 fields"

# 2b. --plot draws a PNG (any file name, quotes included); without gnuplot, a clear error and no file
if command -v gnuplot > /dev/null; then
  png="$tmp/it's a plot.png"
  "$bin" run --quiet --plot "$png" || fail "run --plot failed"
  [ "$(head -c 4 "$png" | tail -c 3)" = "PNG" ] || fail "run --plot wrote no PNG"
else
  echo "note: gnuplot not installed, the PNG check is skipped"
fi
PATH=/nonexistent "$bin" run --quiet --plot "$tmp/none.png" --out "$tmp/none.csv" 2> "$tmp/err" && fail "plot without gnuplot succeeded"
grep -q "plotting needs gnuplot" "$tmp/err" || fail "plot without gnuplot: '$(cat "$tmp/err")'"
ls "$tmp"/none.* > /dev/null 2>&1 && fail "plot without gnuplot left an output file"

# 3. tasks --json is one document with exactly the task keys, and its values are the published
# answers (capstone spec, 12 digits; six solutions agree to ~1e-9)
"$bin" tasks --json > "$tmp/tasks.json" || fail "tasks --json failed"
python3 - "$tmp/tasks.json" <<'PY' || fail "tasks --json: keys or values wrong"
import json, sys
j = json.load(open(sys.argv[1]))
assert list(j) == [f"task{i}" for i in range(1, 12)] + ["integrator"], list(j)
def close(got, want, tol, what):
    assert max(abs(a - b) for a, b in zip(got, want)) < tol, (what, got, want)
close(j["task1"]["r_LMO_N_450"], (-669.285544053, 3227.49815465, 1883.18109548), 1e-6, "task1 r_LMO")
close(j["task1"]["v_GMO_N_1150"], (1.39656878102, -0.382801319245, 0), 1e-9, "task1 v_GMO")
close(j["task4"]["omega_RnN_N_330"], (1.51309198377e-4, -4.15718605897e-4, 7.66256679192e-4), 1e-14, "task4")
close(j["task6"]["gmo"]["sigma_BR"], (0.0169719805587, -0.382802752844, 0.207613099166), 1e-11, "task6 gmo")
close(j["task7"]["sigma_BN_500"], (0.137659318517, 0.560270243755, -0.0321728207059), 1e-11, "task7")
close(j["task8"]["sigma_BN"]["400"], (-0.010111258240, -0.718841395727, -0.686068811283), 2e-9, "task8")
close(j["task9"]["sigma_BN"]["400"], (-0.652838393630, 0.534896430564, 0.174611230664), 2e-9, "task9")
close(j["task10"]["sigma_BN"]["400"], (0.004971963556, -0.016482511474, 0.342385298259), 2e-9, "task10")
close(j["task11"]["sigma_BN"]["3400"], (0.013172697132, 0.039800232923, 0.390695213463), 2e-9, "task11")
assert [(m["t"], m["mode"]) for m in j["task11"]["mode_switches"]] == \
    [(0, "sun"), (1918, "nadir"), (3057, "gmo"), (4067, "nadir"), (5469, "sun")], j["task11"]["mode_switches"]
assert j["integrator"]["name"] == "rk4" and j["integrator"]["settings"]["dt_s"] == "1", j["integrator"]
PY
"$bin" tasks --json --integrator cvode --rtol 1e-12 | grep -q '"name": "cvode"' || fail "tasks with cvode"

# 4. bad input: one line on stderr, non-zero exit, no output file left behind
for f in "$data"/bad/*.toml; do
  want=$(sed -n 's/^# expect: //p' "$f")
  expect_error "$(basename "$f")" "$want" run "$f" --out "$tmp/out.csv"
done
expect_error "missing file" "cannot read" run "$tmp/nope.toml" --out "$tmp/out.csv"
expect_error "unwritable output" "cannot write" run --out /nonexistent/dir/out.csv
expect_error "bad rtol" "rtol" run --integrator cvode --rtol -1 --out "$tmp/out.csv"
expect_error "unknown integrator" "marsatt: error: --integrator" run --integrator euler --out "$tmp/out.csv"
expect_error "unknown option" "marsatt: error: .*--frobnicate" run --frobnicate --out "$tmp/out.csv"
expect_error "rtol with rk4" "--rtol: applies to --integrator cvode or arkode only" run --rtol 1e-12 --out "$tmp/out.csv"
expect_error "dt with cvode" "--dt: applies to --integrator rk4, erk or splitting only" run --integrator cvode --dt 0.5 --out "$tmp/out.csv"
expect_error "no subcommand" "marsatt: error: give a command: tasks, run, scenario, compare, validate, sweep"
# a mistyped command names the closest one (it used to say only "A subcommand is required")
expect_error "mistyped command" "marsatt: error: unknown command 'swep' (did you mean sweep?); the commands are tasks, run," swep spec.toml
expect_error "mistyped command" "unknown command 'valdate' (did you mean validate?)" valdate theirs.csv
expect_error "mistyped command" "unknown command 'rn' (did you mean run?)" rn
expect_error "command in capitals" "unknown command 'RUN' (did you mean run?)" RUN
"$bin" frobnicate 2> "$tmp/err" && fail "an unknown command: exit 0"
grep -q "unknown command 'frobnicate'; the commands are" "$tmp/err" && ! grep -q "did you mean" "$tmp/err" \
  || fail "a command far from any: '$(cat "$tmp/err")'"
expect_error "too much work" "CV_TOO_MUCH_WORK" run "$data/too_much_work.toml" --out "$tmp/out.csv"
expect_error "method with rk4" "--method: applies to --integrator erk, cvode, arkode or splitting only" run --method verner6 --out "$tmp/out.csv"
expect_error "cvode method for erk" 'integrator.method: "bdf" is not a method of erk' run --integrator erk --method bdf --out "$tmp/out.csv"
expect_error "erk step not dividing the period" "erk step h (0.3 s) must divide the control period (1 s)" run --integrator erk --dt 0.3 --out "$tmp/out.csv"
# RK4 too (it used to run dt = 5 as dt = 1, labelled "dt=5s", and 0.7 as 0.7 + 0.3 steps)
expect_error "rk4 step longer than the period" "integrator.dt_s: rk4 step h (5 s) must divide the control period (1 s)" run --dt 5 --out "$tmp/out.csv"
expect_error "rk4 step not dividing the period" "integrator.dt_s: rk4 step h (0.7 s) must divide the control period (1 s)" run --dt 0.7 --out "$tmp/out.csv"
expect_error "tasks: rk4 step not dividing the period" "integrator.dt_s: rk4 step h (3 s) must divide the control period (1 s)" tasks --dt 3
expect_error "splitting with continuous control" "control.timing: splitting takes sampled control only" run --integrator splitting --control continuous --out "$tmp/out.csv"
expect_error "rtol with erk" "--rtol: applies to --integrator cvode or arkode only (this run uses erk)" run --integrator erk --rtol 1e-9 --out "$tmp/out.csv"
expect_error "compare: unknown integrator" '--first: "euler" is not an integrator' compare --first euler --out "$tmp/out.csv"
expect_error "compare: bad method" '--second arkode:adams: integrator.method: "adams" is not a method of arkode' compare --second arkode:adams --out "$tmp/out.csv"
expect_error "compare: dt for two adaptive" "--dt: applies to --integrator rk4, erk or splitting only (this run uses cvode and arkode)" compare --first cvode --second arkode --dt 1 --out "$tmp/out.csv"
"$bin" --help | grep -q "tasks" || fail "--help lists no subcommands"

# 4a. outputs that are not regular files, made in a scratch folder (never the system's /dev):
# a link is followed and its target replaced, a FIFO or a device is written as a stream, "-" is
# stdout, a write error is one line and a non-zero exit, and an interrupt leaves no temporary.
sc="$tmp/scratch"
mkdir -p "$sc/a" "$sc/b"
"$bin" run --quiet --out "$sc/plain.csv" || fail "run to a plain file"
: > "$sc/b/target.csv"
ln -s ../b/target.csv "$sc/a/link.csv"
"$bin" run --quiet --out "$sc/a/link.csv" || fail "run --out to a symlink"
[ -L "$sc/a/link.csv" ] || fail "symlink: the link was replaced"
cmp -s "$sc/b/target.csv" "$sc/plain.csv" || fail "symlink: the target does not hold the CSV"
ls "$sc/a" "$sc/b" | grep -q '\.tmp\.' && fail "symlink: a temporary was left"
ln -s new.csv "$sc/b/dangling.csv"
"$bin" run --quiet --out "$sc/b/dangling.csv" && cmp -s "$sc/b/new.csv" "$sc/plain.csv" || fail "dangling symlink: the file it names was not written"
mkfifo "$sc/fifo.csv"
timeout 20 cat "$sc/fifo.csv" > "$sc/from_fifo.csv" &  # bounded: a FIFO replaced by a file would leave it waiting
reader=$!
"$bin" run --quiet --out "$sc/fifo.csv" || fail "run --out to a FIFO"
wait "$reader"
[ -p "$sc/fifo.csv" ] || fail "FIFO: replaced by a regular file"
cmp -s "$sc/from_fifo.csv" "$sc/plain.csv" || fail "FIFO: the reader did not get the CSV"
"$bin" run --out - > "$sc/stdout.csv" 2> "$sc/summary.txt" || fail "run --out -"
cmp -s "$sc/stdout.csv" "$sc/plain.csv" || fail "--out -: stdout is not the CSV"
grep -q "mode timeline" "$sc/summary.txt" || fail "--out -: the summary did not go to stderr"
"$bin" run --out - 2> "$sc/err" | head -c 10 > /dev/null
rc=${PIPESTATUS[0]}
[ "$rc" -ne 0 ] && grep -q "standard output: writing the output file failed (Broken pipe)" "$sc/err" \
  || fail "closed pipe: exit $rc, stderr '$(cat "$sc/err")'"
if mknod "$sc/full" c 1 7 2> /dev/null; then  # a device like /dev/full, in the scratch folder
  "$bin" run --quiet --out "$sc/full" 2> "$sc/err" && fail "a full device: exit code 0"
  grep -q "full: writing the output file failed (No space left on device)" "$sc/err" || fail "full device: '$(cat "$sc/err")'"
  [ -c "$sc/full" ] || fail "full device: the device node was replaced"
else
  echo "note: mknod not permitted, the full-device check is skipped"
fi
if command -v gnuplot > /dev/null; then
  : > "$sc/b/plot.png"
  ln -s ../b/plot.png "$sc/a/plot.png"
  "$bin" run --quiet --plot "$sc/a/plot.png" || fail "run --plot to a symlink"
  [ -L "$sc/a/plot.png" ] && [ "$(head -c 4 "$sc/b/plot.png" | tail -c 3)" = "PNG" ] || fail "--plot symlink: target not drawn"
  mkdir "$sc/tmpdir"
  printf '[simulation]\nfinal_time_s = 2000000.0\n' > "$sc/long.toml"
  TMPDIR="$sc/tmpdir" timeout -s INT 2 "$bin" run "$sc/long.toml" --quiet --plot "$sc/long.png" --out "$sc/long.csv"
  [ -z "$(ls -A "$sc/tmpdir")" ] || fail "Ctrl-C during --plot left $(ls "$sc/tmpdir") in TMPDIR"
  ls "$sc"/long.png* "$sc"/long.csv* > /dev/null 2>&1 && fail "Ctrl-C left an output or its temporary"
fi

# 4b. an RK4 step that does not resolve the motion is reported, a normal run is not
"$bin" run "$data/fast_spin.toml" --quiet 2> "$tmp/err" || fail "fast spin run failed"
grep -q "warning: RK4 turned the body by up to 1.75 rad" "$tmp/err" || fail "fast spin: no warning ($(cat "$tmp/err"))"
"$bin" run "$data/fast_spin.toml" --quiet --integrator erk 2> "$tmp/err" || fail "fast spin erk run failed"
grep -q "warning: erk turned the body by up to 1.75 rad" "$tmp/err" || fail "fast spin erk: no warning ($(cat "$tmp/err"))"
"$bin" run --quiet 2> "$tmp/err" || fail "default run failed"
[ ! -s "$tmp/err" ] || fail "default run printed on stderr: $(cat "$tmp/err")"

# 5. compare: its numbers are those of the two runs made separately
"$bin" compare --out "$tmp/diff.csv" > "$tmp/compare.txt" || fail "compare"
"$bin" run --quiet --integrator cvode --out "$tmp/cvode.csv" || fail "run cvode"
"$bin" run --integrator cvode > "$tmp/cvode.txt" || fail "run cvode summary"
python3 - "$tmp/compare.txt" "$tmp/diff.csv" "$tmp/a.csv" "$tmp/cvode.csv" "$out" "$(cat "$tmp/cvode.txt")" <<'PY' || fail "compare disagrees with the separate runs"
import csv, math, re, sys
table, diff, first, second, run_rk4, run_cvode = sys.argv[1:]
def quat(s):  # MRP -> quaternion (scalar first)
    s2 = sum(x * x for x in s)
    return [(1 - s2) / (1 + s2)] + [2 * x / (1 + s2) for x in s]
def angle(a, b):  # principal angle of the rotation between two MRP sets, 2 atan2(|v|, |w|)
    qa, qb = quat(a), quat(b)
    w = sum(x * y for x, y in zip(qa, qb))
    v = [qa[0] * qb[i] - qb[0] * qa[i] for i in (1, 2, 3)]
    c = [qa[2] * qb[3] - qa[3] * qb[2], qa[3] * qb[1] - qa[1] * qb[3], qa[1] * qb[2] - qa[2] * qb[1]]
    v = [v[i] - c[i] for i in range(3)]
    return 2 * math.atan2(math.sqrt(sum(x * x for x in v)), abs(w))
rows = lambda p: list(csv.DictReader(open(p)))
a, b, d = rows(first), rows(second), rows(diff)
assert len(a) == len(b) == len(d) == 6501
worst = 0.0
for ra, rb, rd in zip(a, b, d):
    assert ra["t"] == rd["t"]
    mine = angle([float(ra[f"sigma_BN_{i}"]) for i in (1, 2, 3)], [float(rb[f"sigma_BN_{i}"]) for i in (1, 2, 3)])
    worst = max(worst, abs(mine - float(rd["attitude_difference_rad"])))
assert worst < 1e-13, worst  # two formulas of the same angle, rounded differently
text = open(table).read()
mx = float(re.search(r"attitude \(principal angle\): max (\S+) rad", text).group(1))
assert abs(mx - max(float(r["attitude_difference_rad"]) for r in d)) <= 1e-5 * mx, mx  # printed to 6 digits
for name, summary in (("first", run_rk4), ("second", run_cvode)):
    m = re.search(r"(\d+) steps, (\d+) RHS evaluations, (\d+) MRP switches, (\d+) restarts", summary)
    col = 0 if name == "first" else 1
    for label, value in (("RHS evaluations", m.group(2)), ("steps", m.group(1)), ("restarts", m.group(4)),
                         ("MRP switches", m.group(3))):
        row = re.search(r"^  " + label + r"\s+(\d+)\s+(\d+)$", text, re.M)
        assert row.group(col + 1) == value, (name, label, row.group(col + 1), value)
PY
# any two integrators: erk fehlberg8 and arkode fehlberg8 solve the mission to ~1e-14 each
out=$("$bin" compare --first erk:fehlberg8 --second arkode:fehlberg8 --rtol 1e-12) || fail "compare erk arkode"
grep -q "erk fehlberg8 dt=1s" <<<"$out" || fail "compare: first integrator not named"
grep -q "arkode fehlberg8 rtol=1e-12" <<<"$out" || fail "compare: second integrator not named"
max=$(sed -n 's/.*attitude (principal angle): max \([^ ]*\) rad.*/\1/p' <<<"$out")
awk -v m="$max" 'BEGIN { exit !(m + 0 < 1e-12) }' || fail "compare erk/arkode fehlberg8: max attitude difference '$max' not below 1e-12"

# 6. the high-order integrators: tasks --json names integrator and method, and Task 11 lands
# on the published values (six solutions agree to ~1e-9; erk and tight arkode are ~1e-14 from
# the converged solution, splitting lp4 at 0.25 s 2.4e-10, RK4 at 1 s ~6e-9 from it)
for args in "--integrator erk --method fehlberg8 --dt 1" "--integrator arkode --method fehlberg8 --rtol 1e-12" \
            "--integrator splitting --method lp4 --dt 0.25"; do
  # shellcheck disable=SC2086
  "$bin" tasks --json $args > "$tmp/t.json" || fail "tasks $args"
  python3 - "$tmp/t.json" "$args" <<'PY' || fail "tasks $args: integrator or Task 11 wrong"
import json, sys
j = json.load(open(sys.argv[1]))
kind, method = sys.argv[2].split()[1], sys.argv[2].split()[3]
assert j["integrator"]["name"] == kind and j["integrator"]["method"] == method, j["integrator"]
published = {"300": (-0.044220567430, -0.738550626520, -0.630653109872),
             "2100": (-0.745765087341, 0.113922867889, 0.158123707515),
             "3400": (0.013172697132, 0.039800232923, 0.390695213463),
             "4400": (-0.433149232924, -0.732345355196, -0.187728823816),
             "5600": (-0.001150060000, -0.825955691270, -0.504436421287)}
for t, want in published.items():
    got = j["task11"]["sigma_BN"][t]
    # published values are RK4 at dt = 1 s, ~6e-9 from the converged solution; 12 digits given
    assert max(abs(a - b) for a, b in zip(got, want)) < 5e-8, (t, got, want)
PY
done

if [ "$fails" -ne 0 ]; then echo "$fails CLI check(s) failed"; exit 1; fi
echo "all CLI checks passed"
