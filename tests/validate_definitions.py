#!/usr/bin/env python3
"""Every key of `marsatt validate --json` held to its definition (docs/validate.md, "Output"),
written out here from the definitions and not from marsatt's code, on every document a test made:

    validate_definitions.py FILE.json...     exit 1 naming each file and definition that fails

Documents without a "verdict" (other commands' JSON in the same directory) are skipped. The keys
are read from one document each; how each relates to the others is the definition:
the tolerance from its parts, the verdict from the tolerance, `explained` from the residual,
the intervals' maxima from the overall ones, the unexplained intervals from the residuals.
"""
import json
import math
import sys

# the slips validate knows (docs/validate.md's table), no-mrp-switch found from the sets
SLIPS = {
    "mu-rates", "mu-rate-lmo", "mu-rate-gmo", "stagewise-control", "stagewise-mode-per-stage", "control-period",
    "gmo-backward-fd", "gmo-forward-fd", "gmo-central-fd", "gmo-dr-reversed", "rate-frame", "mrp-switch-in-stages",
    "gains-rounded", "segment-handoff", "mrp-subtraction", "rk4-step", "reference-offset",
    # the stated constants as written (issue 40.5)
    "lmo-radius", "lmo-rate", "lmo-raan", "lmo-inclination", "lmo-theta0", "gmo-radius", "gmo-rate",
    "gmo-inclination", "gmo-theta0", "gain-k", "gain-p", "inertia-11", "inertia-22", "inertia-33",
    "no-mrp-switch",
}
# what a rate as written is told from (never searched, never a diagnosis): an orbit's theta0 moved
ALTERNATIVES = SLIPS | {"lmo-phase", "gmo-phase"}
READINGS = {"vee", "upper", "lower", "inertial"}


def check(j):
    """The definitions j fails, as lines."""
    bad = []

    def need(cond, what):
        if not cond:
            bad.append(what)

    tol, q = j["tolerance_rad"], j["sigma_resolution"]
    modelling = j["verdict"] == "modelling"
    need(j["verdict"] in ("consistent", "modelling", "inconclusive"), "verdict is one of three")
    # the tolerance: roundoff, their data's resolution (12 sqrt(3) q), a thousandth of RK4's truncation
    need(j["digits_rad"] == 3.0 * 4.0 * math.sqrt(3.0) * q, "digits_rad = 12 sqrt(3) sigma_resolution")
    need(tol == max(2e-12, j["digits_rad"], 1e-3 * j["truncation_error_rad"]), "tolerance_rad = max(2e-12, digits, 1e-3 truncation)")
    need(j["resolution_from"] in ("exact", "printed digits", "float32", "noise"), "resolution_from is one of four")
    need((q == 0.0) == (j["resolution_from"] == "exact"), "sigma_resolution is 0 exactly when exact")
    need(j["attitude_columns"] in ("sigma_BN", "beta_BN"), "attitude_columns")
    need(j["dt_s"] > 0.0, "dt_s > 0")
    # the MRP sets
    m = j["mrp_set"]
    need(m["convention"] in ("short", "shadow-after-crossing", "threshold", "never"), "mrp_set.convention")
    need((m["samples_off_short"] == 0) == (m["convention"] == "short"), "short exactly when no sample is off it")
    need((m["first_off_short_s"] is None) == (m["samples_off_short"] == 0), "first_off_short_s with samples off")
    need(m["largest_excess"] >= 0.0 and (m["samples_off_short"] > 0 or m["largest_excess"] == 0.0), "largest_excess")
    need((m["threshold"] is not None) == (m["convention"] == "threshold"), "threshold only for the threshold convention")
    need(m["threshold"] is None or m["threshold"] == m["largest_excess"], "threshold = the largest excess seen")
    need(m["convention"] != "never" or m["largest_excess"] > 1e-3, "never: a run well beyond 1")
    # the rates: all or none, and the verdict covers them
    rates = [j["max_rate_error_rad_s"], j["rate_rk4_difference_rad_s"], j["rate_tolerance_rad_s"]]
    need(all(x is None for x in rates) or all(x is not None for x in rates), "rate keys all or none")
    rates_beyond = rates[1] is not None and rates[1] > rates[2]
    need(rates[2] is None or rates[2] >= 2e-12, "rate_tolerance_rad_s at least roundoff's 2e-12 rad/s")
    # the verdict from the tolerance
    within = j["rk4_difference_rad"] <= tol
    if j["verdict"] == "consistent":
        need(within and j["digits_rad"] < j["truncation_error_rad"], "consistent: within the tolerance, digits below truncation")
        need(m["convention"] != "never" and not rates_beyond, "consistent: switching sets, rates within theirs")
    if j["verdict"] == "inconclusive":
        need(within and j["digits_rad"] >= j["truncation_error_rad"], "inconclusive: within, digits not below truncation")
    if modelling:
        need(not within or m["convention"] == "never" or j["rate_reading"] is not None or rates[1] is not None,
             "modelling: beyond the tolerance, never switching, or the rates")
    need(j["rate_reading"] in (None, "degrees", "zero"), "rate_reading")
    need(j["rate_reading"] is None or (modelling and within), "rate_reading only where the attitudes agree")
    # the intervals: contiguous, maxima null where no samples, the overall maxima among them
    iv = j["intervals"]
    need(all(a["t1"] == b["t0"] for a, b in zip(iv, iv[1:])) and all(x["t0"] < x["t1"] for x in iv), "intervals contiguous")
    held = [x for x in iv if x["samples"] > 0]
    for x in iv:
        empty = x["samples"] == 0
        need(all((x[k] is None) == empty for k in ("max_attitude_error_rad", "max_at_s", "max_rk4_difference_rad")),
             "interval maxima null exactly where it has no samples")
        need(x["max_residual_rad"] is None or not empty, "no residual in an interval without samples")
        need(x["max_at_s"] is None or x["t0"] <= x["max_at_s"] <= x["t1"], "an interval's max_at_s inside it")
    if held:
        need(j["max_attitude_error_rad"] == max(x["max_attitude_error_rad"] for x in held), "max_attitude_error_rad = max over the intervals")
        need(j["rk4_difference_rad"] == max(x["max_rk4_difference_rad"] for x in held), "rk4_difference_rad = max over the intervals")
        worst = [x for x in held if x["max_attitude_error_rad"] == j["max_attitude_error_rad"]]
        need(any(x["max_at_s"] == j["max_at_s"] for x in worst), "max_at_s: the time of the largest interval maximum")
    first = next((k + 1 for k, x in enumerate(iv) if x["samples"] > 0 and x["max_rk4_difference_rad"] > tol), None)
    need(j["first_interval"] == (first if modelling else None), "first_interval: the first beyond the tolerance from RK4")
    # the diagnosis
    d = j["diagnosis"]
    need(all(x["variant"] in SLIPS for x in d), "diagnosis: known slips")
    need(len({x["variant"] for x in d}) == len(d), "diagnosis: each slip once")
    need(all(x.get("reading") in (None, *READINGS) for x in d), "diagnosis: readings")
    need(all(("rerun" in x) == (x["variant"] == "no-mrp-switch") for x in d), "rerun only for no-mrp-switch")
    need(j["best_variant"] == (d[0]["variant"] if d else None), "best_variant: the first of the diagnosis")
    need(d == [] or modelling, "a diagnosis only for modelling")
    res = j["residual_rad"]
    need((res is None) == (not modelling), "residual_rad only for modelling")
    eq = j["equally_fitting"]
    need(j["explained"] == (modelling and d != [] and res <= tol and eq == []),
         "explained: slips named, the residual within the tolerance, no other set fitting as well")
    # equally_fitting: other sets, each of known slips (or a moved theta0), only beside a diagnosis
    # within the tolerance; told_apart_by_rad with them (the largest difference of the two runs)
    need(all(isinstance(e, list) and e and all(x["variant"] in ALTERNATIVES for x in e) for e in eq), "equally_fitting: sets of known slips")
    need(eq == [] or (d != [] and res <= tol), "equally_fitting only beside a diagnosis within the tolerance")
    need((j["told_apart_by_rad"] is None) == (eq == []), "told_apart_by_rad exactly with equally_fitting")
    need(all(e != [{k: x[k] for k in ("variant", "parameter", "detail")} for x in d] for e in eq), "equally_fitting: not the diagnosis itself")
    with_res = [x for x in held if x["max_residual_rad"] is not None]
    if d and with_res:
        need(res == max(x["max_residual_rad"] for x in with_res), "residual_rad = max over the intervals' residuals")
    if modelling:
        by = "max_residual_rad" if d and with_res else "max_rk4_difference_rad"
        want = [k + 1 for k, x in enumerate(iv) if x["samples"] > 0 and x[by] > tol]
        need(j["unexplained_intervals"] == want, f"unexplained_intervals: the intervals beyond the tolerance ({by})")
        for x in d:
            for k in x["explains_intervals"]:
                need(1 <= k <= len(iv) and iv[k - 1]["samples"] > 0 and iv[k - 1]["max_residual_rad"] <= tol,
                     "an explained interval is within the tolerance after the slips")
    else:
        need(j["unexplained_intervals"] is None, "unexplained_intervals null unless modelling")
    # each slip alone
    v, p = j["variants"], j["variant_parameters"]
    need(set(v) <= SLIPS and set(p) <= set(v), "variants: known slips, parameters of those tried")
    need(all(x is None or x >= 0.0 for x in v.values()), "variants: differences >= 0 or null")
    need(all(v[k] is not None for k in p), "variant_parameters only for a slip that fits")
    need(v == {} or modelling, "variants only for modelling")
    return bad


def main(paths):
    fails = 0
    for path in paths:
        try:
            j = json.load(open(path))
        except (OSError, ValueError):
            continue
        if not isinstance(j, dict) or "verdict" not in j:
            continue
        for what in check(j):
            print(f"FAIL: {path}: {what}")
            fails += 1
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
