"""
The two frequencies of the vibration: a spectrogram
===================================================

The paper's first claim (docs/model.md sec. 10, claim 1): ``w1`` vibrates at a forced frequency
that rises as the disk falls, plus the disk's much higher natural frequency, weak and damped by
``beta``. A short-time spectrum of ``w1`` over 8 s of the pseudosteady case
(:func:`eulerdisk.analysis.spectral.spectrogram`) shows both; the dotted line is the linearised
bending frequency of the rolling disk (:func:`eulerdisk.analysis.linear.linear_modes`, about
84 Hz for the paper's steel disk, docs/model.md sec. 9).
"""

import matplotlib.pyplot as plt
import numpy as np

import eulerdisk
from eulerdisk.analysis import linear, spectral

cfg = eulerdisk.load_preset("pseudosteady").replace({"run.t_end": 8.0})
result = eulerdisk.simulate(cfg)
f_nat = linear.linear_modes(cfg).bending / (2 * np.pi)
print(f"linearised bending frequency: {f_nat:.1f} Hz")

# %%
# The vibration is ``w1`` minus its quasi-static sag under gravity
# (:func:`eulerdisk.analysis.spectral.quasi_static_w1`), which drifts slowly as ``theta`` falls.
# The frequency axis is logarithmic so that the forced frequency (a few Hz) and the natural one
# show together.

ds = result.dataset
vibration = ds["w1"].values - spectral.quasi_static_w1(result)
spec = spectral.spectrogram(ds["t"].values, vibration, window_s=2.0, overlap=0.9)

fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
keep = spec.f > 0
mesh = ax.pcolormesh(spec.t, spec.f[keep], spec.db(floor=1e-7)[keep], shading="auto", cmap="magma")
ax.axhline(f_nat, color="c", ls=":", lw=0.8, alpha=0.7)
ax.annotate(f"linearised bending {f_nat:.1f} Hz", (spec.t[-1], f_nat), xytext=(-5, 4), textcoords="offset points",
            ha="right", color="c", fontsize=8)
ax.set_yscale("log")
ax.set_ylim(1, 150)
ax.set_xlabel("t [s]")
ax.set_ylabel("frequency [Hz]")
fig.colorbar(mesh, label="power [dB]")
plt.show()
