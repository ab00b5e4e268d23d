#!/usr/bin/env python3
"""The studies' CSV columns against their definitions, written out here, on the --quick outputs.

  check_columns.py DIR    DIR holds sensitivity_cost.csv and lincov.csv (study_*_quick's --out)
"""
import csv
import math
import os
import sys

d = sys.argv[1]
failures = []


def close(a, b, what):
    if not abs(a - b) <= 1e-12 * max(abs(a), abs(b)):
        failures.append(f"{what}: {a} != {b}")


# sensitivity_cost.csv: ratio = sensitivity_s / plain_run_s, ratio_avx2 = sensitivity_avx2_s / plain_run_s
rows = list(csv.DictReader(open(os.path.join(d, "sensitivity_cost.csv"))))
assert rows, "sensitivity_cost.csv has no rows"
for r in rows:
    p = float(r["plain_run_s"])
    close(float(r["ratio"]), float(r["sensitivity_s"]) / p, r["integrator"] + " ratio")
    close(float(r["ratio_avx2"]), float(r["sensitivity_avx2_s"]) / p, r["integrator"] + " ratio_avx2")
    close(float(r["finite_difference_ratio"]), 29.0, r["integrator"] + " finite_difference_ratio (1 + 2 x 14 runs)")

# lincov.csv: ratio_3sigma = 3 lincov_sigma / (3 mc_sigma); mc_mean_offset_sigmas = (mc_mean - nominal) /
# mc_sigma; resolved = lincov_sigma > 100 integration_error; linear = 1 except a flagged pointing error
rows = list(csv.DictReader(open(os.path.join(d, "lincov.csv"))))
assert rows, "lincov.csv has no rows"
for r in rows:
    what = f"x{r['scale']} t={r['t']} {r['output']}"
    l, m = float(r["lincov_sigma"]), float(r["mc_sigma"])
    if m > 0:
        close(float(r["ratio_3sigma"]), (3 * l) / (3 * m), what + " ratio_3sigma")
        want = (float(r["mc_mean"]) - float(r["nominal"])) / m
        if not abs(float(r["mc_mean_offset_sigmas"]) - want) <= 1e-12 * max(1.0, abs(want)):
            failures.append(f"{what} mc_mean_offset_sigmas: {r['mc_mean_offset_sigmas']} != {want}")
    else:
        if not math.isnan(float(r["ratio_3sigma"])):
            failures.append(what + ": ratio_3sigma without a Monte Carlo spread")
    if int(r["resolved"]) != (1 if l > 100 * float(r["integration_error"]) else 0):
        failures.append(what + ": resolved")
    if r["output"] != "pointing_error_deg" and r["linear"] != "1":
        failures.append(what + ": only the pointing error is flagged")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
