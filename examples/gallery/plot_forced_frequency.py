"""
The forced frequency against the contact point's angular velocity
=================================================================

The paper (docs/model.md sec. 10, claim 2) identifies the forced frequency of the vibration with
``psi'``, the angular velocity of the contact point around the rim (``gamma_P = -psi``,
docs/model.md sec. 4). This example runs the whole 16 s pseudosteady case and compares the
instantaneous forced frequency of ``w1`` (:func:`eulerdisk.analysis.spectral.forced_frequency`,
its zero crossings after removing the quasi-static sag and the natural frequency) with
``|psi'| / 2 pi``. Both rise as ``theta`` falls, but the forced frequency is a fixed fraction
of ``|psi'|/2pi`` (about 0.78): it is the nutation of ``theta``, which ``w1`` follows.
"""

import matplotlib.pyplot as plt
import numpy as np

import eulerdisk
from eulerdisk.analysis import spectral

cfg = eulerdisk.load_preset("pseudosteady")
result = eulerdisk.simulate(cfg)
print(result.summary["status"], f"{result.summary['t_final_s']:.2f} s")

t_f, f_forced = spectral.forced_frequency(result, t_start=1.0)
ds = result.dataset
t = ds["t"].values
f_contact = np.abs(ds["psi_dot"].values) / (2 * np.pi)

# %%
# The ratio of the two along the run.

ratio = f_forced / np.interp(t_f, t, f_contact)
print(f"forced / (|psi'|/2pi): median {np.median(ratio):.3f}, range {ratio.min():.3f}-{ratio.max():.3f}")

fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5), layout="constrained")
ax1.plot(t, f_contact, label="|psi'| / 2 pi (contact point)")
ax1.plot(t_f, f_forced, ".", ms=3, label="forced frequency of w1")
ax1.set_ylabel("frequency [Hz]")
ax1.legend()
ax2.plot(t_f, ratio, ".", ms=3)
ax2.set_ylabel("ratio")
ax2.set_xlabel("t [s]")
ax2.set_ylim(0.5, 1.1)
plt.show()
