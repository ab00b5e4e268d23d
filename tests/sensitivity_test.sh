#!/usr/bin/env bash
# End-to-end tests of `marsatt sensitivity` and `marsatt sweep --lincov`: the Jacobian against
# central differences of the CLI's own runs, every JSON key and CSV column against its
# definition written out here, and one clear line for what cannot be differentiated.
#   sensitivity_test.sh MARSATT
set -uo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/lib.sh
source "$(dirname "$0")/lib.sh"

# 1. The checkpoints: the last recorded sample of each mode interval of `marsatt run`, and the
#    run's last sample; their values are that run's (the dual's values: double's to rounding).
"$bin" sensitivity --json > "$tmp/s.json" || fail "sensitivity --json"
"$bin" run --quiet --out "$tmp/run.csv" || fail "run --out"
python3 - "$tmp/s.json" "$tmp/run.csv" <<'PY' || fail "the checkpoints are not the run's interval ends and values"
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
ends = [r for r, nxt in zip(rows, rows[1:] + [None]) if nxt is None or nxt["mode"] != r["mode"]]
assert len(j["inputs"]) == 14 and len(j["outputs"]) == 13, "14 inputs, 13 outputs"
assert [c["t"] for c in j["checkpoints"]] == [float(r["t"]) for r in ends], "checkpoint times"
assert [c["mode"] for c in j["checkpoints"]] == [r["mode"] for r in ends], "checkpoint modes"
assert [c["final"] for c in j["checkpoints"]] == [False] * (len(ends) - 1) + [True]
for c, r in zip(j["checkpoints"], ends):
    for name, v in zip([o["name"] for o in j["outputs"]], c["value"]):
        assert abs(v - float(r[name])) <= 1e-10 * (1 + abs(float(r[name]))), (c["t"], name, v, r[name])
    assert len(c["jacobian"]) == 13 and all(len(row) == 14 for row in c["jacobian"])
PY

# 2. The derivatives against central differences of the CLI's runs, with inputs changed in a
#    scenario file: omega_BN_B0_1 by +-h deg/s (the input is in rad/s), K by a factor 1 +- h.
"$bin" scenario > "$tmp/base.toml"
K=$(json "$tmp/s.json" 'repr(j["gains"]["K"])')
P=$(json "$tmp/s.json" 'repr(j["gains"]["P"])')
scenario() {  # FILE OMEGA1_DEG_S K
  python3 - "$tmp/base.toml" "$1" "$2" "$3" "$P" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
text = re.sub(r"(?m)^omega_BN_B0_deg_s = \[[^]]*\]", "omega_BN_B0_deg_s = [%s, 1.75, -2.2]" % sys.argv[3], text)
text = re.sub(r"(?m)^\[control\]$", "[control]\nK = %s\nP = %s" % (sys.argv[4], sys.argv[5]), text)
open(sys.argv[2], "w").write(text)
PY
}
h=2e-5
for sign in plus minus; do
  s=$([ $sign = plus ] && echo 1 || echo -1)
  scenario "$tmp/w_$sign.toml" "$(python3 -c "print(repr(1.0 + $s * $h))")" "$K"
  scenario "$tmp/k_$sign.toml" 1.0 "$(python3 -c "print(repr($K * (1 + $s * $h)))")"
  for f in w k; do "$bin" sensitivity "$tmp/${f}_$sign.toml" --json > "$tmp/${f}_$sign.json" || fail "sensitivity $f $sign"; done
done
grep -q "^K = " "$tmp/w_plus.toml" || fail "the scenario edit did not set K"
python3 - "$tmp" "$h" <<'PY' || fail "the Jacobian disagrees with central differences of the CLI's runs"
import json, math, sys
d, h = sys.argv[1], float(sys.argv[2])
J = json.load(open(d + "/s.json"))
ins = [i["name"] for i in J["inputs"]]
for f, col, step in (("w", "omega_BN_B0_1", math.radians(h)), ("k", "K_rel", h)):
    p, m = (json.load(open("%s/%s_%s.json" % (d, f, s))) for s in ("plus", "minus"))
    for c, cp, cm in zip(J["checkpoints"], p["checkpoints"], m["checkpoints"]):
        for i in range(13):
            fd = (cp["value"][i] - cm["value"][i]) / (2 * step)
            exact = c["jacobian"][i][ins.index(col)]
            # central differences: O(h^2) truncation (relative ~1e-7 at h = 2e-5 of a unit-scale
            # input) and rounding ~1e-16 |value| / step
            tol = 1e-5 * abs(exact) + 1e-12 * (1 + abs(c["value"][i])) / step
            assert abs(fd - exact) <= tol, (col, c["t"], i, fd, exact, tol)
PY

# 3. --out: one row per checkpoint and output, the JSON's numbers
"$bin" sensitivity --out "$tmp/s.csv" > /dev/null || fail "sensitivity --out"
python3 - "$tmp/s.json" "$tmp/s.csv" <<'PY' || fail "the CSV is not the JSON's table"
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.reader(open(sys.argv[2])))
assert rows[0] == ["t", "mode", "output", "value"] + ["d_" + i["name"] for i in j["inputs"]], rows[0]
assert len(rows) == 1 + 13 * len(j["checkpoints"])
for k, c in enumerate(j["checkpoints"]):
    for i, o in enumerate(j["outputs"]):
        r = rows[1 + 13 * k + i]
        assert float(r[0]) == c["t"] and r[1] == c["mode"] and r[2] == o["name"] and float(r[3]) == c["value"][i]
        assert [float(x) for x in r[4:]] == c["jacobian"][i]
PY

# 4. sweep --lincov: each output's sigma is sqrt(sum_j (J_ij s_j)^2) with the spec's sigmas in the
#    inputs' units, the shares are each term over their sum, and the Monte Carlo's sigma is the
#    sample standard deviation (n - 1) of its cases (the final pointing error: sweep --out's column).
cat > "$tmp/spec.toml" <<'TOML'
[simulation]
final_time_s = 4100.0
[sweep]
cases = 60
seed = 5
[sweep.dispersion]
sigma_BN0_sigma_deg = 1.0
omega_BN_B0_sigma_deg_s = [0.05, 0.02, 0.03]
inertia_rel_sigma = 0.01
inertia_misalignment_sigma_deg = 0.1
gains_rel_sigma = 0.01
TOML
python3 -c "
import re; t = open('$tmp/base.toml').read()
open('$tmp/short.toml', 'w').write(re.sub(r'(?m)^final_time_s = .*', 'final_time_s = 4100.0', t))"
"$bin" sweep "$tmp/spec.toml" --lincov --json --quiet > "$tmp/lc.json" || fail "sweep --lincov --json"
"$bin" sweep "$tmp/spec.toml" --out "$tmp/cases.csv" --quiet || fail "sweep --out"
"$bin" sensitivity "$tmp/short.toml" --json > "$tmp/short.json" || fail "sensitivity of the spec's scenario"
python3 - "$tmp/lc.json" "$tmp/short.json" "$tmp/cases.csv" <<'PY' || fail "lincov's numbers do not follow their definitions"
import csv, json, math, statistics, sys
L = json.load(open(sys.argv[1]))
S = json.load(open(sys.argv[2]))
cases = list(csv.DictReader(l for l in open(sys.argv[3]) if not l.startswith("#")))  # the provenance first
assert len(L["points"]) == 1
pt = L["points"][0]
r = math.radians
sig = [r(1.0)] * 3 + [r(0.05), r(0.02), r(0.03)] + [0.01] * 3 + [r(0.1)] * 3 + [0.01, 0.01]
names = [i["name"] for i in S["inputs"]]
for k, name in enumerate(names):
    assert abs(pt["input_sigma"][name] - sig[k]) <= 1e-15 * sig[k], name
assert len(pt["checkpoints"]) == len(S["checkpoints"])
for c, s in zip(pt["checkpoints"], S["checkpoints"]):
    assert c["t"] == s["t"]
    for i, o in enumerate(S["outputs"]):
        terms = [(s["jacobian"][i][k] * sig[k]) ** 2 for k in range(14)]
        out = c["outputs"][o["name"]]
        want = math.sqrt(sum(terms))
        assert abs(out["lincov_sigma"] - want) <= 1e-12 * want + 1e-300, (o["name"], out["lincov_sigma"], want)
        assert abs(out["lincov_3sigma"] - 3 * want) <= 3e-12 * want + 1e-300
        if sum(terms) > 0:
            for k, n in enumerate(names):
                assert abs(out["variance_share"][n] - terms[k] / sum(terms)) <= 1e-12, (o["name"], n)
    # pointing_error_linear: sigma_BR's spread across its nominal direction, from its covariance
    # C = J diag(s^2) J^T, below a tenth of its nominal size
    J = [s["jacobian"][6 + a] for a in range(3)]
    C = [[sum(J[a][k] * J[b][k] * sig[k] ** 2 for k in range(14)) for b in range(3)] for a in range(3)]
    nom = s["value"][6:9]
    size = math.sqrt(sum(x * x for x in nom))
    n = [x / size for x in nom]
    across = math.sqrt(max(0.0, sum(C[a][a] for a in range(3)) - sum(n[a] * C[a][b] * n[b] for a in range(3) for b in range(3))))
    assert c["pointing_error_linear"] == (across < 0.1 * size), (c["t"], across, size)
final = pt["checkpoints"][-1]["outputs"]["pointing_error_deg"]
pe = [float(x["final_pointing_error_deg"]) for x in cases]
assert abs(final["mc_sigma"] - statistics.stdev(pe)) <= 1e-9 * statistics.stdev(pe), (final["mc_sigma"], statistics.stdev(pe))
assert abs(final["mc_mean"] - statistics.fmean(pe)) <= 1e-12 * abs(statistics.fmean(pe))
# mc_mean_offset_sigmas = (mc_mean - nominal) / mc_sigma, wherever the Monte Carlo has a spread
seen = 0
for c in pt["checkpoints"]:
    for name, out in c["outputs"].items():
        if out["mc_sigma"] > 0:
            want = (out["mc_mean"] - out["nominal"]) / out["mc_sigma"]
            assert abs(out["mc_mean_offset_sigmas"] - want) <= 1e-12 * max(1.0, abs(want)), (name, out["mc_mean_offset_sigmas"], want)
            seen += 1
        else:
            assert "mc_mean_offset_sigmas" not in out, name
assert seen > 0
PY
"$bin" sweep "$tmp/spec.toml" --lincov > "$tmp/lc.txt" 2> /dev/null || fail "sweep --lincov"
grep -q "LC/MC" "$tmp/lc.txt" || fail "the LinCov table has no LinCov/MC ratio column"
grep -q "LC/MC   bias" "$tmp/lc.txt" || fail "the LinCov table has no bias column"
grep -q "^LinCov .* s on 1 thread; Monte Carlo .* s on" "$tmp/lc.txt" || fail "the LinCov table lacks its times"

# 5. What cannot be differentiated or linearised: one line, exit 2
expect_rc=2
expect_error "arkode" "sensitivity: integrator.kind: sensitivities are taken through rk4, erk, splitting (lp2, lp4) and cvode" \
  sensitivity --integrator arkode
expect_error "splitting exact" "exact's Euler-Poinsot flow" sensitivity --integrator splitting --method exact
expect_error "splitting, continuous control" "splitting takes sampled control only" \
  sensitivity --integrator splitting --control continuous
# validate's slips change the run, and the dual loop does not take them: refused, never ignored
printf '[control]\nreference_offset_steps = 1\n' > "$tmp/offset.toml"
expect_error "a reference offset" "control.reference_offset_steps: sensitivities are not taken through validate's slips" \
  sensitivity "$tmp/offset.toml"
printf '[control]\ntiming = "stagewise"\nstage_mode = "stage"\n' > "$tmp/per_stage.toml"
expect_error "the mode per stage" "control.stage_mode: sensitivities are not taken through validate's slips" \
  sensitivity "$tmp/per_stage.toml"
# a run that cannot be differentiated where it goes: exit 1 (a failed run), with its one line
expect_rc=1 expect_error "cvode, continuous control, past 180 degrees" "the tracking error passes 180 degrees at t = 4379" \
  sensitivity --integrator cvode --control continuous
sed 's/^sigma_BN0_sigma_deg = 1.0/sigma_BN0 = "uniform"/' "$tmp/spec.toml" > "$tmp/uniform.toml"
expect_error "uniform attitude" "lincov: sweep.dispersion.sigma_BN0: a uniformly random attitude is not a linear neighbourhood" \
  sweep "$tmp/uniform.toml" --lincov --quiet
sed 's/^inertia_rel_sigma = 0.01/inertia_rel_uniform = 0.01/' "$tmp/spec.toml" > "$tmp/uniform2.toml"
expect_error "uniform law" "inertia_rel_uniform: a uniform law is not a linear neighbourhood" \
  sweep "$tmp/uniform2.toml" --lincov --quiet
expect_error "--json alone" "sweep: --json applies with --lincov only" sweep "$tmp/spec.toml" --json
expect_error "--lincov with --out" "takes no --out" sweep "$tmp/spec.toml" --lincov --out "$tmp/out.csv"

# 9. The inputs' labels say which way each turns, and inertia_rel_k names its moment and axis:
#    the moment about the principal axis nearest b_k, in the body axes' order, so a vanishing
#    product of inertia keeps (I11, I22, I33) (review turn 4, item 8). Written out here: the
#    moments and axes rebuild [I] (sum m_k a_k a_k^T), each a_k is a unit eigenvector, and its
#    largest component is along b_k.
for prod in 1e-12 0.8; do
  half=$(python3 -c "print($prod / 2)")
  printf '[spacecraft]\ninertia_kg_m2 = [[10.0, %s, 0.0], [%s, 5.0, %s], [0.0, %s, 7.5]]\n[simulation]\nfinal_time_s = 20.0\n' \
    "$prod" "$prod" "$half" "$half" > "$tmp/tilt.toml"
  "$bin" sensitivity "$tmp/tilt.toml" --json > "$tmp/tilt.json" || fail "sensitivity of a tilted body ($prod)"
  python3 - "$tmp/tilt.json" "$prod" <<'PY' || fail "inertia_rel_k's moment and axis ($prod)"
import json, sys
j = json.load(open(sys.argv[1])); prod = float(sys.argv[2])
I = [[10.0, prod, 0.0], [prod, 5.0, prod / 2], [0.0, prod / 2, 7.5]]
ins = {i["name"]: i for i in j["inputs"]}
for k in (1, 2, 3):
    assert "the body turned by -theta_BN0_%d about b%d" % (k, k) in ins["theta_BN0_%d" % k]["what"], ins["theta_BN0_%d" % k]
    assert "the principal axes turned by +misalignment_%d about b%d" % (k, k) in ins["misalignment_%d" % k]["what"]
    assert "principal axis nearest b%d" % k in ins["inertia_rel_%d" % k]["what"]
m = [ins["inertia_rel_%d" % k]["moment_kg_m2"] for k in (1, 2, 3)]
a = [ins["inertia_rel_%d" % k]["axis_B"] for k in (1, 2, 3)]
for k in range(3):
    assert abs(sum(x * x for x in a[k]) - 1) < 1e-12, a[k]
    assert max(range(3), key=lambda r: abs(a[k][r])) == k and a[k][k] > 0, (k, a[k])
    for r in range(3):  # [I] a_k = m_k a_k
        assert abs(sum(I[r][c] * a[k][c] for c in range(3)) - m[k] * a[k][r]) < 1e-12 * 10, (k, r)
for r in range(3):
    for c in range(3):
        assert abs(sum(m[k] * a[k][r] * a[k][c] for k in range(3)) - I[r][c]) < 1e-12 * 10, (r, c)
if prod < 1e-9:  # a vanishing product: the diagonal's order, not the eigen solver's ascending one
    assert all(abs(x - y) < 1e-9 for x, y in zip(m, (10.0, 5.0, 7.5))), m
PY
done
"$bin" sensitivity "$tmp/tilt.toml" | grep -q "^  I_2: the principal moment .* kg m^2 about (.*) in B, times (1 + I_2)$" ||
  fail "the text report does not name I_2's moment and axis"

[ "$fails" -eq 0 ] && echo "sensitivity tests passed"
exit $((fails > 0))
