#!/usr/bin/env bash
# `marsatt validate` on independent RK4 solutions of the course's problem (made by the fixture,
# tests/independent/make_solutions.sh): the correct one is RK4 at dt, each known slip is
# diagnosed as that slip, and samples between the control updates are read.
#   validate_independent_test.sh MARSATT SOLUTIONS_DIR [PART]   exit 77 (skipped) without the solutions
# PART: slips (each alone), combos (two and three at once), formats (the files people write, the
# MRP sets, off-grid samples), or all (default); CTest runs the three as three tests.
set -uo pipefail
bin=$1
dir=$2
part=${3:-all}
want() { [ "$part" = all ] || [ "$part" = "$1" ]; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/lib.sh
source "$(dirname "$0")/lib.sh"
if [ ! -s "$dir/correct.csv" ]; then
  echo "SKIP: no independent solutions in $dir (they need NumPy: see the independent_solutions test)"
  exit 77
fi
# each diagnosis explains their data (the residual within the tolerance), with the parameters that
# made it (h within 1 %: the fit is a search; decimals and steps exactly), the [omega~] reading
# of the independent solution's finite differences (W32, W13, W21: "vee") found too
# Under the sanitizers (MARSATT_SANITIZED) a subset that runs each path of the search once: a
# finite difference with its reading, roundoff, a slip without a parameter, a hand-off, a radius;
# two slips; over the first 3300 s (sun, nadir and the start of the GMO interval).
subset="correct gmo-backward-fd central-roundoff rate-frame segment-handoff two-frame-fd gmo-radius"
printf '\n' > "$tmp/span.toml"
[ -n "${MARSATT_SANITIZED:-}" ] && printf '[simulation]\nfinal_time_s = 3300.0\n' > "$tmp/span.toml"
validate_json() {  # NAME OUT.json: their file (cut at 3300 s under the sanitizers) validated
  local f="$dir/$1.csv"
  if [ -n "${MARSATT_SANITIZED:-}" ]; then
    awk -F, 'NR == 1 || $1 <= 3300' "$f" > "$tmp/$1.short.csv"
    f="$tmp/$1.short.csv"
  fi
  "$bin" validate "$f" "$tmp/span.toml" --json > "$2"
}
check() {  # NAME 'python condition on j' WHAT
  if [ -n "${MARSATT_SANITIZED:-}" ] && [[ " $subset " != *" $1 "* ]]; then return; fi
  [ -s "$tmp/$1.json" ] || validate_json "$1" "$tmp/$1.json" || { fail "validate independent $1"; return; }
  json "$tmp/$1.json" "$2" | grep -q True || fail "independent $1: $3: $(json "$tmp/$1.json" 'j["diagnosis"], j["residual_rad"], j["tolerance_rad"]')"
}
d='[(x["variant"], x["parameter"], x.get("reading")) for x in j["diagnosis"]]'
near='lambda a, b: a is not None and abs(a / b - 1) < 0.01'

if want slips; then
for name in correct mu-rates stagewise-control stagewise-mode-per-stage gmo-backward-fd gmo-forward-fd gmo-central-fd gmo-dr-reversed no-mrp-switch rk4-step \
  mu-rate-lmo mu-rate-gmo rate-frame mrp-switch-in-stages gains-rounded segment-handoff mrp-subtraction; do
  if [ -n "${MARSATT_SANITIZED:-}" ] && [[ " $subset " != *" $name "* ]]; then continue; fi
  [ -s "$dir/$name.csv" ] || { fail "independent $name: no solution"; continue; }
  validate_json "$name" "$tmp/$name.json" || { fail "validate independent $name"; continue; }
  want="modelling $name"
  [ "$name" = correct ] && want="consistent None"
  got=$(json "$tmp/$name.json" 'j["verdict"], j["best_variant"]')
  [ "$got" = "$want" ] || fail "independent $name diagnosed as '$got'"
done

# (stagewise control both ways: the mode held over each step, marsatt's, and decided from each
# stage's time, as code with the control inside f(t, x) does: 0.016 rad apart after 1918 s)
for name in mu-rates stagewise-control stagewise-mode-per-stage gmo-dr-reversed rate-frame mrp-switch-in-stages mrp-subtraction mu-rate-lmo mu-rate-gmo; do
  check "$name" "j['explained'] and $d == [('$name', None, None)]" "not explained by $name alone"
done
# continuous control is no control period: on their first samples no period fits better than the
# torque recomputed at every stage (the limit T -> 0), so none is run over the mission (null: no fit)
check stagewise-control "'control-period' in j['variants'] and j['variants']['control-period'] is None and 'control-period' not in j['variant_parameters']" "a control period fitted to continuous control"
if [ -z "${MARSATT_SANITIZED:-}" ]; then
  "$bin" validate "$dir/stagewise-control.csv" "$tmp/span.toml" | grep -q "^    control-period               no fit  (no period fits better than control at every stage)$" ||
    fail "continuous control: the text does not say no period fits"
fi
check gmo-backward-fd "j['explained'] and ($near)(j['diagnosis'][0]['parameter'], 0.1) and j['diagnosis'][0]['reading'] == 'vee'" "h = 0.1 s, vee"
check gmo-forward-fd "j['explained'] and ($near)(j['diagnosis'][0]['parameter'], 0.01) and j['diagnosis'][0]['reading'] == 'vee'" "h = 0.01 s, vee"
check upper-reading "j['explained'] and j['diagnosis'][0]['variant'] == 'gmo-forward-fd' and ($near)(j['diagnosis'][0]['parameter'], 0.01) and j['diagnosis'][0]['reading'] == 'upper'" "h = 0.01 s, upper"
check gains-rounded "j['explained'] and $d == [('gains-rounded', 5, None)]" "5 decimals"
check segment-handoff "j['explained'] and $d == [('segment-handoff', 1.0, None)] and j['diagnosis_from'] == 'steps'" "the step (1 s) lost at each mode change, named from their steps (the step to a switch reaches the state handed on)"
# (named from their steps: one step cannot tell RK4's step, which is fitted over the whole run on
# top of the slips their steps name, issue 40.7)
check rk4-step "j['explained'] and $d == [('rk4-step', 0.5, None)] and j['diagnosis_from'] == 'steps'" "dt = 0.5 s, named from their steps"
# an orbit radius off in a late digit (issue 32.5), the stated rates kept: found with its value
check lmo-radius "j['explained'] and $d == [('lmo-radius', 3796.2, None)] and j['diagnosis'][0]['detail'] == 'r = 3796.2 km'" "r_LMO = 3796.2 km"
# the reference frames of one control step ahead (1-based indexing) and two behind (issue 32.3;
# their files run to 2500 s: the offset acts from the first nadir interval, 1918 s),
# 9.3e-4 rad from the mission: found with the offset; and given as the scenario they solved
# (control.reference_offset_steps = 1), their data is marsatt's run of it: consistent
check reference-offset "j['explained'] and $d == [('reference-offset', 1, None)] and j['diagnosis'][0]['detail'] == '+1 step'" "one step ahead"
check reference-behind "j['explained'] and $d == [('reference-offset', -2, None)] and j['diagnosis'][0]['detail'] == '-2 steps'" "two steps behind"
if [ -z "${MARSATT_SANITIZED:-}" ]; then
  printf '[control]\nreference_offset_steps = 1\n[simulation]\nfinal_time_s = 2500.0\n' > "$tmp/offset.toml"
  "$bin" validate "$dir/reference-offset.csv" "$tmp/offset.toml" --json > "$tmp/offset.json" || fail "validate with the offset scenario"
  [ "$(json "$tmp/offset.json" 'j["verdict"]')" = consistent ] || fail "the offset scenario: $(json "$tmp/offset.json" 'j["verdict"], j["rk4_difference_rad"]')"
fi
# the torque recomputed at every step of a finer RK4 (issue 32.9): a control period of 0.1 s with
# RK4 at 0.1 s, 0.011 rad from the mission; found with the step from their samples alone (their dt
# read as 1 s); and with their step of 0.05 s given (--dt), the period found over it, the step kept
check control-period "j['explained'] and $d == [('control-period', 0.1, None)] and j['diagnosis'][0]['detail'] == 'period = 0.1 s'" "period 0.1 s"
if [ -z "${MARSATT_SANITIZED:-}" ]; then
  printf '[simulation]\nfinal_time_s = 1000.0\n' > "$tmp/1000.toml"
  "$bin" validate "$dir/control-period-finer-step.csv" "$tmp/1000.toml" --dt 0.05 --json > "$tmp/finer.json" || fail "validate control-period --dt 0.05"
  json "$tmp/finer.json" "j['explained'] and $d == [('control-period', 0.1, None)] and j['dt_s'] == 0.05" | grep -q True ||
    fail "control period 0.1 s over RK4 at 0.05 s: $(json "$tmp/finer.json" 'j["diagnosis"], j["residual_rad"], j["tolerance_rad"]')"
  # and without --dt, a period of 0.2 s over RK4 at 0.1 s: the period, then the step within it
  "$bin" validate "$dir/control-period-and-step.csv" "$tmp/1000.toml" --json > "$tmp/and-step.json" || fail "validate control-period-and-step"
  json "$tmp/and-step.json" "j['explained'] and j['diagnosis_from'] == 'steps' and sorted($d) == [('control-period', 0.2, None), ('rk4-step', 0.1, None)]" | grep -q True ||
    fail "control period 0.2 s over RK4 at 0.1 s: $(json "$tmp/and-step.json" 'j["diagnosis"], j["residual_rad"], j["tolerance_rad"]')"
fi
# a forward difference of [RcN] left in N (issue 32.4), its elements read as N components: h = 1 s
# found as it is, with its reading (without that reading, the issue saw an R-frame reading fit
# it with h biased to 1.01 s)
check inertial-reading "j['explained'] and ($near)(j['diagnosis'][0]['parameter'], 1.0) and j['diagnosis'][0]['variant'] == 'gmo-forward-fd' and j['diagnosis'][0]['reading'] == 'inertial'" "h = 1 s, inertial"
check gmo-radius "j['explained'] and $d == [('gmo-radius', 20424.29, None)] and j['diagnosis'][0]['detail'] == 'r = 20424.29 km'" "r_GMO = 20424.29 km"
check no-mrp-switch "j['explained'] and $d == [('no-mrp-switch', None, None)] and j['mrp_set']['convention'] == 'never' and j['mrp_set']['largest_excess'] > 1e-3 and j['diagnosis'][0]['rerun'] is True and j['residual_rad'] < j['rk4_difference_rad']" "found from the sets, rerun in the long set (nearer their attitudes)"
# switched beyond |sigma| = 1 + 5e-5 (review item 32.2): runs of samples just beyond 1, each ending
# in a switch or coming back below 1 unswitched; the attitudes are RK4's, the convention is the
# threshold, at least the largest excess seen and no more than 5e-5, and no slip is named
check mrp-threshold "j['verdict'] == 'consistent' and j['diagnosis'] == [] and j['mrp_set']['convention'] == 'threshold' and j['mrp_set']['threshold'] == j['mrp_set']['largest_excess'] and 1e-5 < j['mrp_set']['threshold'] <= 5e-5 and j['mrp_set']['samples_off_short'] > 10" "a switch at a threshold"
# a central difference at h = 0.1 s is a modelling difference of 4e-11 rad, above the tolerance
check gmo-central-fd "j['explained'] and ($near)(j['diagnosis'][0]['parameter'], 0.1)" "h = 0.1 s"
# at h = 1e-4 s a central difference moves sigma by its roundoff (eps / h ~ 1e-12 rad/s), not by
# its truncation error (h^2): named as such, with h to within a factor 3 (the size of roundoff
# says h, its samples do not)
check central-roundoff "j['verdict'] == 'modelling' and j['diagnosis'][0]['variant'] == 'gmo-central-fd' and j['diagnosis'][0].get('roundoff') is True and 3e-5 < j['diagnosis'][0]['parameter'] < 3e-4" "roundoff of a central difference at h = 1e-4 s"

fi

if want combos; then
# two and three slips at once: each found with its parameter, together explaining their data
check two-frame-fd "j['explained'] and len(j['diagnosis']) == 2 and {x['variant'] for x in j['diagnosis']} == {'rate-frame', 'gmo-forward-fd'} and ($near)([x for x in j['diagnosis'] if x['variant'] == 'gmo-forward-fd'][0]['parameter'], 1.0)" "rate-frame + gmo-forward-fd (h = 1 s)"
check two-step-fd "j['explained'] and sorted($d) == [('gmo-backward-fd', 0.1, 'upper'), ('rk4-step', 0.5, None)]" "gmo-backward-fd (h = 0.1 s, upper) + rk4-step (dt = 0.5 s)"
check three-frame-fd-mu "j['explained'] and {x['variant'] for x in j['diagnosis']} == {'rate-frame', 'gmo-forward-fd', 'mu-rate-lmo'}" "rate-frame + gmo-forward-fd + mu-rate-lmo"
check three-gains-handoff-subtraction "j['explained'] and j['diagnosis_from'] == 'steps' and sorted($d) == [('gains-rounded', 5, None), ('mrp-subtraction', None, None), ('segment-handoff', 1.0, None)]" "gains-rounded + segment-handoff + mrp-subtraction"
# four coupled (issue 32.7): RK4 at 0.1 s with the torque held for 1 s, each segment handed on one
# RK4 step early, the orbit rates from mu, a forward difference at 1e-3 s: each named, with its
# parameter (the hand-off was found alone, at 0.125 s, the nearest of the eighths of 1 s)
check four-step-handoff-mu-fd "j['explained'] and sorted((x['variant'], x['parameter']) for x in j['diagnosis'] if x['variant'] != 'gmo-forward-fd') == [('mu-rates', None), ('rk4-step', 0.1), ('segment-handoff', 0.1)] and [($near)(x['parameter'], 1e-3) for x in j['diagnosis'] if x['variant'] == 'gmo-forward-fd'] == [True]" "rk4-step 0.1 + segment-handoff 0.1 + mu-rates + gmo-forward-fd 1e-3"
# the best variant is the first found; the residual is the largest difference left (the CSV's column)
"$bin" validate "$([ -n "${MARSATT_SANITIZED:-}" ] && echo "$tmp/two-frame-fd.short.csv" || echo "$dir/two-frame-fd.csv")" \
  "$tmp/span.toml" --out "$tmp/two.csv" > /dev/null || fail "validate --out two slips"
python3 - "$tmp/two-frame-fd.json" "$tmp/two.csv" <<'PY' || fail "two slips: residual_rad is not the largest diagnosis_residual_rad"
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
assert j["best_variant"] == j["diagnosis"][0]["variant"]
assert max(float(r["diagnosis_residual_rad"]) for r in rows) == j["residual_rad"], j["residual_rad"]
assert j["residual_rad"] <= j["tolerance_rad"]
PY

# One slip hides another (issue 32.6): mu-rates' solution with sigma_BN_3's sign flipped over most
# of the GMO interval (3100-4000 s), a difference no known slip makes and the largest there is.
# mu-rates explains the nadir intervals on their own and is kept for them (by the overall maximum
# alone it was rejected); the GMO interval stays unexplained. By the definitions, from the
# per-sample CSV: a lone slip explains the intervals whose difference from RK4 is beyond the
# tolerance and whose residual after it is within; the unexplained ones hold a residual beyond.
if [ -z "${MARSATT_SANITIZED:-}" ]; then
  awk -F, 'BEGIN { OFS = "," } NR > 1 && $1 >= 3100 && $1 < 4000 { $4 = -$4 } { print }' "$dir/mu-rates.csv" > "$tmp/hidden.csv"
  "$bin" validate "$tmp/hidden.csv" "$tmp/span.toml" --json --out "$tmp/hidden.per.csv" > "$tmp/hidden.json" || fail "validate hidden"
  "$bin" validate "$tmp/hidden.csv" "$tmp/span.toml" > "$tmp/hidden.txt" || fail "validate hidden (text)"
  python3 - "$tmp/hidden.json" "$tmp/hidden.per.csv" <<'PY' || fail "a hidden slip: $(json "$tmp/hidden.json" 'j["diagnosis"], j["unexplained_intervals"]')"
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
tol, iv = j["tolerance_rad"], j["intervals"]
def members(k):
    last = k == len(iv) - 1
    return [r for r in rows if iv[k]["t0"] <= float(r["t"]) < iv[k]["t1"] or (last and float(r["t"]) == iv[k]["t1"])]
held = [k for k in range(len(iv)) if members(k)]
# each interval's samples are theirs in [t0, t1) (the last [t0, t1]): a sample at a switch is the new mode's
assert [x["samples"] for x in iv] == [len(members(k)) for k in range(len(iv))], [x["samples"] for x in iv]
rk4 = {k: max(float(r["rk4_difference_rad"]) for r in members(k)) for k in held}
assert all(iv[k]["max_rk4_difference_rad"] == rk4[k] for k in held)
left = {k: max(float(r["diagnosis_residual_rad"]) for r in members(k)) for k in held}
explains = [k + 1 for k in held if rk4[k] > tol and left[k] <= tol]
unexplained = [k + 1 for k in held if left[k] > tol]
d = j["diagnosis"]
assert [x["variant"] for x in d] == ["mu-rates"] and not j["explained"], d
assert d[0]["explains_intervals"] == explains == [2, 4], (d[0]["explains_intervals"], explains)
assert j["unexplained_intervals"] == unexplained == [3], (j["unexplained_intervals"], unexplained)
PY
  grep -q "^    by interval: mu-rates explains intervals 2, 4; unexplained: interval 3$" "$tmp/hidden.txt" ||
    fail "a hidden slip, text: $(grep 'by interval' "$tmp/hidden.txt")"
  # a consistent run has no unexplained intervals to report (null)
  check correct "j['unexplained_intervals'] is None" "a consistent run's unexplained_intervals"
fi

fi

if want formats; then
# the MRP set written one sample after each crossing: consistent, and the set named
check shadow-after-crossing "j['verdict'] == 'consistent' and j['mrp_set']['convention'] == 'shadow-after-crossing' and j['mrp_set']['samples_off_short'] > 0" "consistent, the convention found"

# A continuous MRP path written from a switching integration (issue 32.2): the correct solution
# with each sample in the set nearest the one before (its shadow where that is nearer), made here.
# The sets say never; the attitudes are the switching run's, and the rerun in the long set would
# move them by RK4's error there (5e-12 rad): named from the sets, not rerun, and what is left is
# by definition their difference from RK4 at dt
python3 - "$dir/correct.csv" "$tmp/continuous.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
with open(sys.argv[2], "w") as out:
    out.write(",".join(rows[0]) + "\n")
    prev = None
    for r in rows[1:]:
        s = [float(x) for x in r[1:4]]
        q = sum(x * x for x in s)
        shadow = [-x / q for x in s]
        if prev is not None and sum((a - b) ** 2 for a, b in zip(shadow, prev)) < sum((a - b) ** 2 for a, b in zip(s, prev)):
            s = shadow
        prev = s
        out.write(",".join([r[0]] + [repr(x) for x in s] + r[4:]) + "\n")
PY
"$bin" validate "$tmp/continuous.csv" "$tmp/span.toml" --json > "$tmp/continuous.json" || fail "validate a continuous MRP path"
json "$tmp/continuous.json" "j['mrp_set']['convention'] == 'never' and $d == [('no-mrp-switch', None, None)] and j['diagnosis'][0]['rerun'] is False and j['diagnosis'][0]['detail'] == \"from the sets; the attitudes are a switching run's\" and j['residual_rad'] == j['rk4_difference_rad'] <= j['tolerance_rad'] and j['explained']" |
  grep -q True || fail "a continuous MRP path: $(json "$tmp/continuous.json" 'j["diagnosis"], j["residual_rad"], j["rk4_difference_rad"]')"

# the correct solution in the formats people write: each read, each consistent; five
# significant digits (dlmwrite's default) cannot tell RK4 at 1 s from the exact solution
formats="savetxt-header savetxt-default tab writematrix semicolon excel"
# pandas' formats when the solutions' Python had pandas (scripts/dev installs it)
if [ -s "$dir/format-pandas.csv" ]; then formats="$formats pandas pandas-index"; else echo "note: no pandas formats"; fi
# (and in the short set to their resolution: a sample a printed digit beyond 1 is no other set)
for f in $formats; do
  check "format-$f" "j['verdict'] == 'consistent' and j['mrp_set']['convention'] == 'short'" "not read as the correct solution"
done
check format-dlmwrite "j['verdict'] == 'inconclusive' and j['digits_rad'] >= j['truncation_error_rad'] and j['mrp_set']['convention'] == 'short'" "5 digits: not inconclusive"
# with rates, at the precision people print (review R5-02, R5-06, R5-08): fixed decimals (6 to 12,
# every column; a rate printed 0.00000000 carries its digit), sigma in full with %.6f rates,
# float32, and a quaternion in float32 and to 5 and 4 significant digits. Each verdict is sigma's
# precision's (inconclusive where their data's resolution allows RK4's truncation error: 6 to 9
# decimals, float32, a quaternion to 5 or 4 digits; else consistent), the same as the file's
# without its rates: the rates within their tolerance at every sample
for f in fixed-6:inconclusive fixed-7:inconclusive fixed-8:inconclusive fixed-9:inconclusive fixed-10:consistent \
  fixed-11:consistent fixed-12:consistent rates-6:consistent float32:inconclusive quat-float32:inconclusive \
  quat-5g:inconclusive quat-4g:inconclusive; do
  name=format-${f%%:*}
  check "$name" "j['verdict'] == '${f#*:}' and (j['verdict'] == 'inconclusive') == (j['digits_rad'] >= j['truncation_error_rad']) and j['rate_rk4_difference_rad_s'] <= j['rate_tolerance_rad_s']" "not ${f#*:}"
  cols=1-4
  [[ $name == *quat* ]] && cols=1-5
  cut -d, -f$cols "$dir/$name.csv" > "$tmp/$name-no-rates.csv"
  "$bin" validate "$tmp/$name-no-rates.csv" --json > "$tmp/$name-no-rates.json" || fail "validate $name without rates"
  [ "$(json "$tmp/$name-no-rates.json" 'j["verdict"]')" = "${f#*:}" ] || fail "$name without rates: $(json "$tmp/$name-no-rates.json" 'j["verdict"]')"
done

# samples between the control updates: their RK4 at dt = 0.25 s, written after every step
"$bin" validate "$dir/quarter.csv" --dt 0.25 --json > "$tmp/i-quarter.json" || fail "validate off-grid samples"
[ "$(json "$tmp/i-quarter.json" 'j["verdict"]') $(($(wc -l < "$dir/quarter.csv") - 1))" = "consistent 4001" ] ||
  fail "samples every 0.25 s: $(json "$tmp/i-quarter.json" 'j["verdict"], j["rk4_difference_rad"]')"

fi

# every document made here, each key held to its definition (tests/validate_definitions.py)
python3 "$(dirname "$0")/validate_definitions.py" "$tmp"/*.json || fail "validate --json: a key beyond its definition ($part)"

if [ "$fails" -ne 0 ]; then echo "$fails independent validate check(s) failed ($part)"; exit 1; fi
echo "all independent validate checks passed ($part)"
