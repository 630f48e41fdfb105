"""Regenerate ``regression.json``: the three presets at a few times, integrated at a tight
tolerance (rtol 1e-13, atol 1e-15), each as the preset is (the exact moment law) and with the
regularised law (key ``<preset>@tanh``: ``dissipation.sgn = "tanh"``, the presets' law before
the exact one became their default; those values are the ones stored since commit 3ea5582).
Run from the repository root:

    .venv/bin/python tests/data/make_regression.py

Only when the model is meant to change; the commit must say why.
"""

import json
from pathlib import Path

import eulerdisk

TIMES = {"pseudosteady": [4.0, 8.0, 16.0], "pseudosteady-soft": [2.0, 4.0, 8.0], "nonsteady": [4.0, 8.0, 16.0]}
VARS = ["theta", "psi_dot", "w1", "normal_force", "friction_force", "contact_x"]
#: the variants of each preset: key suffix -> overrides
VARIANTS = {"": {}, "@tanh": {"dissipation.sgn": "tanh"}}


def config(key: str) -> eulerdisk.Config:
    """The configuration a key of ``regression.json`` names (``<preset>`` or ``<preset>@<variant>``)."""
    name, _, variant = key.partition("@")
    return eulerdisk.load_preset(name).replace(VARIANTS["@" + variant if variant else ""])


def main():
    out = {}
    for name, times in TIMES.items():
        for suffix in VARIANTS:
            cfg = config(name + suffix).replace({"solver.rtol": 1e-13, "solver.atol": 1e-15})
            ds = eulerdisk.simulate(cfg).dataset
            out[name + suffix] = {str(t): {v: float(ds[v].sel(t=t, method="nearest")) for v in VARS} for t in times}
    path = Path(__file__).with_name("regression.json")
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
