#!/usr/bin/env python3
"""An independent RK4 solution of the capstone mission, written from ../shared/spec/capstone.md
(not from marsatt's code), with the usual slips as options. It writes what a course solution
writes: t, sigma_BN_1..3, omega_BN_B_1..3 every second. tests/validate_test.sh feeds its output
to `marsatt validate` and checks the verdict and the diagnosis against what produced it.

    capstone_rk4.py OUT.csv [--mu-rates | --mu-rate-lmo | --mu-rate-gmo] [--stagewise]
                    [--gmo-fd backward|forward|central --h H --reading vee|upper|lower|antisymmetric|inertial]
                    [--dr-reversed] [--no-switch] [--dt DT] [--final T] [--every-step]
                    [--rate-frame] [--switch-in-stages] [--gains-decimals D] [--segment-handoff]
                    [--mrp-subtraction] [--record-before-switch] [--control-period TC]
                    [--handoff-lead LEAD]
    capstone_rk4.py --many DIR < LIST one solution per line of LIST, "NAME [options]": DIR/NAME.csv
"""
import argparse
import math

import numpy as np

MU, R_MARS = 42828.3, 3396.19
LMO = dict(r=3796.19, rate=0.000884797, raan=20.0, inc=30.0, th0=60.0)
GMO = dict(r=20424.2, rate=0.0000709003, raan=0.0, inc=0.0, th0=250.0)
INERTIA = np.diag([10.0, 5.0, 7.5])
INV_INERTIA = np.linalg.inv(INERTIA)
EYE = np.eye(3)
N3 = np.array([0.0, 0.0, 1.0])
RS_N = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])


def m1(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])


def m3(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


class Orbit:
    def __init__(self, o, mu_rates):
        self.r = o["r"]  # mu_rates: this orbit's rate from sqrt(mu / r^3)
        self.rate = math.sqrt(MU / o["r"] ** 3) if mu_rates else o["rate"]
        self.raan, self.inc, self.th0 = (math.radians(o[k]) for k in ("raan", "inc", "th0"))

    def hn(self, t):
        return m3(self.th0 + self.rate * t) @ m1(self.inc) @ m3(self.raan)

    def rv(self, t):
        hn = self.hn(t)
        return self.r * hn[0], self.r * self.rate * hn[1]


def cross(a, b):  # a x b, written out (numpy.cross costs 60 % of f on 3-vectors)
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def tilde(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def mrp_to_dcm(s):
    s2 = s @ s
    st = tilde(s)
    return np.eye(3) + (8 * st @ st - 4 * (1 - s2) * st) / (1 + s2) ** 2


def dcm_to_mrp(c):  # Shepperd's method, then the short set
    tr = np.trace(c)
    b2 = np.array([1 + tr, 1 + 2 * c[0, 0] - tr, 1 + 2 * c[1, 1] - tr, 1 + 2 * c[2, 2] - tr]) / 4
    i = int(np.argmax(b2))
    b = np.zeros(4)
    b[i] = math.sqrt(b2[i])
    if i == 0:
        b[1], b[2], b[3] = (c[1, 2] - c[2, 1]) / (4 * b[0]), (c[2, 0] - c[0, 2]) / (4 * b[0]), (c[0, 1] - c[1, 0]) / (4 * b[0])
    elif i == 1:
        b[0], b[2], b[3] = (c[1, 2] - c[2, 1]) / (4 * b[1]), (c[0, 1] + c[1, 0]) / (4 * b[1]), (c[2, 0] + c[0, 2]) / (4 * b[1])
    elif i == 2:
        b[0], b[1], b[3] = (c[2, 0] - c[0, 2]) / (4 * b[2]), (c[0, 1] + c[1, 0]) / (4 * b[2]), (c[1, 2] + c[2, 1]) / (4 * b[2])
    else:
        b[0], b[1], b[2] = (c[0, 1] - c[1, 0]) / (4 * b[3]), (c[2, 0] + c[0, 2]) / (4 * b[3]), (c[1, 2] + c[2, 1]) / (4 * b[3])
    if b[0] < 0:
        b = -b
    return b[1:] / (1 + b[0])


class Mission:
    def __init__(self, a):
        self.a = a
        # an orbit radius off in a late digit (20424.29 km for 20424.2 km), the stated rate kept
        self.lmo = Orbit(dict(LMO, r=a.lmo_radius or LMO["r"]), a.mu_rates or a.mu_rate_lmo)
        self.gmo = Orbit(dict(GMO, r=a.gmo_radius or GMO["r"]), a.mu_rates or a.mu_rate_gmo)
        self.P = 2 * 10.0 / 120.0            # the slowest axis decays in 120 s
        self.K = self.P ** 2 / 5.0            # critical damping on the smallest moment
        if a.gains_decimals is not None:     # K = 0.00556, P = 0.16667 at 5
            self.K, self.P = round(self.K, a.gains_decimals), round(self.P, a.gains_decimals)

    def rcn(self, t):
        r_l, _ = self.lmo.rv(t)
        r_g, _ = self.gmo.rv(t)
        dr = (r_l - r_g) if self.a.dr_reversed else (r_g - r_l)
        r1 = -dr / np.linalg.norm(dr)
        r2 = cross(dr, N3) / np.linalg.norm(cross(dr, N3))
        return np.array([r1, r2, cross(r1, r2)])

    def reference(self, mode, t):
        if mode == "sun":
            return RS_N, np.zeros(3)
        if mode == "nadir":
            hn = self.lmo.hn(t)
            return np.diag([-1.0, 1.0, -1.0]) @ hn, self.lmo.rate * hn[2]
        c = self.rcn(t)
        if self.a.gmo_fd is None:
            r_l, v_l = self.lmo.rv(t)
            r_g, v_g = self.gmo.rv(t)
            dr, dv = r_g - r_l, v_g - v_l
            if self.a.dr_reversed:
                dr, dv = -dr, -dv
            w = cross(dr, dv) / (dr @ dr) + (cross(dv, N3) @ c[2]) / np.linalg.norm(cross(dr, N3)) * c[0]
            return c, w
        h = self.a.h
        if self.a.gmo_fd == "forward":
            cdot = (self.rcn(t + h) - c) / h
        elif self.a.gmo_fd == "backward":
            cdot = (c - self.rcn(t - h)) / h
        else:
            cdot = (self.rcn(t + h) - self.rcn(t - h)) / (2 * h)
        if self.a.reading == "inertial":      # the difference left in N: [w~]_N = -[RN]^T d[RN]/dt
            w_n = -c.T @ cdot
            return c, np.array([w_n[2, 1], w_n[0, 2], w_n[1, 0]])
        w_tilde = -cdot @ c.T                 # eq. 19: [w~] in R components
        if self.a.reading == "vee":           # one element each, as [w~] is written
            w_r = np.array([w_tilde[2, 1], w_tilde[0, 2], w_tilde[1, 0]])
        elif self.a.reading == "upper":
            w_r = np.array([-w_tilde[1, 2], w_tilde[0, 2], -w_tilde[0, 1]])
        elif self.a.reading == "lower":
            w_r = np.array([w_tilde[2, 1], -w_tilde[2, 0], w_tilde[1, 0]])
        else:                                 # the antisymmetric part
            a = (w_tilde - w_tilde.T) / 2
            w_r = np.array([a[2, 1], a[0, 2], a[1, 0]])
        return c, c.T @ w_r

    def mode(self, t):
        r_l, _ = self.lmo.rv(t)
        r_g, _ = self.gmo.rv(t)
        if r_l[1] > 0:
            return "sun"
        cos_angle = r_l @ r_g / (np.linalg.norm(r_l) * np.linalg.norm(r_g))
        return "gmo" if cos_angle > math.cos(math.radians(35.0)) else "nadir"

    def torque(self, mode, t, x):
        # (a reference offset: the frames of n control steps ahead, as 1-based indexing does)
        rn, w_rn = self.reference(mode, t + self.a.reference_offset * self.a.control_period)
        bn = mrp_to_dcm(x[:3])
        if self.a.mrp_subtraction:            # the MRP subtraction formula, then the short set
            s1, s2 = x[:3], dcm_to_mrp(rn)
            s_br = ((1 - s2 @ s2) * s1 - (1 - s1 @ s1) * s2 + 2 * cross(s1, s2)) / (1 + (s1 @ s1) * (s2 @ s2) + 2 * s1 @ s2)
            if s_br @ s_br > 1:
                s_br = -s_br / (s_br @ s_br)
        else:
            s_br = dcm_to_mrp(bn @ rn.T)
        if self.a.rate_frame and mode == "gmo":  # N components mapped into B with [B Rc]
            w_br = x[3:] - bn @ rn.T @ w_rn
        else:
            w_br = x[3:] - bn @ w_rn
        return -self.K * s_br - self.P * w_br

    @staticmethod
    def f(x, u):
        s, w = x[:3], x[3:]
        b = (1 - s @ s) * EYE + 2 * tilde(s) + 2 * np.outer(s, s)
        return np.concatenate([0.25 * b @ w, INV_INERTIA @ (-cross(w, INERTIA @ w) + u)])

    def switch(self, s):
        # (a threshold eps: switched beyond |s| = 1 + eps, as real code writes it)
        return -s / (s @ s) if not self.a.no_switch and s @ s > (1 + self.a.switch_threshold) ** 2 else s

    def run(self, out):
        a = self.a
        x = np.concatenate([[0.3, -0.4, 0.5], np.radians([1.0, 1.75, -2.2])])
        tc = a.control_period                 # the torque held over tc, RK4 at dt within it
        per_second = round(1.0 / tc)          # control updates per sample (a sample every second)
        steps = round(tc / a.dt)
        lead = round((a.handoff_lead if a.handoff_lead is not None else tc) / a.dt)  # hand-off: steps back
        starts, mode_before = [x.copy()] * steps, None
        with open(out, "w") as f:
            f.write("t,sigma_BN_1,sigma_BN_2,sigma_BN_3,omega_BN_B_1,omega_BN_B_2,omega_BN_B_3\n")
            last = int(a.final) * per_second
            for c in range(last + 1):
                t = c * tc
                mode = self.mode(t)
                if a.segment_handoff and mode_before is not None and mode != mode_before:
                    x = starts[steps - lead].copy()  # the new mode's segment starts `lead` steps back
                mode_before = mode
                if c % per_second == 0 or a.every_step:
                    f.write(",".join(repr(float(v)) for v in [c // per_second if c % per_second == 0 else t, *x]) + "\n")
                if c == last:
                    break
                if a.record_before_switch:        # the set switched after the sample is written
                    x[:3] = self.switch(x[:3])
                u = self.torque(mode, t, x)       # held over the control period
                for j in range(steps):
                    starts[j] = x.copy()
                    t0 = t + j * a.dt
                    if a.stagewise and a.mode_per_stage:  # the mode of each stage's time (control in f(t, x))
                        g = lambda tt, xx: self.f(xx, self.torque(self.mode(tt), tt, xx))
                    elif a.stagewise:
                        g = lambda tt, xx: self.f(xx, self.torque(mode, tt, xx))
                    else:
                        g = lambda tt, xx: self.f(xx, u)
                    if a.switch_in_stages:        # each stage state switched before its slope
                        st = lambda y: np.concatenate([self.switch(y[:3]), y[3:]])
                    else:
                        st = lambda y: y
                    k1 = g(t0, x)
                    k2 = g(t0 + a.dt / 2, st(x + a.dt / 2 * k1))
                    k3 = g(t0 + a.dt / 2, st(x + a.dt / 2 * k2))
                    k4 = g(t0 + a.dt, st(x + a.dt * k3))
                    x = x + a.dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
                    if not (a.record_before_switch and j + 1 == steps):
                        x[:3] = self.switch(x[:3])
                    if a.every_step and j + 1 < steps:  # the samples between control updates
                        f.write(",".join(repr(float(v)) for v in [t0 + a.dt, *x]) + "\n")

def parser():
    p = argparse.ArgumentParser()
    p.add_argument("out")
    p.add_argument("--mu-rates", action="store_true")
    p.add_argument("--mu-rate-lmo", action="store_true")
    p.add_argument("--mu-rate-gmo", action="store_true")
    p.add_argument("--reading", choices=["vee", "upper", "lower", "antisymmetric", "inertial"], default="vee")
    p.add_argument("--rate-frame", action="store_true")
    p.add_argument("--switch-in-stages", action="store_true")
    p.add_argument("--gains-decimals", type=int)
    p.add_argument("--segment-handoff", action="store_true")
    p.add_argument("--mrp-subtraction", action="store_true")
    p.add_argument("--record-before-switch", action="store_true")
    p.add_argument("--stagewise", action="store_true")
    p.add_argument("--mode-per-stage", action="store_true", help="stagewise: the mode decided at each stage's time")
    p.add_argument("--gmo-fd", choices=["backward", "forward", "central"])
    p.add_argument("--h", type=float, default=0.1)
    p.add_argument("--dr-reversed", action="store_true")
    p.add_argument("--no-switch", action="store_true")
    p.add_argument("--reference-offset", type=int, default=0, help="the reference frames of N control steps ahead")
    p.add_argument("--lmo-radius", type=float, help="the LMO radius [km] (3796.19)")
    p.add_argument("--gmo-radius", type=float, help="the GMO radius [km] (20424.2)")
    p.add_argument("--switch-threshold", type=float, default=0.0, help="switch MRP sets beyond |s| = 1 + EPS")
    p.add_argument("--dt", type=float, default=1.0)
    p.add_argument("--control-period", type=float, default=1.0, help="the torque updated every TC s (1 / TC whole)")
    p.add_argument("--handoff-lead", type=float, help="--segment-handoff from LEAD s back (a multiple of dt; default TC)")
    p.add_argument("--final", type=float, default=6500.0)
    p.add_argument("--every-step", action="store_true", help="write a sample after every RK4 step")
    return p


if __name__ == "__main__":
    import sys
    if sys.argv[1:2] == ["--many"]:  # one solution per line of stdin, "NAME ARGS...": NumPy imported once
        import os
        for line in sys.stdin:
            if line.split():
                name, *args = line.split()
                a = parser().parse_args([os.path.join(sys.argv[2], name + ".csv"), *args])
                Mission(a).run(a.out)
    else:
        a = parser().parse_args()
        Mission(a).run(a.out)
