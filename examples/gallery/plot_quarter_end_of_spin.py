"""
A coin to the end of its spin
=============================

The ``quarter`` preset (a US quarter, 24.26 mm), launched at 20 deg and run until ``theta``
reaches 0.01 deg, here with the paper's rolling contact (``contact.model = "rolling"``). Its
bending mode is some 10^3 times faster than its rolling, so ``solver.method = "auto"``
integrates the rigid motion and gives ``w1`` its quasi-static value. The spin ends in a
finite-time singularity, ``theta ~ (t0 - t)^p`` with ``p = 2`` for a constant dissipative
moment and for the coin's rolling resistance (docs/dissipation.md), while the contact point
whirls ever faster. (The coin is thicker than a thin plate should be, ``c/R = 0.14``: the
package says so with a ``ThinPlateWarning``.)
"""

import matplotlib.pyplot as plt
import numpy as np
from scipy.optimize import curve_fit

import eulerdisk

cfg = eulerdisk.load_preset("quarter").replace({"contact.model": "rolling"})
result = eulerdisk.simulate(cfg)
s = result.summary
print(s["status"], f"at {s['t_final_s']:.3f} s, theta {s['theta_final_deg']:.3g} deg")

# %%
# The singular time ``t0`` lies after the run's end (the run stops at 0.01 deg, not at 0). A
# least-squares fit of ``log theta = a + p log(t0 - t)`` over the last degree gives ``t0`` and
# ``p`` together.

ds = result.dataset
t = ds["t"].values
theta = ds["theta"].values
late = np.degrees(theta) < 1.0


def law(t, a, p, t0):
    return a + p * np.log(np.maximum(t0 - t, 1e-300))


(a, p, t0), _ = curve_fit(law, t[late], np.log(theta[late]), p0=[0.0, 1.0, t[-1] + 0.1], maxfev=20000)
print(f"t0 = {t0:.4f} s ({t0 - t[-1]:.3f} s after the run's end), fitted exponent p = {p:.3f}")

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(8, 3.6), layout="constrained")
ax1.plot(t, np.degrees(theta))
ax1.set_xlabel("t [s]")
ax1.set_ylabel("theta [deg]")
ax2.loglog(t0 - t, theta, label="theta [rad]")
ax2.loglog(t0 - t, np.abs(ds["phi_dot"].values), label="|phi'| [rad/s]")
ax2.loglog(t0 - t[late], theta[late][0] * ((t0 - t[late]) / (t0 - t[late][0])) ** 2, "k--", lw=0.8,
           label="slope 2")
ax2.set_xlabel("t0 - t [s]")
ax2.legend()
plt.show()
