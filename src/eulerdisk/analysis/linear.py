"""Steady rolling of the (deformable) disk and linearisation about it.

The steady motion at inclination ``theta0`` (``theta' = w1' = 0``, constant ``phi'``,
``psi'``, ``w1``) is found by solving ``theta'' = w1'' = 0`` for ``phi'`` and ``w1`` with
``psi' = -phi' (cos theta0 + b/R)`` (docs/model.md sec. 8, extended to the bending mode).
Linearising the reduced equations about it gives the natural frequencies: the nutation
of ``theta`` and the bending mode ``w1``, both shifted by the rolling.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from eulerdisk.config import Config
from eulerdisk.modal import ModalSteadyState, _pairs, _z_to_y, contact_frame_rates  # noqa: F401 (re-exported)


@dataclass(frozen=True)
class SteadyState:
    """A steady motion: the integrator state ``y`` and its rates."""

    y: np.ndarray
    phi_dot: float
    psi_dot: float
    w1: float


def _rates(y: np.ndarray, p: np.ndarray, rigid: bool) -> np.ndarray:
    from eulerdisk.core.integrate import rhs

    dy = np.empty_like(y)
    rhs(np.ascontiguousarray(y), p, rigid, dy)
    return dy


def steady_state(cfg: Config, conservative: bool = True) -> SteadyState:
    """The steady motion at ``initial.theta0_deg`` with offset ``initial.b``.

    ``conservative`` drops the dissipation (``d_i = beta = 0``), for which the motion is
    an exact relative equilibrium.
    """
    from scipy.optimize import fsolve

    from eulerdisk.config import parameter_vector
    from eulerdisk.simulation import initial_state

    if conservative:
        cfg = cfg.replace({"dissipation.d1": 0.0, "dissipation.d2": 0.0, "dissipation.d3": 0.0,
                           "dissipation.beta": 0.0})
    cfg = cfg.replace({"initial.mode": "pseudosteady", "initial.w1": 0.0, "initial.w1_dot": 0.0})
    p = parameter_vector(cfg)
    y0 = initial_state(cfg)
    R = cfg.disk.radius
    ratio = math.cos(y0[3]) + cfg.initial.b / R
    rigid = cfg.model.rigid

    def state(x):
        y = y0.copy()
        y[6] = x[0]
        y[8] = -x[0] * ratio
        y[5] = 0.0 if rigid else x[1] * R
        return y

    def resid(x):
        dy = _rates(state(x), p, rigid)
        return [dy[7], 0.0 if rigid else dy[9] * R]

    x, info, ier, msg = fsolve(resid, [y0[6], 0.0], full_output=True, xtol=1e-13)
    # accept when the residual accelerations are at round-off level (fsolve's own
    # xtol test can fail to "improve" there)
    if ier != 1 and np.max(np.abs(resid(x))) > 1e-9:
        raise RuntimeError(f"steady state not found: {msg}")
    y = state(x)
    return SteadyState(y=y, phi_dot=float(y[6]), psi_dot=float(y[8]), w1=float(y[5]))


@dataclass(frozen=True)
class Modes:
    """Linearised natural frequencies [rad/s] about a steady motion."""

    nutation: float
    bending: float | None
    eigenvalues: np.ndarray


def linear_modes(cfg: Config, steady: SteadyState | None = None) -> Modes:
    """Eigenfrequencies of the conservative equations linearised about the steady motion.

    The variables are ``(theta, w1, phi', theta', psi', w1')`` (the rates do not depend
    on ``x1, y1, phi, psi``); the Jacobian is a central finite difference.
    """
    from eulerdisk.config import parameter_vector

    cfg0 = cfg.replace({"dissipation.d1": 0.0, "dissipation.d2": 0.0, "dissipation.d3": 0.0,
                        "dissipation.beta": 0.0})
    st = steady or steady_state(cfg0)
    p = parameter_vector(cfg0)
    rigid = cfg.model.rigid
    idx = [3, 6, 7, 8] if rigid else [3, 5, 6, 7, 8, 9]
    scales = {3: 1e-6, 5: 1e-9, 6: 1e-6, 7: 1e-6, 8: 1e-6, 9: 1e-6}
    n = len(idx)
    J = np.empty((n, n))
    for j, k in enumerate(idx):
        h = scales[k]
        yp = st.y.copy()
        ym = st.y.copy()
        yp[k] += h
        ym[k] -= h
        dp = _rates(yp, p, rigid)
        dm = _rates(ym, p, rigid)
        J[:, j] = (dp[idx] - dm[idx]) / (2 * h)
    ev = np.linalg.eigvals(J)
    freqs = np.sort(np.abs(ev.imag[ev.imag > 1e-9]))
    nut = float(freqs[0]) if freqs.size else 0.0
    bend = None if rigid else (float(freqs[-1]) if freqs.size > 1 else None)
    return Modes(nutation=nut, bending=bend, eigenvalues=ev)


# ---------------------------------------------------------------------------------------------
# several modes (model.basis = "free-plate"): steady rolling in the contact-following frame
def steady_state_modal(cfg: Config):
    """Steady rolling at ``initial.theta0_deg`` without dissipation, the modes bent by the travelling
    load (:func:`eulerdisk.modal.steady_rolling` from the rigid disk's steady motion of ``initial.b``):
    a :class:`~eulerdisk.modal.ModalSteadyState`."""
    from eulerdisk.modal import steady_rolling
    from eulerdisk.simulation import initial_state

    y0 = initial_state(cfg.replace({"model.basis": "paraboloid", "model.n_modes": None, "model.modes": "",
                                    "dissipation.modal_damping": None, "model.rigid": True,
                                    "initial.modal_start": "rest"}))
    return steady_rolling(cfg, y0)


def linear_modes_modal(cfg: Config, steady: ModalSteadyState | None = None) -> np.ndarray:
    """The natural frequencies [rad/s] of the free-plate model's conservative equations linearised
    about steady rolling, in the contact-following frame (:func:`contact_frame_rates`), ascending
    (one per oscillation: the nutation, and the modes as the rolling disk's contact sees them).
    The variables ``z`` (``phi`` and ``psi`` are cyclic); the Jacobian a central finite difference."""
    from eulerdisk.basis import build_basis, kernel_parameters

    cfg0 = cfg.replace({"dissipation.d1": 0.0, "dissipation.d2": 0.0, "dissipation.d3": 0.0,
                        "dissipation.modal_damping": 0.0})
    st = steady or steady_state_modal(cfg0)
    basis = build_basis(cfg0)
    pm = kernel_parameters(cfg0)
    shapes = np.ascontiguousarray(basis.shapes)
    pairs = _pairs(basis)
    k = basis.k
    idx = list(range(4 + 2 * k))  # theta, q, phi', theta', psi', q'
    n = len(idx)
    J = np.empty((n, n))
    for j, c in enumerate(idx):
        h = 1e-7 if c in (0, 1 + k, 2 + k, 3 + k) else 1e-9 * max(1.0, abs(st.z[c]) * 1e3)
        zp = st.z.copy()
        zm = st.z.copy()
        zp[c] += h
        zm[c] -= h
        J[:, j] = (contact_frame_rates(zp, pm, shapes, pairs)[idx] - contact_frame_rates(zm, pm, shapes, pairs)[idx]) \
            / (2 * h)
    ev = np.linalg.eigvals(J)
    return np.sort(np.abs(ev.imag[ev.imag > 1e-9]))
