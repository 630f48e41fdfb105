"""
Halving Young's modulus: a small sweep
======================================

The paper's fifth claim (docs/model.md sec. 10, claim 5): a softer disk vibrates more but at the
same forced pitch. :func:`eulerdisk.sweep` runs the pseudosteady case for three moduli (here in
this process, ``workers=0``) and returns one :class:`xarray.Dataset` with a ``case`` dimension on
a common time grid.
"""

import matplotlib.pyplot as plt

import eulerdisk

E = [96.5e9, 193e9, 386e9]
ds = eulerdisk.sweep("pseudosteady", {"disk.youngs_modulus": E}, overrides={"run.t_end": 3.0},
                     dt=0.002, workers=0)
print(ds["status"].values)

R = 0.5  # the preset's radius [m]
fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
for i, e in enumerate(E):
    w = ds["w1"].isel(case=i)
    ax.plot(ds["t"], w / R, lw=0.8, label=f"E = {e / 1e9:g} GPa")
ax.set_xlabel("t [s]")
ax.set_ylabel("w1 / R")
ax.legend()
plt.show()
