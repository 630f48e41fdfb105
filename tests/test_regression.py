"""Regression of the three presets at a few times against ``data/regression.json``
(tight-tolerance reference, ``data/make_regression.py``): each preset as it is (the exact
moment law) and with the regularised law (``<preset>@tanh``, the values stored before the
exact law became the presets' default, unchanged since).

Tolerances from the convergence study (default rtol 1e-10 against rtol 1e-13 over the
whole runs, max abs difference observed -> tolerance, a margin of 10-30):
regularised law: theta 1.4e-12 rad (3.6e-10 in a stretch of the nonsteady run) -> 1e-8 rad;
psi_dot 3e-9 rad/s -> 1e-7; w1 5e-13 m -> 1e-10 m; normal force 3.3e-4 N -> 1e-2 N;
friction 1.1e-4 N -> 1e-2 N; contact_x 1.5e-10 m -> 1e-8 m.  Exact law, the same tolerances
hold with margins of 23 or more: theta 3.4e-12 rad, psi_dot 1.7e-9 rad/s, w1 4.3e-12 m,
normal force 6.9e-6 N, friction 2.5e-6 N, contact_x 3.6e-11 m.  A real change of the model
moves these by orders of magnitude more (e.g. theta(16 s) moves 4e-6 rad when the sgn
width goes from 1e-5 to 1e-6; the exact law's values differ from the regularised ones by up
to 1.4e-6 rad in theta and 0.14 N in the friction).
"""

import json
from pathlib import Path

import pytest

import eulerdisk

VARIANTS = {"": {}, "tanh": {"dissipation.sgn": "tanh"}}
REF = json.loads((Path(__file__).parent / "data" / "regression.json").read_text())
TOL = {"theta": 1e-8, "psi_dot": 1e-7, "w1": 1e-10, "normal_force": 1e-2, "friction_force": 1e-2,
       "contact_x": 1e-8}


@pytest.mark.parametrize("preset", sorted(REF))
def test_preset_regression(preset):
    name, _, variant = preset.partition("@")
    ds = eulerdisk.simulate(eulerdisk.load_preset(name).replace(VARIANTS[variant])).dataset
    for t, values in REF[preset].items():
        for var, ref in values.items():
            got = float(ds[var].sel(t=float(t), method="nearest"))
            assert abs(got - ref) <= TOL[var], (preset, t, var, got, ref)
