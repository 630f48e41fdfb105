"""
Rigid and deformable disk, side by side
=======================================

The paper's pseudosteady case (docs/model.md sec. 9) over its first two seconds, once with the
bending mode (the default) and once with ``model.rigid = true`` (``w1`` frozen at 0). The
inclination ``theta`` of the two runs is nearly the same; the deformable disk adds the
vibration ``w1`` (plotted as the paper does, ``w1/R`` against ``k t``), which starts at rest
out of its equilibrium sag (docs/model.md sec. 8) and rings at the natural frequency while it is
forced by the rolling.
"""

import matplotlib.pyplot as plt
import numpy as np

import eulerdisk

cfg = eulerdisk.load_preset("pseudosteady").replace({"run.t_end": 2.0})
deformable = eulerdisk.simulate(cfg)
rigid = eulerdisk.simulate(cfg.replace({"model.rigid": True}))
print(deformable)
print(rigid)

# %%
# ``Result.dataset`` is an :class:`xarray.Dataset` on the time coordinate ``t`` [s]; ``k`` is the
# paper's time scale ``sqrt(nu E / (rho c R))`` (docs/model.md sec. 7).

k = cfg.k_per_s
R = cfg.disk.radius
fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5), layout="constrained")
for res, label in ((deformable, "deformable"), (rigid, "rigid")):
    ds = res.dataset
    ax1.plot(k * ds["t"], np.degrees(ds["theta"]), label=label)
ds = deformable.dataset
ax2.plot(k * ds["t"], ds["w1"] / R, lw=0.6)
ax1.set_ylabel("theta [deg]")
ax1.legend()
ax2.set_ylabel("w1 / R")
ax2.set_xlabel("k t")
fig.suptitle("pseudosteady, first 2 s")
plt.show()
