"""
Halving Young's modulus: a small sweep
======================================

The paper's fifth claim (docs/model.md sec. 10, claim 5): a softer disk vibrates more but at the
same forced pitch. :func:`eulerdisk.sweep` runs the pseudosteady case for three moduli (here in
this process, ``workers=0``) and returns one :class:`xarray.Dataset` with a ``case`` dimension on
a common time grid.
"""

import matplotlib.pyplot as plt
import numpy as np

import eulerdisk
from eulerdisk.analysis import spectral

E = [96.5e9, 193e9, 386e9]
ds = eulerdisk.sweep("pseudosteady", {"disk.youngs_modulus": E}, overrides={"run.t_end": 3.0},
                     dt=0.002, workers=0)
print(ds["status"].values)

# %%
# After the start-up ringing (the first second), the vibration about the mean sag: its
# peak-to-peak amplitude scales as ``1/E`` (a stiffness-controlled forced oscillation), its
# frequency (the largest peak below 20 Hz) stays.

R = 0.5  # the preset's radius [m]
t = ds["t"].values
late = t >= 1.0
fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 5.5), layout="constrained")
for i, e in enumerate(E):
    w = ds["w1"].isel(case=i).values
    vib = w[late] - w[late].mean()
    f, _power = spectral.dominant_frequency(t[late], vib, 0.5, 20.0)
    print(f"E = {e / 1e9:5.1f} GPa: peak-to-peak {np.ptp(vib) / R:.3g} R, frequency {f:.3f} Hz")
    ax1.plot(t, w / R, lw=0.8, label=f"E = {e / 1e9:g} GPa")
    ax2.plot(t[late], vib / R, lw=0.8)
ax1.set_ylabel("w1 / R")
ax1.legend()
ax2.set_ylabel("(w1 - mean) / R, t > 1 s")
ax2.set_xlabel("t [s]")
plt.show()
