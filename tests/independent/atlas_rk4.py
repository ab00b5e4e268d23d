#!/usr/bin/env python3
"""The accuracy atlas's rk4 figures recomputed independently: NumPy only, no marsatt code.

For each case of study_accuracy_atlas --quick (its atlas_rk4_cases.csv: the body, the initial
state, the step), RK4 with the MRP switch after each step, 100 steps, against a truth of its own:
the same RK4 at a sixteenth of the step (its error 16^4 = 65536 times smaller). The attitude
error is the principal angle of the relative quaternion, 2 atan2(|q_v|, |q_0|), accurate for small
angles. Then the 3-sigma (the 99.73rd percentile, nearest rank) per step size, against the atlas's
atlas_by_step.csv.

    atlas_rk4.py DIR    (the --out directory of study_accuracy_atlas --quick)
"""
import csv
import math
import sys

import numpy as np


def rates(sigma, omega, inertia, inertia_inv):
    """x_dot of the torque-free rigid body with MRP kinematics, for N cases at once."""
    s2 = np.sum(sigma * sigma, axis=1, keepdims=True)
    sdot = 0.25 * ((1.0 - s2) * omega + 2.0 * np.cross(sigma, omega) + 2.0 * np.sum(sigma * omega, axis=1, keepdims=True) * sigma)
    h = np.einsum("nij,nj->ni", inertia, omega)
    wdot = np.einsum("nij,nj->ni", inertia_inv, -np.cross(omega, h))
    return sdot, wdot


def rk4(sigma, omega, inertia, inertia_inv, h, steps):
    for _ in range(steps):
        k1 = rates(sigma, omega, inertia, inertia_inv)
        k2 = rates(sigma + 0.5 * h * k1[0], omega + 0.5 * h * k1[1], inertia, inertia_inv)
        k3 = rates(sigma + 0.5 * h * k2[0], omega + 0.5 * h * k2[1], inertia, inertia_inv)
        k4 = rates(sigma + h * k3[0], omega + h * k3[1], inertia, inertia_inv)
        sigma = sigma + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        omega = omega + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        s2 = np.sum(sigma * sigma, axis=1, keepdims=True)
        sigma = np.where(s2 > 1.0, -sigma / s2, sigma)  # the shadow set beyond |sigma| = 1
    return sigma


def quaternion(sigma):
    s2 = np.sum(sigma * sigma, axis=1, keepdims=True)
    return np.hstack([(1.0 - s2) / (1.0 + s2), 2.0 * sigma / (1.0 + s2)])


def angle_deg(sigma_a, sigma_b):
    """Principal angle of the rotation from b to a: q_a * conj(q_b)."""
    a, b = quaternion(sigma_a), quaternion(sigma_b)
    q0 = np.sum(a * b, axis=1)
    qv = -a[:, :1] * b[:, 1:] + b[:, :1] * a[:, 1:] - np.cross(a[:, 1:], b[:, 1:])
    return np.degrees(2.0 * np.arctan2(np.linalg.norm(qv, axis=1), np.abs(q0)))


def main():
    out = sys.argv[1]
    rows = list(csv.DictReader(open(f"{out}/atlas_rk4_cases.csv")))
    f = lambda k: np.array([float(r[k]) for r in rows])
    inertia = np.zeros((len(rows), 3, 3))
    for (i, j), k in {(0, 0): "I11", (1, 1): "I22", (2, 2): "I33", (0, 1): "I12", (0, 2): "I13", (1, 2): "I23"}.items():
        inertia[:, i, j] = inertia[:, j, i] = f(k)
    sigma0 = np.stack([f(f"sigma_BN0_{i}") for i in (1, 2, 3)], axis=1)
    omega0 = np.stack([f(f"omega_BN_B0_{i}") for i in (1, 2, 3)], axis=1)
    dt, theirs = f("dt_s"), f("error_deg")
    inv = np.linalg.inv(inertia)
    mine = np.zeros(len(rows))
    for h in sorted(set(dt)):
        k = dt == h
        coarse = rk4(sigma0[k], omega0[k], inertia[k], inv[k], h, 100)
        truth = rk4(sigma0[k], omega0[k], inertia[k], inv[k], h / 16.0, 1600)
        mine[k] = angle_deg(coarse, truth)
    # the truth's own error (1/65536 of the coarse error) and the rounding of 1600 steps (below 1e-11 deg)
    bad = np.abs(mine - theirs) > 1e-3 * mine + 1e-11
    assert not bad.any(), f"{bad.sum()} cases differ, e.g. {np.flatnonzero(bad)[:5]}: {mine[bad][:5]} vs {theirs[bad][:5]}"
    atlas = {float(r["dt_s"]): r for r in csv.DictReader(open(f"{out}/atlas_by_step.csv")) if r["method"] == "rk4"}
    for h in sorted(set(dt)):
        e = np.sort(mine[dt == h])
        three_sigma = e[max(1, math.ceil(0.9973 * len(e))) - 1]
        a = atlas[h]
        assert int(a["cases"]) == len(e), (h, a["cases"], len(e))
        got = float(a["three_sigma_deg"])
        assert abs(got - three_sigma) <= 1e-3 * three_sigma + 1e-11, (h, got, three_sigma)
        print(f"rk4 dt = {h:g} s: 3-sigma {three_sigma:.4g} deg over {len(e)} cases, the atlas says {got:.4g}")
    print(f"atlas rk4: {len(rows)} cases agree with the independent NumPy RK4")


if __name__ == "__main__":
    main()
