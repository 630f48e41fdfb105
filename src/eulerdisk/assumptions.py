"""Where a run leaves its model's assumptions: the lines of the summary's ``model_warnings``.

A result must not claim more than its model.  The checks here are cheap (the config and a few
of the dataset's variables, no integration) and each gives one line saying what was left and
from when:

- the ideal rolling contact (``contact.model = "rolling"``, bilateral, no slip) asks for whatever
  friction the motion needs; past ``|F_t|/N = 0.3`` it needs a high-friction pair, past 1 more
  than dry material pairs give (mu ~ 0.1-1);
- a Coulomb contact with ``contact.mu > 1`` is given such a friction coefficient;
- ``disk.thickness / disk.radius > 0.1``: the thin-plate (Kirchhoff) bending energy is strained
  (:func:`eulerdisk.config.thin_plate_problem`, also a ``ThinPlateWarning``);
- the quasi-static reduction of the bending mode (``method = "quasistatic"``) errs by order
  ``eps = (|phi'| / omega_b)^2`` of each signal's maximum (docs/dissipation.md); past
  ``eps = 0.01`` that is no longer small.

This module sits between :mod:`eulerdisk.result` (which calls it) and :mod:`eulerdisk.config`; it
imports only those below it and numpy.
"""

from __future__ import annotations

import math

import numpy as np

from eulerdisk.config import Config, thin_plate_problem

#: |F_t|/N above which a rolling contact needs a high-friction material pair
FRICTION_HIGH = 0.3
#: |F_t|/N above which no dry material pair holds the rolling (dry friction: mu ~ 0.1-1)
FRICTION_DRY_MAX = 1.0
#: eps = (|phi'| / omega_b)^2 above which the quasi-static reduction's error is not small
QUASISTATIC_EPS_MAX = 1.0e-2


def _g(v: float, spec: str = ".3g") -> str:
    return format(v, spec)


def _first_passage(t: np.ndarray, q: np.ndarray, level: float) -> float | None:
    i = np.flatnonzero(q > level)
    return float(t[i[0]]) if i.size else None


def _friction_warning(cfg: Config, t: np.ndarray, q: np.ndarray, theta: np.ndarray) -> str:
    """The rolling contact's friction demand against what materials give, or ''."""
    if q.size == 0 or not np.any(q > FRICTION_HIGH):  # NaN-safe: NaN > x is False
        return ""
    i = int(np.argmax(np.where(np.isnan(q), -np.inf, q)))  # the first N <= 0 (ratio inf) if any
    peak = "infinity (N <= 0)" if np.isinf(q[i]) else _g(float(q[i]))
    where = f"at t = {_g(float(t[i]), '.6g')} s (theta = {_g(math.degrees(float(theta[i])))} deg)"
    t_high = _first_passage(t, q, FRICTION_HIGH)
    t_dry = _first_passage(t, q, FRICTION_DRY_MAX)
    if t_dry is not None:
        return (f"friction ratio |F_t|/N reaches {peak} {where}, more than any dry material pair provides (mu ~ "
                f"0.1-1): it passes {FRICTION_HIGH:g} at t = {_g(t_high, '.6g')} s and {FRICTION_DRY_MAX:g} at t = "
                f"{_g(t_dry, '.6g')} s, from where the rolling contact is not physical; contact.model = \"coulomb\" "
                f"lets it slip")
    return (f"friction ratio |F_t|/N reaches {peak} {where}, above {FRICTION_HIGH:g} from t = "
            f"{_g(t_high, '.6g')} s: the disk rolls there only on a material pair with mu above that (dry "
            f"friction: mu ~ 0.1-1); contact.model = \"coulomb\" with the pair's mu tells whether it slips")


def _quasistatic_warning(cfg: Config, t: np.ndarray, phi_dot: np.ndarray) -> str:
    """The quasi-static reduction's order ``eps = (|phi'| / omega_b)^2`` past its range, or ''.

    ``omega_b = sqrt(K / m_eff)`` is the bending mode's closed form: ``K = 2 pi E c^3 / (3 (1 -
    nu) R^2)`` (paper eq. 7) and ``m_eff = m (1/3 - 1/(5 + s))``, ``s = c^2 / (3 R^2)`` with
    rotary inertia, 0 without (tests/test_closed_forms.py derives both).
    """
    d = cfg.disk
    K = 2 * math.pi * d.youngs_modulus * d.thickness**3 / (3 * (1 - d.poisson_ratio) * d.radius**2)
    s = d.thickness**2 / (3 * d.radius**2) if cfg.model.rotary_inertia else 0.0
    omega_b = math.sqrt(K / (cfg.mass * (1 / 3 - 1 / (5 + s))))
    w = np.abs(phi_dot)
    if w.size == 0 or not np.any(np.isfinite(w)):
        return ""
    i = int(np.nanargmax(w))
    eps = (float(w[i]) / omega_b) ** 2
    if not eps > QUASISTATIC_EPS_MAX:
        return ""
    t_eps = _first_passage(t, (w / omega_b) ** 2, QUASISTATIC_EPS_MAX)
    return (f"quasi-static reduction of the bending mode out of its range: eps = (|phi'|/omega_b)^2 reaches "
            f"{_g(eps)} at t = {_g(float(t[i]), '.6g')} s (above {QUASISTATIC_EPS_MAX:g} from t = "
            f"{_g(t_eps, '.6g')} s; omega_b = {_g(omega_b, '.5g')} rad/s), and its errors are of order eps of "
            f"each signal's maximum (more of its range); solver.method = \"radau\" integrates the full mode")


def model_warnings(cfg: Config, ds, raw_method: str) -> list[str]:
    """One line for each of the model's assumptions the run left (empty if none).

    Parameters
    ----------
    cfg : Config
        The run's config.
    ds : xarray.Dataset
        The run's dataset (``t``, ``theta``, ``phi_dot``, ``friction_ratio``); only the values of
        these variables are read.
    raw_method : str
        The integration method that ran (``dop853``, ``radau`` or ``quasistatic``).

    Returns
    -------
    list of str
        Each line says which assumption, how far and from when (see the module's docstring).
    """
    out = []
    t = np.asarray(ds["t"].values, dtype=float)
    if cfg.contact.model == "rolling":
        line = _friction_warning(cfg, t, np.asarray(ds["friction_ratio"].values, dtype=float),
                                 np.asarray(ds["theta"].values, dtype=float))
        if line:
            out.append(line)
    elif cfg.contact.mu is not None and cfg.contact.mu > FRICTION_DRY_MAX:
        out.append(f"contact.mu = {cfg.contact.mu:g} > {FRICTION_DRY_MAX:g}: dry material pairs give mu ~ 0.1-1, "
                   f"so this Coulomb contact holds friction no material provides")
    line = thin_plate_problem(cfg)
    if line:
        out.append(line)
    if raw_method == "quasistatic" and cfg.model.basis != "free-plate":  # the plate's modes: eulerdisk.modal
        line = _quasistatic_warning(cfg, t, np.asarray(ds["phi_dot"].values, dtype=float))
        if line:
            out.append(line)
    return out
