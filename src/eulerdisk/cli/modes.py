"""``eulerdisk modes``: the disk's natural frequencies.

Two lists for the config's disk: the free circular plate's bending modes (Kirchhoff, the roots of
the free-edge frequency equation: :mod:`eulerdisk.plate`), and the frequencies of the model that
``eulerdisk run`` integrates (the paper's rigid motion plus the paraboloid mode ``w1``), linearised
about steady rolling at the config's initial inclination (:mod:`eulerdisk.analysis.linear`), marked
``rolling`` (with ``model.basis = "free-plate"``: the model with the plate's modes, linearised in the
frame that follows the contact point, in which the travelling load stands still:
:func:`eulerdisk.analysis.linear.linear_modes_modal`). The first list is what a free steel plate rings
at; the second what the model can ring at. The free plate's lowest mode, ``(2, 0)``, has two nodal
diameters and moves the rim, which the paraboloid cannot.
"""

from __future__ import annotations

import json
import math
import sys
import warnings

from eulerdisk.cli.common import EXIT_OK, fmt, resolve
from eulerdisk.config import ConfigError, thin_plate_problem

#: the most free-plate modes one call lists
N_MODES_MAX = 60


def modes_table(cfg, n_modes: int) -> list[dict]:
    """The rows of ``eulerdisk modes`` (the objects of ``--json``)."""
    import numpy as np

    from eulerdisk.analysis.linear import linear_modes
    from eulerdisk.plate import free_plate_modes

    d = cfg.disk
    rows = []
    for m in free_plate_modes(d.radius, d.thickness, d.density, d.youngs_modulus, d.poisson_ratio, n_modes=n_modes):
        rows.append({"basis": "free-plate", "mode": f"({m.n},{m.s})", "n": m.n, "s": m.s,
                     "lambda2": m.lam2, "pair": m.n >= 1, "frequency_hz": m.frequency_hz, "rolling": False})
    # the conservative motion: linear_modes drops d_i and beta; the rolling resistance (set-valued,
    # a kink at the steady motion under the exact law) is dropped here too
    with warnings.catch_warnings():  # the config's warnings were printed once, by resolve
        warnings.simplefilter("ignore")
        conservative = cfg.replace({"dissipation.rolling_mu1": 0.0, "dissipation.rolling_mu2": 0.0,
                                    "dissipation.rolling_mu3": 0.0})
        try:
            if cfg.model.basis == "free-plate":
                return rows + _free_plate_rolling_rows(conservative)
            lin = linear_modes(conservative)
        except (RuntimeError, ArithmeticError, np.linalg.LinAlgError) as e:  # no steady rolling found there
            print(f"eulerdisk: warning: the model's modes are not listed: no steady rolling found at theta0 = "
                  f"{cfg.initial.theta0_deg:g} deg ({' '.join(str(e).splitlines())})", file=sys.stderr)
            return rows
    basis = "rigid" if cfg.model.rigid else "paraboloid"
    rows.append({"basis": basis, "mode": "nutation (theta)", "n": None, "s": None, "lambda2": None,
                 "pair": False, "frequency_hz": lin.nutation / (2 * math.pi), "rolling": True})
    if lin.bending is not None:
        rows.append({"basis": "paraboloid", "mode": "bending (w1)", "n": 0, "s": None, "lambda2": None,
                     "pair": False, "frequency_hz": lin.bending / (2 * math.pi), "rolling": True})
    return rows


def _free_plate_rolling_rows(cfg) -> list[dict]:
    """The free-plate model's frequencies about steady rolling, in the contact-following frame
    (``analysis.linear.linear_modes_modal``): the nutation first, then the modes coupled through the
    contact (the rim's bounce on the table and the modes as the contact point sees them)."""
    from eulerdisk.analysis.linear import linear_modes_modal

    freqs = linear_modes_modal(cfg) / (2 * math.pi)
    rows = []
    for i, f in enumerate(freqs):
        mode = "nutation (theta)" if i == 0 else f"coupled mode {i} (contact frame)"
        rows.append({"basis": "free-plate", "mode": mode, "n": None, "s": None, "lambda2": None, "pair": False,
                     "frequency_hz": float(f), "rolling": True})
    return rows


def run_modes(args) -> int:
    cfg, _ = resolve(args.source, args.set or [])
    if not 1 <= args.n_modes <= N_MODES_MAX:
        raise ConfigError("--n-modes", f"{args.n_modes} is out of range; allowed: an integer in [1, {N_MODES_MAX}]")
    rows = modes_table(cfg, args.n_modes)
    if args.json:
        print(json.dumps(rows, indent=1))
        return EXIT_OK
    d = cfg.disk
    print(f"free circular plate (Kirchhoff), R = {fmt(d.radius, '.4g')} m, c = {fmt(d.thickness, '.4g')} m, "
          f"E = {fmt(d.youngs_modulus, '.4g')} Pa, nu = {fmt(d.poisson_ratio, '.4g')}, "
          f"rho = {fmt(d.density, '.4g')} kg/m^3")
    print("   (n,s)   lambda^2   frequency [Hz]   (n nodal diameters, s nodal circles; n >= 1: a cos/sin pair)")
    for r in rows:
        if not r["rolling"]:
            print(f"  {r['mode']:>6s} {r['lambda2']:10.4f}   {r['frequency_hz']:14.6g}")
    rolling = [r for r in rows if r["rolling"]]
    if rolling:
        how = ("rigid disk" if cfg.model.rigid else "the free plate's modes of model.basis, in the frame that "
               "follows the contact point" if cfg.model.basis == "free-plate" else "the paraboloid mode w1")
        print(f"the model's modes, linearised about steady rolling at theta0 = {fmt(cfg.initial.theta0_deg, 'g')} "
              f"deg without dissipation ({how}; rolling):")
        for r in rolling:
            print(f"  {r['mode']:32s} {r['frequency_hz']:14.6g} Hz")
    if thin_plate_problem(cfg):
        print("note: the disk is thick for a thin plate: Kirchhoff's frequencies above overestimate its own "
              "(shear deformation, left out of the thin-plate model, lowers them)", file=sys.stderr)
    return EXIT_OK


def register(sub) -> None:
    """Add the ``modes`` subcommand."""
    m = sub.add_parser("modes", help="the disk's free-plate natural frequencies and the model's, about steady rolling")
    m.add_argument("source", metavar="PRESET_OR_TOML")
    m.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", help="override a field (repeatable)")
    m.add_argument("--n-modes", type=int, default=8, metavar="K",
                   help=f"how many free-plate modes, lowest first (default 8, at most {N_MODES_MAX})")
    m.add_argument("--json", action="store_true", help="a JSON list of objects (n, s, frequency_hz, rolling, ...)")
    m.set_defaults(func=run_modes)
