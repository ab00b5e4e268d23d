#!/usr/bin/env bash
# validate's local defects (issue 40): the course's step from their own state, sample to sample,
# on independent solutions (the suite's fixture, tests/independent/capstone_rk4.py, and the
# review's tests/independent/course_rk4.py for slips no table lists). Where and in what each
# departs (the modes, the quantity, the first step) as the slip that made it acts, and every
# output held to its definition (docs/validate.md): the CSV's defects and the course's torque
# against course_rk4.py --one-step-from (the course's step written independently), their torque
# against the torque their own code held, the JSON's per-interval figures against the CSV.
#   defects_test.sh MARSATT SOLUTIONS_DIR PYTHON    exit 77 (skipped) without the solutions
set -uo pipefail
bin=$1
dir=$2
python=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/lib.sh
source "$(dirname "$0")/lib.sh"
course=$(dirname "$0")/independent/course_rk4.py
if [ ! -s "$dir/correct.csv" ]; then
  echo "SKIP: no independent solutions in $dir (they need NumPy: see the independent_solutions test)"
  exit 77
fi
# Under the sanitizers (MARSATT_SANITIZED) the correct solution, the GMO radius and the
# definitions only: a validate there takes some 20 s.
full() { [ -z "${MARSATT_SANITIZED:-}" ]; }
# the review's course RK4 with slips no table lists (made by the fixture, tests/independent/
# make_solutions.sh: their flags there)
src=$dir/course
[ -s "$src/gmo-r.csv" ] || { echo "FAIL: no course_rk4.py solutions in $src (tests/independent/make_solutions.sh)"; exit 1; }
case_json() {  # FILE NAME: validate's JSON and CSV of FILE as $tmp/NAME.json, $tmp/NAME.cmp.csv
  "$bin" validate "$1" --json --out "$tmp/$2.cmp.csv" > "$tmp/$2.json" || fail "validate $1"
}
case_text() {  # FILE NAME: validate's text report of FILE as $tmp/NAME.txt
  "$bin" validate "$1" > "$tmp/$2.txt" || fail "validate $1 (text)"
}
has() {  # NAME 'python condition on d = j["local_defects"], j' WHAT
  json "$tmp/$1.json" "(lambda d: $2)(j['local_defects'])" | grep -q True ||
    fail "$1: $3: $(json "$tmp/$1.json" "j['local_defects'].get('reading'), j['local_defects'].get('first_beyond')")"
}
# the modes it departs in: those of the steps beyond their floor (local_defects.modes), checked
# against the intervals' counts of such steps where every step lies in one mode
beyond_modes='d["modes"]'
from_intervals='sorted({j["intervals"][k]["mode"] for k, i in enumerate(d["intervals"]) if i["beyond"]}, key=["sun", "nadir", "gmo"].index)'

# 1. the correct solution (17 digits, fixed decimals, float32, a coarser cadence): every step the
# course's from their own state; at 17 digits to roundoff (64 eps = 1.4e-14 rad, the floor)
case_json "$dir/correct.csv" correct
has correct 'd["available"] and d["first_beyond"] is None and d["max_attitude_rad"] < 1.4e-14' "not the course's step to roundoff"
has correct 'd["reading"].startswith("every step of theirs is the course")' "reading"
if full; then
# (the formats whose resolution reads differently: fixed decimals with rates printed 0, float32, a
# quaternion in float32 and to 5 digits, dlmwrite's 5 digits, full sigma beside 6-decimal rates)
for f in "$dir"/format-{fixed-6,fixed-8,float32,quat-float32,quat-5g,dlmwrite,rates-6}.csv "$src/correct-every-5.csv"; do
  [ -e "$f" ] || { fail "no solution $f"; continue; }
  name=$(basename "$f" .csv)
  case_json "$f" "$name"
  has "$name" 'not d["available"] or d["first_beyond"] is None' "a correct solution's step beyond its floor"
done
fi

# 2. a slip acts where it acts: the modes, from when, in what
case_json "$dir/gmo-radius.csv" gmo-radius
has gmo-radius "$beyond_modes == ['gmo'] == $from_intervals and d['first_beyond']['t0'] == 3057 and d['first_beyond']['mode'] == 'gmo'" "GMO radius: gmo only, from 3057 s"
has gmo-radius '"only in gmo mode, from 3057 s, in the rates" in d["reading"] and "its reference" in d["reading"] and j["diagnosis_from"] == "steps"' "GMO radius: the reading, named from its steps"
if full; then
case_json "$src/gmo-r-every-5.csv" gmo-r-every-5
has gmo-r-every-5 "$beyond_modes == ['gmo'] and 3055 <= d['first_beyond']['t0'] <= 3057" "GMO radius, every 5 s: gmo only"
case_json "$src/lmo-rate.csv" lmo-rate
has lmo-rate "$beyond_modes == ['nadir', 'gmo'] == $from_intervals and d['first_beyond']['t0'] == 1918" "LMO rate typed 0.000884796: nadir and gmo, from 1918 s"
has lmo-rate '"only in nadir and gmo modes, from 1918 s, in the rates" in d["reading"]' "LMO rate: the reading"
# (the LMO radius enters the GMO frame only, through r_GMO - r_LMO: the nadir frame is the LMO's
# angle, its rate the stated one)
case_json "$dir/lmo-radius.csv" lmo-radius
has lmo-radius "$beyond_modes == ['gmo']" "LMO radius: gmo only"
case_json "$src/inertia.csv" inertia
has inertia '"in every mode, from t = 0, in the rates" in d["reading"] and "the dynamics" in d["reading"]' "I33 = 7.62: every mode from 0, the dynamics"
case_json "$dir/stagewise-control.csv" stagewise
has stagewise '"in every mode, from t = 0, in the rates (the attitude as those rates make it)" in d["reading"] and j["diagnosis_from"] == "steps"' "stagewise control: every mode from 0, the rates; named from its steps"
case_json "$dir/no-mrp-switch.csv" no-switch
has no-switch 'd["quantity"] == "attitude" and "the MRP set" in d["reading"]' "never switching: the attitude only, at the long set"
case_json "$src/no-rates.csv" no-rates
has no-rates 'not d["available"] and "no rates" in d["unavailable"]' "no rates: unavailable, and why"
fi

# 3. the definitions. The CSV's defect_attitude_rad and defect_rate_rad_s (row i: the step into
# sample i) against the course's step written independently: to 1e-15 (roundoff of the two
# codes' differences) plus 1e-6 of the value; torque_course_B likewise (1e-15 N m). Their torque
# against what their code held (course_rk4.py --one-step-from with their slip): to 1e-12 N m, the
# Newton iteration's convergence through a step nearly linear in u.
"$python" "$course" "$tmp/ind.csv" --one-step-from "$src/gmo-r.csv" || fail "course_rk4.py --one-step-from"
"$python" "$course" "$tmp/theirs-u.csv" --one-step-from "$src/gmo-r.csv" --gmo-r 20424.29 || fail "course_rk4.py --one-step-from --gmo-r"
case_json "$src/gmo-r.csv" gmo-r
"$python" - "$tmp/gmo-r.cmp.csv" "$tmp/ind.csv" "$tmp/theirs-u.csv" "$tmp/gmo-r.json" <<'PY' || fail "the defects' definitions"
import csv, json, sys
ours = list(csv.DictReader(open(sys.argv[1])))
ind = {float(r["t1"]): r for r in csv.DictReader(open(sys.argv[2]))}
theirs_u = {float(r["t1"]): r for r in csv.DictReader(open(sys.argv[3]))}
j = json.load(open(sys.argv[4]))
bad = []
assert ours[0]["defect_attitude_rad"] == "" and ours[0]["torque_theirs_B_1"] == "", "row 0 holds no step"
beyond = 0
for r in ours[1:]:
    t = float(r["t"])
    i, u = ind[t], theirs_u[t]
    for mine, other in (("defect_attitude_rad", "defect_attitude_rad"), ("defect_rate_rad_s", "defect_rate_rad_s")):
        a, b = float(r[mine]), float(i[other])
        if abs(a - b) > 1e-15 + 1e-6 * b:
            bad.append(f"t = {t}: {mine} {a:.6g}, independently {b:.6g}")
    for k in (1, 2, 3):
        if abs(float(r[f"torque_course_B_{k}"]) - float(i[f"u_B_{k}"])) > 1e-15:
            bad.append(f"t = {t}: torque_course_B_{k} {r[f'torque_course_B_{k}']}, independently {i[f'u_B_{k}']}")
        if abs(float(r[f"torque_theirs_B_{k}"]) - float(u[f"u_B_{k}"])) > 1e-12:
            bad.append(f"t = {t}: torque_theirs_B_{k} {r[f'torque_theirs_B_{k}']}, their code held {u[f'u_B_{k}']}")
# the JSON's per-interval figures from the CSV: each step counted in the interval of its start
# (the previous row's t); largest, median (the middle value, the upper of the two middle ones for
# an even count), and beyond = steps whose defect exceeds its floor (first_beyond its first)
d = j["local_defects"]
t0s = [i["t0"] for i in j["intervals"]]
per = [[] for _ in t0s]
for prev, r in zip(ours, ours[1:]):
    k = max(n for n, t0 in enumerate(t0s) if float(prev["t"]) >= t0)
    per[k].append((float(r["defect_attitude_rad"]), float(r["defect_rate_rad_s"])))
for k, (want, got) in enumerate(zip(per, d["intervals"])):
    if got["steps"] != len(want):
        bad.append(f"interval {k + 1}: {got['steps']} steps, the CSV has {len(want)}")
    if not want:
        continue
    for n, name in ((0, "attitude_rad"), (1, "rate_rad_s")):
        v = sorted(x[n] for x in want)
        if got["max_" + name] != v[-1] or got["median_" + name] != v[len(v) // 2]:
            bad.append(f"interval {k + 1}: {name} max/median {got['max_' + name]}/{got['median_' + name]}, the CSV's {v[-1]}/{v[len(v) // 2]}")
if d["steps"] != len(ours) - 1 or d["max_attitude_rad"] != max(float(r["defect_attitude_rad"]) for r in ours[1:]):
    bad.append("steps or max_attitude_rad is not the CSV's")
f = d["first_beyond"]
if not f or not (f["attitude_rad"] > f["attitude_floor_rad"] or f["rate_rad_s"] > f["rate_floor_rad_s"]):
    bad.append(f"first_beyond is not beyond its floor: {f}")
prior = [r for r in ours[1:] if float(r["t"]) <= f["t0"]]
if any(float(r["defect_rate_rad_s"]) > f["rate_floor_rad_s"] for r in prior):
    bad.append("a step before first_beyond is beyond the floor")
print("\n".join(bad[:10]))
sys.exit(1 if bad else 0)
PY

if full; then
# ... the per-interval figures again where every step departs (I33 = 7.62: the median of an even
# count, the sun interval's 1918 steps, is the upper of the two middle ones, not 0)
if full; then
  "$python" - "$tmp/inertia.cmp.csv" "$tmp/inertia.json" <<'PY' || fail "the defects' per-interval definitions (I33 = 7.62)"
import csv, json, sys
ours = list(csv.DictReader(open(sys.argv[1])))
j = json.load(open(sys.argv[2]))
t0s = [i["t0"] for i in j["intervals"]]
per = [[] for _ in t0s]
for prev, r in zip(ours, ours[1:]):
    k = max(n for n, t0 in enumerate(t0s) if float(prev["t"]) >= t0)
    per[k].append(float(r["defect_attitude_rad"]))
for want, got in zip(per, j["local_defects"]["intervals"]):
    if want:
        v = sorted(want)
        assert got["median_attitude_rad"] == v[len(v) // 2] and got["max_attitude_rad"] == v[-1], (got, v[len(v) // 2])
assert any(len(w) % 2 == 0 and sorted(w)[len(w) // 2] != sorted(w)[len(w) // 2 - 1] for w in per), "no even count to tell"
PY
fi

# 4. slips that act together, identified from their steps jointly (issue 40.3): each slip's
# one-step signature fitted with the others on the defects, every parameter the written one, and
# the whole run with them the confirmation (explained). The review's coupled file over the
# mission: the GMO rate by a forward difference over h = 1 s, both orbit rates from sqrt(mu / r^3),
# the GMO radius 20424.29 km (the whole-run search gave h = 1.03 s, r = 20424.287 km, 2.1e-7 rad
# unexplained); and a central difference read by its vee beside the LMO radius 3796.2 km. (The
# same triple cut at 4100 s is not found from its steps: the greedy search stops at the finite
# difference alone, and the whole run's answer stands; known, left for the next round.)
case_json "$src/triple.csv" triple
json "$tmp/triple.json" 'j["explained"] and j["diagnosis_from"] == "steps" and sorted((x["variant"], x["parameter"], x.get("reading")) for x in j["diagnosis"]) == [("gmo-forward-fd", 1.0, None), ("gmo-radius", 20424.29, None), ("mu-rates", None, None)]' |
  grep -q True || fail "the coupled triple: $(json "$tmp/triple.json" '[(x["variant"], x["parameter"], x.get("reading")) for x in j["diagnosis"]], j["explained"], j["residual_rad"]')"
case_json "$src/pair.csv" pair
json "$tmp/pair.json" 'j["explained"] and j["diagnosis_from"] == "steps" and sorted((x["variant"], x["parameter"], x.get("reading")) for x in j["diagnosis"]) == [("gmo-central-fd", 0.5, "vee"), ("lmo-radius", 3796.2, None)]' |
  grep -q True || fail "the coupled pair: $(json "$tmp/pair.json" '[(x["variant"], x["parameter"], x.get("reading")) for x in j["diagnosis"]], j["explained"]')"
# ... the LMO rate written 0.000884796 (its last digit changed) is that constant as written, from
# their steps, and a slip no table lists is never explained (its steps stay beyond the floor)
json "$tmp/lmo-rate.json" 'j["explained"] and j["diagnosis_from"] == "steps" and [(x["variant"], x["parameter"]) for x in j["diagnosis"]] == [("lmo-rate", 0.000884796)]' |
  grep -q True || fail "the LMO rate as written: $(json "$tmp/lmo-rate.json" 'j["diagnosis"], j["explained"]')"
# (I33 = 7.62 is no writing of 7.5: two digits changed)
for name in inertia; do
  json "$tmp/$name.json" 'not j["explained"]' | grep -q True || fail "$name (no listed slip) explained by $(json "$tmp/$name.json" 'j["diagnosis"]')"
done
# ... every stated constant as written (issue 40.5), from their steps with its written value: the
# inertia (I33 = 7.6), the LMO's theta0 beside it (60.1 deg: the mode switches move with it, so
# the steps into them are the course's only at the written value), the GMO's Omega (5 deg at
# i = 0, where only Omega + theta acts: named as the theta0 it adds to, 255 deg), the GMO's
# inclination from 0 (0.1 deg), P typed 0.1667 with K derived from it
if full; then
written() {  # NAME 'sorted (variant, parameter) pairs' WHAT
  case_json "$src/$1.csv" "$1"
  json "$tmp/$1.json" "j['explained'] and j['diagnosis_from'] == 'steps' and j['equally_fitting'] == [] and sorted((x['variant'], x['parameter']) for x in j['diagnosis']) == $2" |
    grep -q True || fail "$3: $(json "$tmp/$1.json" '[(x["variant"], x["parameter"]) for x in j["diagnosis"]], j["explained"], j["diagnosis_from"]')"
}
written i33 "[('inertia-33', 7.6)]" "I33 written 7.6"
written th0-i33 "[('inertia-33', 7.6), ('lmo-theta0', 60.1)]" "I33 7.6 and the LMO's theta0 60.1 deg"
written gmo-raan "[('gmo-theta0', 255.0)]" "the GMO's Omega 5 deg, as theta0 255 deg"
written gmo-inc "[('gmo-inclination', 0.1)]" "the GMO's inclination 0.1 deg"
written p "[('gain-p', 0.1667)]" "P written 0.1667"
# (both gains typed: the gains rounded to 4 decimals on top of P typed make the same K and P, the
# same run to the bit, and are no other explanation)
written kp "[('gain-k', 0.0056), ('gain-p', 0.167)]" "K and P written 0.0056 and 0.167"
# (in float32 the mu rate fits the LMO rate's steps as well, but not the run: 3e-6 rad apart)
written lmo-rate-f32 "[('lmo-rate', 0.000884796)]" "the LMO rate written 0.000884796, float32"
# ... and where their digits cannot tell two (item 4): K written 0.00556 and the gains rounded to 5
# decimals (K the same, P 0.16667 for 1/6) fit their %.5g steps and run alike, so neither is
# explained, and the other is offered as fitting equally. told_apart_by_rad against its definition:
# the largest angle between the two runs at their samples, here from the two course_rk4.py runs in
# 17 digits (to 1e-9 rad: the two RK4s agree to 1e-13, and the angle is 3e-5)
case_json "$src/k-5g.csv" k-5g
json "$tmp/k-5g.json" "not j['explained'] and sorted([[(x['variant'], x['parameter']) for x in j['diagnosis']]] + [[(x['variant'], x['parameter']) for x in e] for e in j['equally_fitting']]) == [[('gain-k', 0.00556)], [('gains-rounded', 5.0)]] and j['told_apart_by_rad'] < j['tolerance_rad']" |
  grep -q True || fail "K 0.00556 at %.5g: $(json "$tmp/k-5g.json" 'j["diagnosis"], j["equally_fitting"], j["explained"], j["told_apart_by_rad"]')"
"$python" - "$tmp/k-5g.json" "$src/k-run.csv" "$src/k-rounded-run.csv" <<'PY' || fail "told_apart_by_rad: the largest angle between the two runs"
import csv, json, math, sys
import numpy as np
def dcm(s):  # [BN] of an MRP
    s = np.array(s); q = s @ s; x = np.array([[0, -s[2], s[1]], [s[2], 0, -s[0]], [-s[1], s[0], 0]])
    return np.eye(3) + (8 * x @ x - 4 * (1 - q) * x) / (1 + q) ** 2
def rows(path):
    return [[float(r[k]) for k in ("sigma_BN_1", "sigma_BN_2", "sigma_BN_3")] for r in csv.DictReader(open(path))]
a, b = rows(sys.argv[2]), rows(sys.argv[3])
apart = max(math.acos(max(-1.0, min(1.0, (np.trace(dcm(x) @ dcm(y).T) - 1) / 2))) for x, y in zip(a, b))
got = json.load(open(sys.argv[1]))["told_apart_by_rad"]
assert abs(got - apart) <= 1e-9, (got, apart)
PY
fi

# 5. what the slips leave is what is reported (review R5-09): residual_rad is the largest of the
# CSV's diagnosis_residual_rad (with no slip named, their difference from RK4); a finite
# difference's h stays in 1e-6..100 s (R5-11: 2323 s, and 1e79 s on their steps for a GMO frame
# rate left out, which no h makes); no slip kept that raises the largest difference (R5-11: a
# torque 2e-6 off in float32, 2.12e-6 -> 2.17e-6); th0: the mu-rates and a GMO phase 1e-5 deg
# off, where the whole-run search drops a slip and what is left rises (R5-09 as it stands now)
case_json "$src/norate.csv" norate
case_json "$src/torque.csv" torque
case_json "$src/th0.csv" th0
for name in norate torque th0; do
  "$python" - "$tmp/$name.json" "$tmp/$name.cmp.csv" <<'PY' || fail "$name: what the slips leave"
import csv, json, sys
j = json.load(open(sys.argv[1]))
col = [float(r["diagnosis_residual_rad"]) for r in csv.DictReader(open(sys.argv[2])) if r["diagnosis_residual_rad"]]
assert col and max(col) == j["residual_rad"], (j["residual_rad"], max(col or [0]))
assert j["residual_rad"] <= j["rk4_difference_rad"], (j["residual_rad"], j["rk4_difference_rad"], j["diagnosis"])
hs = [d["parameter"] for d in j["diagnosis"] if d["variant"].endswith("-fd") and d["parameter"] and not d.get("roundoff")]
assert all(1e-6 <= h <= 100 for h in hs), hs
assert not j["explained"], j["diagnosis"]
PY
done

# 6. a central difference's roundoff named only where what is left is that rough (reviews R5-10,
# R5-12): the GMO inclination 1e-9 deg off (smooth, 2e-11 rad) is no slip; the roundoff of h = 1e-7
# s (2.5e-8 rad, above what a fit of h reaches) is named so, not as h = 2.32 s
case_json "$src/ginc.csv" ginc
case_json "$src/cfd7.csv" cfd7
json "$tmp/ginc.json" 'not any(d.get("roundoff") for d in j["diagnosis"]) and not j["explained"]' | grep -q True ||
  fail "a smooth GMO-only slip named as roundoff: $(json "$tmp/ginc.json" 'j["diagnosis"]')"
json "$tmp/cfd7.json" '[(d["variant"], d.get("roundoff"), d["parameter"] < 1e-6) for d in j["diagnosis"]] == [("gmo-central-fd", True, True)]' |
  grep -q True || fail "a central difference at h = 1e-7 s: $(json "$tmp/cfd7.json" 'j["diagnosis"]')"

# 7. named only when their data can tell (issue 40.4, review R5-01): the GMO rate written 7.09e-5
# (7.09003e-5 stated) at 9 decimals is that rate as written, explained; at 8 decimals a GMO phase
# fits as well (no listed slip beside it: not explained, both reported, with how far apart their
# runs are); so for the GMO theta0 249.99994 deg at 8 decimals (the phase is the slip); never the
# mu rates and two fitted radii of before
for name in rate9 rate8 th0-8; do case_json "$src/$name.csv" "$name"; done
for name in rate8 th0-8; do case_text "$src/$name.csv" "$name"; done
json "$tmp/rate9.json" 'j["explained"] and [(d["variant"], d["parameter"]) for d in j["diagnosis"]] == [("gmo-rate", 7.09e-5)] and j["equally_fitting"] == []' |
  grep -q True || fail "the GMO rate as written, 9 decimals: $(json "$tmp/rate9.json" 'j["diagnosis"], j["equally_fitting"]')"
for name in rate8 th0-8; do
  json "$tmp/$name.json" 'not j["explained"] and j["residual_rad"] <= j["tolerance_rad"] and [[x["variant"] for x in e] for e in j["equally_fitting"]] == [["gmo-phase"]] and 0 < j["told_apart_by_rad"] and "cannot tell them apart" in "".join(open(sys.argv[1].replace(".json", ".txt")).read().split("\n"))' |
    grep -q True || fail "$name: told apart: $(json "$tmp/$name.json" 'j["diagnosis"], j["equally_fitting"], j["explained"]')"
  json "$tmp/$name.json" 'not {d["variant"] for d in j["diagnosis"]} & {"mu-rates", "mu-rate-lmo", "mu-rate-gmo", "lmo-radius", "gmo-radius"}' |
    grep -q True || fail "$name: slips that are not there: $(json "$tmp/$name.json" 'j["diagnosis"]')"
done
fi

[ "$fails" -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "defects: all checks passed"
