"""A work-precision study of the Mars mission in a dozen lines of user code.

    PYTHONPATH=build/python python3 examples/accuracy_study.py [out.png]

Each integrator runs the built-in 6500 s mission at several steps or tolerances; the error is the
largest principal angle from a converged run (erk fehlberg8 at h = 1/8 s), the cost the number of
right-hand-side evaluations.
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import marsatt

def error(run, truth):  # the largest principal angle from the converged run [rad]
    return max(marsatt.attitude_difference(run.sigma_BN, truth.sigma_BN).max(), 1e-16)

truth = marsatt.run(integrator="erk", method="fehlberg8", dt=0.125)
studies = {"rk4": [dict(dt=dt) for dt in (1.0, 0.5, 0.25, 0.125)],
           "erk dopri5": [dict(integrator="erk", method="dopri5", dt=dt) for dt in (1.0, 0.5, 0.25)],
           "erk verner6": [dict(integrator="erk", method="verner6", dt=dt) for dt in (1.0, 0.5, 0.25)],
           "arkode dopri5": [dict(integrator="arkode", rtol=r) for r in (1e-8, 1e-10, 1e-12)],
           "cvode adams": [dict(integrator="cvode", rtol=r) for r in (1e-8, 1e-10, 1e-12)]}
for name, runs in studies.items():
    results = [marsatt.run(**options) for options in runs]
    plt.loglog([r.statistics["rhs_evals"] for r in results], [error(r, truth) for r in results],
               "o-", label=name)
plt.xlabel("RHS evaluations, 6500 s mission")
plt.ylabel("max attitude error [rad]")
plt.title("marsatt: work-precision on the sampled-control Mars mission")
plt.grid(True, which="both", alpha=0.3)
plt.legend()
plt.savefig(sys.argv[1] if len(sys.argv) > 1 else "accuracy_study.png", dpi=110)
