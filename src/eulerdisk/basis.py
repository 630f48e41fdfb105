"""The bending basis of a run (``model.basis``) as the floating-frame kernel reads it (``core.modal``).

- ``"paraboloid"``: the paper's one shape ``w1 (1 - r^2/R^2)`` (mean ``m/2``, modal mass ``m/3``, rim
  value 0, stiffness ``2 m E c^2 / (3 rho (1 - nu) R^4)``, damping ``dissipation.beta``);
- ``"free-plate"``: the free circular plate's own modes (``eulerdisk.plate``), the ``(n, s)`` pairs of
  ``model.modes`` or the lowest ``model.n_modes``; each ``n >= 1`` brings its ``cos`` and ``sin``
  member in the body frame, each normalised to rim value 1, with modal mass by quadrature, stiffness
  ``m_k omega_k^2`` and damping ``2 zeta omega_k m_k`` (``zeta = dissipation.modal_damping``).

numpy and scipy only (``eulerdisk.plate``); computed once per run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from eulerdisk.config import DISSIPATION_MODELS, Config, parse_modes
from eulerdisk.core.modal import (
    N_PM,
    PM_AIR_BL,
    PM_AIR_MU,
    PM_AIR_NU,
    PM_D1,
    PM_D2,
    PM_D3,
    PM_DISS_MODEL,
    PM_EPS,
    PM_G,
    PM_I1,
    PM_I3,
    PM_M,
    PM_MU1,
    PM_R,
    PM_SGN,
)
from eulerdisk.plate import PlateMode, free_plate_modes, shape_integrals

__all__ = ["DEFAULT_FREE_PLATE_MODES", "Basis", "build_basis", "kernel_parameters", "paraboloid_damping_ratio",
           "paraboloid_stiffness"]

#: ``model.n_modes`` when ``model.basis = "free-plate"`` gives neither it nor ``model.modes``: the
#: modes up to (1, 1), 7 coordinates
DEFAULT_FREE_PLATE_MODES = 4


@dataclass(frozen=True)
class Basis:
    """The shapes of a run.

    Attributes
    ----------
    kind : str
        ``"paraboloid"`` or ``"free-plate"``.
    names : tuple of str
        The coordinates' variable names: ``("w1",)`` or ``q_<n>_<s>_cos``, ``q_<n>_<s>_sin``.
    shapes : numpy.ndarray
        ``(k, 7)``: one row per coordinate, the columns of ``core.modal.SHAPE_COLUMNS``.
    modes : tuple of PlateMode
        The free-plate mode of each coordinate (empty for the paraboloid).
    frequencies_hz : tuple of float
        Each coordinate's natural frequency as a free plate (the paraboloid's: its own
        ``sqrt(K / m_1)``).
    damping_ratio : float
        The damping ratio given to every shape.
    """

    kind: str
    names: tuple[str, ...]
    shapes: np.ndarray
    modes: tuple[PlateMode, ...]
    frequencies_hz: tuple[float, ...]
    damping_ratio: float

    @property
    def k(self) -> int:
        """The number of coordinates."""
        return len(self.names)


def paraboloid_stiffness(cfg: Config) -> float:
    """``K = 2 m E c^2 / (3 rho (1 - nu) R^4)`` [N/m] (docs/model.md sec. 3)."""
    d = cfg.disk
    den = 3.0 * d.density * (1.0 - d.poisson_ratio) * d.radius**4
    return 2.0 * cfg.mass * d.youngs_modulus * d.thickness**2 / den


def paraboloid_damping_ratio(cfg: Config) -> float:
    """The paraboloid's damping ratio ``beta / (2 sqrt(K m_1))``, ``m_1 = m/3``."""
    return cfg.dissipation.beta / (2.0 * math.sqrt(paraboloid_stiffness(cfg) * cfg.mass / 3.0))


def _select(cfg: Config) -> list[PlateMode]:
    d = cfg.disk
    args = (d.radius, d.thickness, d.density, d.youngs_modulus, d.poisson_ratio)
    if cfg.model.modes:
        wanted = parse_modes(cfg.model.modes)
        n_search = 12
        while True:
            found = free_plate_modes(*args, n_modes=n_search)
            by_label = {(m.n, m.s): m for m in found}
            if all(w in by_label for w in wanted):
                return [by_label[w] for w in wanted]
            n_search *= 2
            if n_search > 400:
                missing = [w for w in wanted if w not in by_label]
                raise ValueError(f"no free-plate mode {missing[0]} among the lowest 400")
    n = int(cfg.model.n_modes) if cfg.model.n_modes is not None else DEFAULT_FREE_PLATE_MODES
    return free_plate_modes(*args, n_modes=n)


def build_basis(cfg: Config) -> Basis:
    """The basis of ``cfg.model.basis`` (see the module's text)."""
    d = cfg.disk
    m = cfg.mass
    if cfg.model.basis == "paraboloid":
        K = paraboloid_stiffness(cfg)
        shapes = np.array([[0.0, 0.0, 0.0, m / 2.0, m / 3.0, K, cfg.dissipation.beta]])
        return Basis("paraboloid", ("w1",), shapes, (), (math.sqrt(K / (m / 3.0)) / (2.0 * math.pi),),
                     paraboloid_damping_ratio(cfg))
    zeta = cfg.dissipation.modal_damping
    if zeta is None:
        zeta = paraboloid_damping_ratio(cfg)
    rows, names, modes, freqs = [], [], [], []
    for mode in _select(cfg):
        integrals = shape_integrals(mode, d.radius, d.thickness, d.density)
        mass = integrals["mass"]
        K = mass * mode.omega**2
        c = 2.0 * zeta * mode.omega * mass
        members = (0,) if mode.n == 0 else (0, 1)
        for member in members:
            # the mean of an elastic mode is zero (mass-orthogonal to the translation); written as
            # computed (n = 0: ~1e-15 of m), so that the kernel has no special case
            mean = integrals["mean"] if member == 0 else 0.0
            rows.append([float(mode.n), float(member), 1.0, mean, mass, K, c])
            names.append(f"q_{mode.n}_{mode.s}_{'cos' if member == 0 else 'sin'}")
            modes.append(mode)
            freqs.append(mode.frequency_hz)
    return Basis("free-plate", tuple(names), np.array(rows), tuple(modes), tuple(freqs), float(zeta))


def kernel_parameters(cfg: Config) -> np.ndarray:
    """The floating-frame kernel's parameter vector ``pm`` (``core.modal.PM_*``)."""
    d = cfg.disk
    m = cfg.mass
    pm = np.zeros(N_PM)
    pm[PM_M] = m
    pm[PM_R] = d.radius
    pm[PM_G] = cfg.gravity.g
    pm[PM_I1] = m * d.radius**2 / 4.0 + (m * d.thickness**2 / 12.0 if cfg.model.rotary_inertia else 0.0)
    pm[PM_I3] = m * d.radius**2 / 2.0
    pm[PM_D1] = cfg.dissipation.d1
    pm[PM_D2] = cfg.dissipation.d2
    pm[PM_D3] = cfg.dissipation.d3
    pm[PM_EPS] = cfg.dissipation.sgn_width
    pm[PM_SGN] = 1.0 if cfg.dissipation.sgn == "algebraic" else 0.0
    dis = cfg.dissipation
    pm[PM_DISS_MODEL] = DISSIPATION_MODELS[dis.model]
    pm[PM_MU1:PM_MU1 + 3] = (dis.rolling_mu1, dis.rolling_mu2, dis.rolling_mu3)
    pm[PM_AIR_MU] = dis.air_viscosity
    pm[PM_AIR_NU] = dis.air_kinematic_viscosity
    pm[PM_AIR_BL] = 1.0 if dis.air_boundary_layer else 0.0
    return pm
