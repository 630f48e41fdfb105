"""Several bending modes in a floating frame (``core.modal``, ``eulerdisk.basis``, ``eulerdisk.modal``).

Independent routes:

- the paraboloid written as one shape of the floating-frame assembly against the symbolic route's
  generated kernel (``core.integrate.rhs``, sympy-derived from the integrated kinetic energy): the
  same equations by different algebra, so the rates agree to round-off; no shape at all against
  the rigid disk's kernel;
- the angular and linear momentum of the deformed disk by quadrature over its midsurface (the mode
  shapes from ``plate.mode_shape``, the placement ``x = r1 + A (X, Y, w)``), differentiated along the
  motion, against the torques and forces of the contact force the kernel returns (applied at the
  deformed rim's contact point, written here from docs/modes.md), gravity and the dissipative moment;
- each mode's own oscillator, ``m_k q_k'' + c_k q_k' + (K_k - m_k |omega_perp|^2) q_k = phi_k(P) (F . a3)``;
- the energy: conserved without dissipation, balanced by the dissipated work with it;
- symmetries: a rotated heading gives the rotated motion; a spin angle shifted by ``D`` with every
  cos/sin pair rotated by ``n D`` is the same physical state, and moves the same;
- the first-order contact: the true lowest point of the deformed rim (found by minimising its height)
  is below the table by the neglected second-order term, which shrinks as the square of the deflection.

Each is shown to fail on a deliberate mistake (``tools/mutants.py``, docs/mutants.md).
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest
from disk_quadrature import rotation_and_rate
from scipy.optimize import minimize_scalar

from eulerdisk import plate
from eulerdisk._presets import load_preset
from eulerdisk.basis import build_basis, kernel_parameters, paraboloid_stiffness
from eulerdisk.config import Config, ConfigError, parameter_vector
from eulerdisk.core import integrate as CI
from eulerdisk.core import modal as KM
from eulerdisk.core import modal_contact as KC
from eulerdisk.simulation import initial_state

#: the paper's disk, the regularised moment law (the free-plate run's), no dissipation unless asked
BASE = {"dissipation.sgn": "tanh", "dissipation.sgn_width": 1e-3}


def _cfg(**changes):
    c = dict(BASE)
    c.update({k.replace("__", "."): v for k, v in changes.items()})
    return load_preset("pseudosteady").replace(c)


def _free(n_modes=4, dissipative=False, **changes):
    ch = {"model__basis": "free-plate", "model__n_modes": n_modes}
    if not dissipative:
        ch.update(dissipation__d1=0.0, dissipation__d2=0.0, dissipation__modal_damping=0.0)
    else:
        ch.update(dissipation__modal_damping=0.02)
    ch.update(changes)
    return _cfg(**ch)


def _state(cfg, basis, rng, q_scale=2e-4, qd_scale=0.05, theta=None):
    """A state off the steady motion: the preset's start with every rate and coordinate moved."""
    y0 = initial_state(cfg.replace({"model.basis": "paraboloid", "model.n_modes": None, "model.modes": "",
                                    "dissipation.modal_damping": None, "model.rigid": True}))
    k = basis.k
    y = np.zeros(KM.n_state(k))
    y[:5] = y0[:5]
    y[5 + k:8 + k] = y0[6:9]
    y[2:5] += rng.normal(size=3) * np.array([0.3, 0.1, 0.3])
    if theta is not None:
        y[3] = theta
    y[5 + k:8 + k] += rng.normal(size=3) * np.array([1.0, 0.5, 1.0])
    y[5:5 + k] = rng.normal(size=k) * q_scale
    y[8 + k:8 + 2 * k] = rng.normal(size=k) * qd_scale
    return y


# ------------------------------------------------------------------ the symbolic route, the rigid disk
@pytest.mark.parametrize("rotary", [False, True])
def test_paraboloid_as_one_shape_equals_the_symbolic_kernel(rotary):
    """The floating-frame assembly with the paraboloid's numbers (mean m/2, modal mass m/3, rim value
    0, K, beta) gives the generated kernel's rates and contact force: both double-precision
    evaluations of one set of equations, measured apart by 2.4e-14 (rates) and 1.5e-15 (force),
    relative to each vector's size; the tolerance 1e-11 leaves two orders for other states."""
    cfg = _cfg(model__rotary_inertia=rotary, dissipation__beta=100.0)
    basis = build_basis(cfg)
    assert basis.names == ("w1",)
    assert basis.shapes[0, KM.SHAPE_STIFFNESS] == pytest.approx(paraboloid_stiffness(cfg), rel=1e-15)
    _against_the_symbolic_kernel(cfg, basis, seed=3)


def _against_the_symbolic_kernel(cfg, basis, seed, without=None):
    """The floating-frame kernel's rates and contact force against the generated kernel's at six
    states off the preset's start, to 1e-11 of each vector's size. ``without``: a copy of the kernel's
    parameters with a term switched off, whose rates must differ by more than 1e-7 (the term is
    resolved by the comparison)."""
    pm = kernel_parameters(cfg)
    p = parameter_vector(cfg)
    rng = np.random.default_rng(seed)
    info = np.empty(KM.N_INFO)
    for _ in range(6):
        y = initial_state(cfg)
        y[2:10] += rng.normal(size=8) * np.array([1, 0.2, 1, 1e-3, 0.5, 0.5, 0.5, 0.1])
        want = np.empty(11)
        CI.rhs(y, p, False, want)
        got = np.empty(11)
        KM.rhs(y, pm, basis.shapes, got, info)
        assert np.max(np.abs(got - want)) <= 1e-11 * np.max(np.abs(want))
        force = np.empty(3)
        CI.force_of(y, want, p, force)
        assert np.max(np.abs(info[:3] - force)) <= 1e-11 * np.max(np.abs(force))
        if without is not None:
            KM.rhs(y, without, basis.shapes, got, info)
            assert np.max(np.abs(got - want)) > 1e-7 * np.max(np.abs(want))


def _dissipation_cases(mu_scale, viscosity):
    """The run-time dissipation models: rolling lengths ``mu_scale`` x (3, 7, 2)e-5 m, the air at
    ``viscosity`` [Pa s] (its kinematic viscosity 100x the air's for the boundary-layer option)."""
    mu = {f"dissipation.rolling_mu{i + 1}": mu_scale * v for i, v in enumerate((3e-5, 7e-5, 2e-5))}
    air = {"dissipation.model": "air", "dissipation.air_viscosity": viscosity}
    return {"rolling_resistance": {"dissipation.model": "rolling_resistance", **mu}, "air": air,
            "air_boundary_layer": {**air, "dissipation.air_kinematic_viscosity": 1.5e-3,
                                   "dissipation.air_boundary_layer": True}}


#: the models on top of the paper's moments for the kernel check (the rolling lengths a few 1e-4 R,
#: the air's viscosity 1e4 x the air's so that its moment is not lost in the round-off of the rest)
DISSIPATION_CASES = _dissipation_cases(1.0, 0.18)


@pytest.mark.parametrize("case", sorted(DISSIPATION_CASES))
def test_paraboloid_as_one_shape_with_a_dissipation_model_equals_the_symbolic_kernel(case):
    """The floating-frame kernel's rolling resistance (``-N mu_i sgn(omega . e_i) e_i``, the normal
    force ``N`` affine in the accelerations) and air moment (``-c (omega . e2) e2``) against the
    generated kernel, whose unit moments are sympy's ``M . d omega / d q'``: rates, the dissipated
    power (the state's last rate) and the contact force at six states, to the same 1e-11 as the
    paper's moments alone (measured 3.4e-13 for the rates, 1.1e-13 for the force). The model's own
    share is resolved: without it (the paper's moments only) the rates are off by 1.1e-3 (rolling
    resistance) to 0.3 and 0.98 (air) of their size, four orders and more above the tolerance."""
    cfg = _cfg(dissipation__beta=100.0).replace(DISSIPATION_CASES[case])
    plain = kernel_parameters(cfg)
    plain[KM.PM_DISS_MODEL] = 0.0  # the paper's moments only
    _against_the_symbolic_kernel(cfg, build_basis(cfg), seed=5, without=plain)


def test_no_shape_is_the_rigid_disk():
    """With no shape the assembly is the rigid disk of the generated kernel (model.rigid)."""
    cfg = _cfg(model__rigid=True)
    pm = kernel_parameters(cfg)
    p = parameter_vector(cfg)
    p[CI.P_RIGID] = 1.0
    shapes = np.empty((0, 7))
    rng = np.random.default_rng(4)
    info = np.empty(KM.N_INFO)
    for _ in range(4):
        y = initial_state(cfg)
        y[2:5] += rng.normal(size=3) * np.array([0.4, 0.1, 0.4])
        y[6:9] += rng.normal(size=3)
        want = np.empty(11)
        CI.rhs(y, p, True, want)
        ym = np.concatenate([y[:5], y[6:9], y[10:]])
        got = np.empty(9)
        KM.rhs(ym, pm, shapes, got, info)
        idx = [0, 1, 2, 3, 4, 6, 7, 8, 10]
        assert np.max(np.abs(got - want[idx])) <= 1e-12 * np.max(np.abs(want))


# ------------------------------------------------------------------ momenta by quadrature
N_R, N_A = 48, 64
_gx, _gw = np.polynomial.legendre.leggauss(N_R)
_R01 = 0.5 * (_gx + 1.0)
_WR = 0.5 * _gw * _R01
_ANG = 2 * np.pi * np.arange(N_A) / N_A


def _rot(phi, theta, psi):
    def rz(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])

    def rx(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])

    return rz(phi) @ rx(theta) @ rz(psi)


class Disk:
    """The deformed disk's midsurface by quadrature, from docs/modes.md's placement alone."""

    def __init__(self, cfg, basis):
        self.R = cfg.disk.radius
        self.rho_h = cfg.disk.density * cfg.disk.thickness
        self.m = cfg.mass
        self.basis = basis
        rr, aa = np.meshgrid(_R01, _ANG, indexing="ij")
        self.r, self.a = rr.ravel(), aa.ravel()
        self.w_area = (np.outer(_WR, np.full(N_A, 2 * np.pi / N_A)).ravel()) * self.R**2
        self.phi_k = np.array([plate.mode_shape(mode, self.r) * (np.cos(mode.n * self.a) if name.endswith("cos")
                                                                  else np.sin(mode.n * self.a))
                               for mode, name in zip(basis.modes, basis.names)])

    def rim(self, q, alpha):
        """``w(R, alpha)`` and ``dw/dalpha`` (the shapes' rim value is 1)."""
        W = Wa = 0.0
        for mode, name, qj in zip(self.basis.modes, self.basis.names, q):
            n = mode.n
            if name.endswith("cos"):
                W += qj * math.cos(n * alpha)
                Wa += -n * qj * math.sin(n * alpha)
            else:
                W += qj * math.sin(n * alpha)
                Wa += n * qj * math.cos(n * alpha)
        return W, Wa

    def centre(self, y):
        k = self.basis.k
        th, psi = y[3], y[4]
        W, _ = self.rim(y[5:5 + k], -0.5 * math.pi - psi)
        return np.array([y[0], y[1], self.R * math.sin(th) - W * math.cos(th)])

    def points(self, y):
        k = self.basis.k
        A = _rot(*y[2:5])
        w = y[5:5 + k] @ self.phi_k
        body = np.stack([self.R * self.r * np.cos(self.a), self.R * self.r * np.sin(self.a), w])
        return self.centre(y)[:, None] + A @ body

    def momenta(self, y, dy):
        """(P, H_O, first moment): the material velocities ``r1' + A' (X, Y, w) + A (0, 0, w')``, ``A'`` by
        the product rule, ``r1'`` from the state's rates (``z1' = d/dt (R sin(theta) - W cos(theta))``)."""
        k = self.basis.k
        phi, th, psi = y[2:5]
        fd, td, pd = y[5 + k:8 + k]
        q, qd = y[5:5 + k], y[8 + k:8 + 2 * k]
        alpha = -0.5 * math.pi - psi
        W, Wa = self.rim(q, alpha)
        Wd, _ = self.rim(qd, alpha)
        dW = Wd - pd * Wa
        z1d = self.R * math.cos(th) * td - dW * math.cos(th) + W * math.sin(th) * td
        r1d = np.array([dy[0], dy[1], z1d])
        A, dA = rotation_and_rate(np.array(phi), np.array(th), np.array(psi), np.array(fd), np.array(td),
                                  np.array(pd))
        w = q @ self.phi_k
        wd = qd @ self.phi_k
        body = np.stack([self.R * self.r * np.cos(self.a), self.R * self.r * np.sin(self.a), w])
        x = self.centre(y)[:, None] + A @ body
        v = r1d[:, None] + dA @ body + A[:, 2:3] * wd[None, :]
        P = self.rho_h * (v * self.w_area).sum(axis=1)
        H = self.rho_h * (np.cross(x.T, v.T) * self.w_area[:, None]).sum(axis=0)
        return P, H, self.rho_h * (x * self.w_area).sum(axis=1)

    def contact_point(self, y):
        """``r1 + R e_P + W a3 - W_a cot(theta) e1`` (docs/modes.md)."""
        k = self.basis.k
        phi, th, psi = y[2:5]
        W, Wa = self.rim(y[5:5 + k], -0.5 * math.pi - psi)
        e1 = np.array([math.cos(phi), math.sin(phi), 0.0])
        a3 = np.array([math.sin(phi) * math.sin(th), -math.cos(phi) * math.sin(th), math.cos(th)])
        eP = np.array([math.sin(phi) * math.cos(th), -math.cos(phi) * math.cos(th), -math.sin(th)])
        return self.centre(y) + self.R * eP + W * a3 - Wa / math.tan(th) * e1


def _derivative(fun, y, dy, h):
    """d fun(y(t)) / dt along ``dy`` (4th-order central stencil)."""
    return (-fun(y + 2 * h * dy) + 8 * fun(y + h * dy) - 8 * fun(y - h * dy) + fun(y - 2 * h * dy)) / (12 * h)


@pytest.mark.parametrize("seed", [0, 1])
def test_newton_euler_by_quadrature_over_the_deformed_disk(seed):
    """dP/dt = F - m g Z and dH_O/dt = r_P x F + r_cm x (-m g Z) + M_diss, with P and H_O by quadrature
    over the deformed disk (7 coordinates, deflections ~1 mm, the dissipative moments on) and F the
    kernel's contact force applied at the deformed rim's contact point. The quadrature is exact to
    round-off for these fields (48 radial Gauss points for Bessel shapes of lam <= 7: their Taylor
    series converge by term 40 to 1e-16; 64 angles for harmonics <= 4); the stencils' error is
    (h omega)^4 ~ 1e-12 for h = 1e-6 s and the fastest mode; the difference of the placement in the
    velocity, 1e-14 relative. Measured: 8.9e-11 of m g (force) and 2.3e-11 of the torque scale; the
    tolerance 1e-8 sits between them and a mistake: dropping the contact point's shift along the rim
    leaves 3.8e-4 and 3.2e-3 of the torque scale unbalanced (the two states)."""
    cfg = _free(4, dissipative=True, dissipation__d1=30.0, dissipation__d2=3.0, dissipation__d3=1.0)
    basis = build_basis(cfg)
    pm = kernel_parameters(cfg)
    disk = Disk(cfg, basis)
    rng = np.random.default_rng(seed)
    y = _state(cfg, basis, rng, q_scale=1e-3, qd_scale=0.2)
    dy = np.empty_like(y)
    info = np.empty(KM.N_INFO)
    KM.rhs(y, pm, basis.shapes, dy, info)
    F = info[:3]
    m, g = cfg.mass, cfg.gravity.g
    Z = np.array([0.0, 0.0, 1.0])

    def P(yy):
        return disk.momenta(yy, _rates(yy))[0]

    def H(yy):
        return disk.momenta(yy, _rates(yy))[1]

    def _rates(yy):
        d = np.empty_like(yy)
        KM.rhs(yy, pm, basis.shapes, d, np.empty(KM.N_INFO))
        return d

    dP = _derivative(P, y, dy, 1e-6)
    assert np.max(np.abs(dP - (F - m * g * Z))) <= 1e-8 * m * g
    _, _, first_moment = disk.momenta(y, dy)
    assert np.max(np.abs(first_moment / m - disk.centre(y))) <= 1e-12  # the modes leave the centre of mass
    # the dissipative moment, -sum_i d_i tanh(omega . e_i / eps) e_i
    k = basis.k
    phi, th = y[2], y[3]
    fd, td, pd = y[5 + k:8 + k]
    eps = cfg.dissipation.sgn_width
    e1 = np.array([math.cos(phi), math.sin(phi), 0.0])
    e2 = np.array([-math.sin(phi), math.cos(phi), 0.0])
    om = (td, -pd * math.sin(th), fd + pd * math.cos(th))
    d = (cfg.dissipation.d1, cfg.dissipation.d2, cfg.dissipation.d3)
    M = -sum(di * math.tanh(o / eps) * e for di, o, e in zip(d, om, (e1, e2, Z)))
    torque = np.cross(disk.contact_point(y), F) + np.cross(disk.centre(y), -m * g * Z) + M
    dH = _derivative(H, y, dy, 1e-6)
    scale = np.max(np.abs(F)) * cfg.disk.radius + m * g * np.max(np.abs(disk.centre(y)))
    assert np.max(np.abs(dH - torque)) <= 1e-8 * scale


def test_each_mode_is_an_oscillator_driven_by_the_contact_force():
    """``m_k q_k'' + c_k q_k' + (K_k - m_k |omega_perp|^2) q_k = phi_k(P) (F . a3)``: the free modes'
    mean and tilt vanish, so the contact force is all that drives them (docs/modes.md). The
    round-off of the sum, relative to its largest term: measured 6.4e-15; tolerance 1e-11."""
    cfg = _free(5, dissipative=True)
    basis = build_basis(cfg)
    pm = kernel_parameters(cfg)
    rng = np.random.default_rng(7)
    y = _state(cfg, basis, rng)
    k = basis.k
    ud = np.empty(3 + k)
    info = np.empty(KM.N_INFO)
    KM.accelerations(y, pm, basis.shapes, ud, info)
    phi, th, psi = y[2:5]
    fd, td = y[5 + k], y[6 + k]
    a3 = np.array([math.sin(phi) * math.sin(th), -math.cos(phi) * math.sin(th), math.cos(th)])
    Fa3 = float(info[:3] @ a3)
    alpha = -0.5 * math.pi - psi
    for j, (mode, name) in enumerate(zip(basis.modes, basis.names)):
        row = basis.shapes[j]
        mj, Kj, cj = row[KM.SHAPE_MASS], row[KM.SHAPE_STIFFNESS], row[KM.SHAPE_DAMPING]
        phiP = math.cos(mode.n * alpha) if name.endswith("cos") else math.sin(mode.n * alpha)
        q, qd, qdd = y[5 + j], y[8 + k + j], ud[3 + j]
        terms = [mj * qdd, cj * qd, Kj * q, -mj * q * (td**2 + fd**2 * math.sin(th) ** 2), -phiP * Fa3]
        assert abs(sum(terms)) <= 1e-11 * max(abs(t) for t in terms)


# ------------------------------------------------------------------ energy
def _integrate(cfg, basis, y, t_end, out_dt=1e-3, rtol=1e-11, atol=1e-13):
    pm = kernel_parameters(cfg)
    y = y.copy()
    f = np.empty_like(y)
    KM.rhs(y, pm, basis.shapes, f, np.empty(KM.N_INFO))
    n = int(t_end / out_dt) + 2
    out_t, out_y = np.empty(n), np.empty((n, y.size))
    counters = np.zeros(3, dtype=np.int64)
    status, t, h, n_out = KC.integrate_chunk(0.0, y, f, 1e-5, t_end, t_end, 10**8, pm, basis.shapes,
                                             KC.rolling_contact(), rtol, atol, np.inf, 1e-3, out_dt, out_t, out_y, 0,
                                             counters, *KC.TABLES)
    assert status == KM.COMPLETED
    return out_t[:n_out], out_y[:n_out]


def _energies(cfg, basis, Y):
    pm = kernel_parameters(cfg)
    return np.array([sum(KM.energy(np.ascontiguousarray(y), pm, basis.shapes)) for y in Y])


def test_energy_is_conserved_without_dissipation():
    """7 coordinates excited off the steady motion, 0.5 s (25 periods of the (2,0) mode) at rtol 1e-11:
    the energy stays to 1e-9 of itself (measured 2.8e-14: the integrator's error; the contact force
    does no work, whatever the order of the contact's approximation), while the contact load bends
    the rim by up to 1 mm."""
    cfg = _free(4)
    basis = build_basis(cfg)
    y0 = _state(cfg, basis, np.random.default_rng(11), q_scale=2e-5, qd_scale=5e-3, theta=math.radians(20.0))
    _, Y = _integrate(cfg, basis, y0, 0.5)
    E = _energies(cfg, basis, Y)
    assert np.max(np.abs(E - E[0])) <= 1e-9 * abs(E[0])
    assert np.max(np.abs(Y[:, 5:12])) > 1e-4  # the modes did move (the contact load bends the rim)


def test_energy_balance_with_dissipation():
    """The dissipative moments and the modal damping (zeta = 0.02): energy + dissipated work stays
    to 1e-9 of the energy (measured 8.4e-15) while the dissipated work grows to 7.9 % of it."""
    _check_energy_balance(_free(4, dissipative=True), seed=12)


def _check_energy_balance(cfg, seed):
    """7 coordinates excited off the steady motion at 20 deg, 0.5 s: the dissipated work exceeds 1e-3
    of the energy and energy + dissipated work stays to 1e-9 of it."""
    basis = build_basis(cfg)
    y0 = _state(cfg, basis, np.random.default_rng(seed), q_scale=2e-5, qd_scale=5e-3, theta=math.radians(20.0))
    _, Y = _integrate(cfg, basis, y0, 0.5)
    E = _energies(cfg, basis, Y)
    D = Y[:, -1]
    assert D[-1] > 1e-3 * abs(E[0])
    assert np.max(np.abs(E + D - E[0])) <= 1e-9 * abs(E[0])


#: the models strong enough to take more than 1e-3 of the energy in 0.5 s, weak enough to keep the
#: disk on the table (the kernel checks' 0.18 Pa s lifts it): rolling lengths 10x, air 0.005 Pa s
ENERGY_CASES = _dissipation_cases(10.0, 0.005)


@pytest.mark.parametrize("case", sorted(ENERGY_CASES))
def test_energy_balance_with_a_dissipation_model(case):
    """Rolling resistance (its moments scale with the contact force, which the modes' motion makes
    oscillate) and the air moment on 7 excited coordinates, without the paper's moments: energy +
    dissipated work stays to 1e-9 of the energy over 0.5 s (measured 1.2e-14 to 1.8e-14), while the
    model alone dissipates more than 1e-3 of it (0.0077, 0.019 and 0.38: the power the kernel
    reports is the work the moments do)."""
    _check_energy_balance(_free(4).replace(ENERGY_CASES[case]), seed=13)


def test_a_free_plate_run_with_the_modes_integrated_takes_every_dissipation_model():
    """``simulate`` with the modes integrated (dop853) and each run-time dissipation model: the
    run ends as asked, its dissipated work is the air's or the rolling resistance's on top of the
    paper's moments (1.15x and 1.29x the paper's moments' alone), and the energy balance the Result
    reports holds to 1e-11 of the energy (measured 8e-14)."""
    from eulerdisk import simulate

    base = _free(3, dissipative=True, run__t_end=0.3, solver__method="dop853", solver__rtol=1e-9,
                 solver__atol=1e-12)
    plain = simulate(base).dataset
    for case in ("rolling_resistance", "air"):
        ds = simulate(base.replace(ENERGY_CASES[case])).dataset
        assert ds.attrs["status"] == "completed"
        assert float(ds["dissipated"][-1]) > 1.1 * float(plain["dissipated"][-1])
        E = ds["energy"].values + ds["dissipated"].values
        assert np.max(np.abs(E - E[0])) <= 1e-11 * abs(E[0])


# ------------------------------------------------------------------ Radau (core.radau's loop on this kernel)
def test_radau_integrates_the_modes_as_dop853_does():
    """The paper's disk, 7 coordinates from rest, no dissipation, 0.3 s at rtol 1e-10: Radau IIA (order 5,
    implicit) and DOP853 (order 8, explicit) on the same kernel give the same motion, theta to 1e-11 of
    itself, the normal force, the coordinates and the rim deflection to 1e-8 of their largest (measured
    4.9e-14, 1.6e-10, 9.9e-12, 8.1e-12: the integrators' error), and Radau conserves the energy to 1e-11
    (measured 2.0e-14). The first of the three changes only the integrator's scheme: an error of
    ``core.radau``'s loop on this model (its events, weights or Jacobian) shows here."""
    from eulerdisk import simulate

    cfg = _free(4, run__t_end=0.3, solver__rtol=1e-10, solver__atol=1e-13)
    dop = simulate(cfg.replace({"solver.method": "dop853"})).dataset
    rad = simulate(cfg.replace({"solver.method": "radau"}))
    assert rad.summary["method"] == "radau" and rad.dataset.attrs["method"] == "radau"
    rad = rad.dataset
    assert rad.sizes["t"] == dop.sizes["t"]
    theta = dop["theta"].values
    assert np.max(np.abs(rad["theta"].values - theta)) <= 1e-11 * np.max(theta)
    for name in ("normal_force", "rim_deflection", *dop.attrs["basis_coordinates"].split()):
        x = dop[name].values
        assert np.max(np.abs(rad[name].values - x)) <= 1e-8 * np.max(np.abs(x)), name
    E = rad["energy"].values + rad["dissipated"].values
    assert np.max(np.abs(E - E[0])) <= 1e-11 * abs(E[0])


def test_radau_locates_the_events_as_dop853_does():
    """A falling disk (the axis start, 2 rad/s about the contact point's radius, from 30 deg) reaches
    run.theta_min_deg = 20 at the same instant with either integrator, to 1e-10 s (measured 9e-16 s),
    the last sample at theta_min to 1e-12 rad."""
    from eulerdisk import simulate

    cfg = _free(4, initial__mode="axis", initial__omega_axis=2.0, initial__theta0_deg=30.0,
                run__theta_min_deg=20.0, run__t_end=2.0, solver__rtol=1e-10, solver__atol=1e-13)
    ends = []
    for method in ("dop853", "radau"):
        r = simulate(cfg.replace({"solver.method": method}))
        assert r.summary["status"] == "theta_min"
        ds = r.dataset
        assert abs(float(ds["theta"][-1]) - math.radians(20.0)) <= 1e-12
        ends.append(float(ds["t"][-1]))
    assert 0.1 < ends[0] < 0.3
    assert abs(ends[1] - ends[0]) <= 1e-10


# ------------------------------------------------------------------ symmetries
def test_a_rotated_heading_gives_the_rotated_motion():
    """Rotating the initial state about the vertical through the origin by 0.7 rad rotates the whole
    motion: x, y rotated, phi shifted, the rest the same (to 1e-9 over 0.3 s at rtol 1e-11)."""
    cfg = _free(3, dissipative=True)
    basis = build_basis(cfg)
    y0 = _state(cfg, basis, np.random.default_rng(13), q_scale=2e-5, qd_scale=5e-3, theta=math.radians(25.0))
    beta = 0.7
    c, s = math.cos(beta), math.sin(beta)
    y1 = y0.copy()
    y1[0], y1[1] = c * y0[0] - s * y0[1], s * y0[0] + c * y0[1]
    y1[2] += beta
    _, A = _integrate(cfg, basis, y0, 0.3)
    _, B = _integrate(cfg, basis, y1, 0.3)
    xr = c * A[:, 0] - s * A[:, 1]
    yr = s * A[:, 0] + c * A[:, 1]
    assert np.max(np.abs(B[:, 0] - xr)) <= 1e-9
    assert np.max(np.abs(B[:, 1] - yr)) <= 1e-9
    assert np.max(np.abs(B[:, 2] - beta - A[:, 2])) <= 1e-9
    assert np.max(np.abs(B[:, 3:] - A[:, 3:]) / (1.0 + np.abs(A[:, 3:]))) <= 1e-9


@pytest.mark.parametrize("psi0_deg", [0.0, 37.0])
def test_a_steady_modal_start_rolls_steadily(psi0_deg):
    """``initial.modal_start = "steady"``: the modes start on the travelling wave of steady rolling
    (solved at psi = 0 in the contact-following frame, turned to psi0 by rotating each cos/sin pair by
    n psi0), so without dissipation nothing moves but the rolling: over 1 s (the nutation's period is
    0.53 s) the normal force's range stays below 1e-10 of m g (measured 1.3e-11: 8e-9 N of 606 N, the
    integration's rtol 1e-10), theta's below 1e-12 rad (measured 6e-15) and the rim deflection's below
    1e-11 of itself (measured 6e-13). From rest the same disk's normal force swings from 185 to 989 N.
    At psi0 = 37 deg a pair rotated the wrong way is not steady."""
    from eulerdisk import simulate

    cfg = _free(7, initial__modal_start="steady", initial__psi0_deg=psi0_deg, run__t_end=1.0,
                run__output_dt=1e-3)
    c = simulate(cfg).columns
    N = c["normal_force"].values
    mg = cfg.mass * cfg.gravity.g
    assert np.ptp(N) < 1e-10 * mg and abs(np.mean(N) - mg) < 1e-9 * mg
    assert np.ptp(c["theta"].values) < 1e-12
    W = c["rim_deflection"].values
    assert abs(np.mean(W)) > 1e-4 and np.ptp(W) < 1e-11 * abs(np.mean(W))
    rest = simulate(cfg.replace({"initial.modal_start": "rest"})).columns["normal_force"].values
    assert np.ptp(rest) > 0.5 * mg


def test_a_steady_modal_start_is_only_for_the_free_plate_from_a_pseudosteady_state():
    for changes in ({"initial.modal_start": "steady"},  # the paraboloid
                    {"model.basis": "free-plate", "initial.mode": "axis", "initial.modal_start": "steady"},
                    {"model.basis": "free-plate", "initial.modal_start": "moving"}):
        with pytest.raises(ConfigError) as err:
            _cfg(**{k.replace(".", "__"): v for k, v in changes.items()})
        assert err.value.field == "initial.modal_start"


def test_a_shifted_spin_angle_with_rotated_mode_pairs_is_the_same_motion():
    """psi + D with each cos/sin pair rotated by n D describes the same deformed disk in space (the body
    frame turned by D about its normal): the motion in space is the same, psi stays shifted by D
    and the pairs rotated (to 1e-9 over 0.3 s). A rim function of the wrong member breaks it."""
    cfg = _free(4, dissipative=True)
    basis = build_basis(cfg)
    k = basis.k
    y0 = _state(cfg, basis, np.random.default_rng(14), q_scale=2e-5, qd_scale=5e-3, theta=math.radians(25.0))
    D = 0.9

    def rotated(y):
        z = y.copy()
        z[4] = y[4] + D
        for off in (5, 8 + k):
            for j, (mode, name) in enumerate(zip(basis.modes, basis.names)):
                if mode.n and name.endswith("cos"):
                    qc, qs = y[off + j], y[off + j + 1]
                    nd = mode.n * D
                    # w'(alpha) = w(alpha + D): the new body angle is the old one less D
                    z[off + j] = qc * math.cos(nd) + qs * math.sin(nd)
                    z[off + j + 1] = -qc * math.sin(nd) + qs * math.cos(nd)
        return z

    _, A = _integrate(cfg, basis, y0, 0.3)
    _, B = _integrate(cfg, basis, rotated(y0), 0.3)
    want = np.array([rotated(a) for a in A])
    assert np.max(np.abs(B - want) / (1.0 + np.abs(want))) <= 1e-9


# ------------------------------------------------------------------ the first-order contact
def _true_lowest(disk, y):
    """The deformed rim's lowest point (height, material velocity) by minimising its height over the
    rim angle (docs/modes.md's placement, no first-order step)."""
    k = disk.basis.k
    A = _rot(*y[2:5])
    R = disk.R
    q = y[5:5 + k]

    def height(alpha):
        W, _ = disk.rim(q, alpha)
        return (A @ np.array([R * math.cos(alpha), R * math.sin(alpha), W]))[2]

    a0 = -0.5 * math.pi - y[4]
    res = minimize_scalar(height, bracket=(a0 - 0.05, a0, a0 + 0.05), tol=1e-12)
    return disk.centre(y)[2] + res.fun, res.x


def test_the_first_order_contact_neglects_a_second_order_gap():
    """The true lowest point of the deformed rim is below the table by the kernel's neglected term
    ``W_a^2 cos^2 / (2 R sin theta)`` (to 2 % of it; measured 0.17 % and 0.08 %: the next term is of
    third order), which falls by 4 when the deflection halves (second order: measured 3.997, to 3 %)."""
    cfg = _free(4)
    basis = build_basis(cfg)
    pm = kernel_parameters(cfg)
    disk = Disk(cfg, basis)
    y = _state(cfg, basis, np.random.default_rng(21), q_scale=5e-4, theta=math.radians(20.0))
    k = basis.k
    gaps = []
    for scale in (1.0, 0.5):
        z = y.copy()
        z[5:5 + k] *= scale
        ud = np.empty(3 + k)
        info = np.empty(KM.N_INFO)
        KM.accelerations(z, pm, basis.shapes, ud, info)
        gap, _ = _true_lowest(disk, z)
        assert info[KM.I_SECOND] > 0
        assert gap == pytest.approx(-info[KM.I_SECOND], rel=2e-2)
        gaps.append(gap)
    assert gaps[0] / gaps[1] == pytest.approx(4.0, rel=3e-2)


# ------------------------------------------------------------------ configuration and result
def test_a_stiff_disk_with_the_modes_integrated_is_refused_before_it_starts():
    """The toy's modes ring at 12-45 kHz: its 300 s spin would take ~3e7 explicit steps; with
    solver.method = dop853 the run is refused with one line naming run.t_end, the longest span that
    fits and the quasi-static reduction (auto's choice for it: tests/test_modal_quasistatic.py), and
    that span is accepted."""
    from eulerdisk.modal import EXPLICIT_STEP_BUDGET, check_explicit_cost

    cfg = load_preset("toy").replace({"model.basis": "free-plate", "dissipation.sgn": "tanh",
                                      "contact.model": "rolling", "dissipation.model": "constant_moment",
                                      "dissipation.rolling_mu1": 0.0, "dissipation.rolling_mu2": 0.0,
                                      "dissipation.rolling_mu3": 0.0, "solver.method": "dop853"})
    basis = build_basis(cfg)
    with pytest.raises(ConfigError) as err:
        check_explicit_cost(cfg, basis)
    assert err.value.field == "run.t_end" and "solver.method = quasistatic" in str(err.value)
    assert "solver.method = radau" in str(err.value)
    t_max = EXPLICIT_STEP_BUDGET * 3.3 / (2 * math.pi * max(basis.frequencies_hz))
    check_explicit_cost(cfg.replace({"run.t_end": 0.99 * t_max}), basis)
    check_explicit_cost(_free(4), build_basis(_free(4)))  # the paper's disk: ~6e3 steps


@pytest.mark.parametrize("changes, field", [
    ({"model.basis": "free-plate"}, "dissipation.sgn"),  # the preset's exact law
    ({"model.basis": "free-plate", "dissipation.sgn": "tanh", "contact.model": "coulomb", "contact.mu": 0.5,
      "solver.method": "radau"}, "solver.method"),
    ({"model.basis": "free-plate", "dissipation.sgn": "tanh", "model.rigid": True}, "model.rigid"),
])
def test_what_the_free_plate_run_does_not_build_is_a_config_error(changes, field):
    from eulerdisk import simulate

    cfg = load_preset("pseudosteady").replace(changes)
    with pytest.raises(ConfigError) as err:
        simulate(cfg)
    assert err.value.field == field


@pytest.mark.parametrize("changes, field", [
    ({"model.modes": "2,0"}, "model.modes"),  # not with the paraboloid
    ({"model.basis": "free-plate", "model.modes": "1,0"}, "model.modes"),  # a rigid-body motion
    ({"model.basis": "free-plate", "model.modes": "2,0 2,0"}, "model.modes"),
    ({"model.basis": "free-plate", "model.modes": "two"}, "model.modes"),
    ({"model.basis": "free-plate", "model.n_modes": 0}, "model.n_modes"),
    ({"model.basis": "free-plate", "model.n_modes": 2.5}, "model.n_modes"),
    ({"model.basis": "free-plate", "model.n_modes": 3, "model.modes": "2,0"}, "model.n_modes"),
    ({"model.n_modes": 3}, "model.n_modes"),
    ({"dissipation.modal_damping": 0.01}, "dissipation.modal_damping"),
    ({"model.basis": "free-plate", "dissipation.modal_damping": -0.01}, "dissipation.modal_damping"),
    ({"model.basis": "plate"}, "model.basis"),
])
def test_bad_basis_fields_name_the_field(changes, field):
    with pytest.raises(ConfigError) as err:
        load_preset("pseudosteady").replace(changes)
    assert err.value.field == field


def test_modes_by_list_and_by_count():
    cfg = _cfg(model__basis="free-plate", model__modes=["2,0", "0,1", "3,0"])
    assert cfg.model.modes == "2,0 0,1 3,0"
    b = build_basis(cfg)
    assert b.names == ("q_2_0_cos", "q_2_0_sin", "q_0_1_cos", "q_3_0_cos", "q_3_0_sin")
    assert b.shapes.shape == (5, 7)
    default = build_basis(_cfg(model__basis="free-plate"))
    assert default.names[-2:] == ("q_1_1_cos", "q_1_1_sin") and default.k == 7
    assert build_basis(_cfg(model__basis="free-plate", model__n_modes=2)).k == 3
    again = Config.from_dict(tomllib.loads(cfg.to_toml()))
    assert again.model.modes == cfg.model.modes
    counted = _cfg(model__basis="free-plate", model__n_modes=3)
    assert Config.from_dict(tomllib.loads(counted.to_toml())).model.n_modes == 3


def test_a_free_plate_run_writes_its_modes(tmp_path):
    """A short run: one variable per modal coordinate with units, the rim deflection at P, the strain
    energy per mode summing to the elastic energy, the summary's basis, and the NetCDF round trip."""
    from eulerdisk import Result, simulate

    cfg = _cfg(model__basis="free-plate", model__n_modes=2, run__t_end=0.2)
    r = simulate(cfg)
    assert r.status == "completed"
    ds = r.dataset
    for name in ("q_2_0_cos", "q_2_0_sin", "q_0_1_cos"):
        assert ds[name].attrs["units"] == "m"
        assert ds[name + "_dot"].attrs["units"] == "m/s"
    assert ds["rim_deflection"].attrs["units"] == "m"
    total = sum(ds["strain_energy_" + n].values for n in ("q_2_0_cos", "q_2_0_sin", "q_0_1_cos"))
    assert np.allclose(total, ds["elastic_energy"].values, rtol=1e-14, atol=0)
    assert "w1" not in ds
    s = r.summary
    assert s["basis"] == "free-plate" and s["basis_coordinates"] == ["q_2_0_cos", "q_2_0_sin", "q_0_1_cos"]
    assert s["energy_balance_error_rel"] < 1e-9
    assert 0 < s["max_rim_deflection_m"] < 2e-3
    path = tmp_path / "r.nc"
    r.to_netcdf(path)
    back = Result.from_netcdf(path)
    assert np.array_equal(back.dataset["q_2_0_sin"].values, ds["q_2_0_sin"].values)


def test_the_basis_rows_are_the_plates_energies():
    """Each free-plate row's modal mass and stiffness against the plate's energy integrals by
    quadrature (``plate.energy_integrals``: kinetic and strain energy of the shape, the independent
    Rayleigh route), to 1e-10 (measured 1e-14); the damping ``2 zeta omega m``; the paraboloid's K
    against its closed form; the cos and sin members equal."""
    cfg = _cfg(model__basis="free-plate", model__n_modes=6, dissipation__modal_damping=0.01)
    b = build_basis(cfg)
    d = cfg.disk
    for row, mode in zip(b.shapes, b.modes):
        mass, stiffness = plate.energy_integrals(mode, d.radius, d.thickness, d.density, d.youngs_modulus,
                                                 d.poisson_ratio)
        assert row[KM.SHAPE_MASS] == pytest.approx(mass, rel=1e-10)
        assert row[KM.SHAPE_STIFFNESS] == pytest.approx(stiffness, rel=1e-10)
        assert row[KM.SHAPE_DAMPING] == pytest.approx(2 * 0.01 * mode.omega * mass, rel=1e-12)
        assert row[KM.SHAPE_RIM] == 1.0 and abs(row[KM.SHAPE_MEAN]) <= 1e-12 * cfg.mass
    m = cfg.mass
    E, c, rho, nu, R = d.youngs_modulus, d.thickness, d.density, d.poisson_ratio, d.radius
    assert paraboloid_stiffness(cfg) == pytest.approx(2 * m * E * c**2 / (3 * rho * (1 - nu) * R**4), rel=1e-14)


# ------------------------------------------------------------------ linearised rolling frequencies
def test_linearised_rolling_frequencies_are_the_simulated_spectrums():
    """The free-plate model linearised about steady rolling at 20 deg (no dissipation; the contact
    frame, in which the travelling load stands still: ``analysis.linear.linear_modes_modal``) against
    the spectrum of a simulated motion started near that steady rolling, in the same frame: each
    linearised frequency has a spectral peak within 1 % of it (issue 9). 8 s sampled at 0.1 ms
    (Hann window, zero-padded, the peak interpolated: 0.02 Hz resolution, 1 % of the nutation's
    1.9 Hz). Measured: 2.3e-4 for the nutation (about the spectrum's resolution), below 8e-6 for the
    seven others (the contact's bounce at 32.95 Hz, the modes as the contact sees them)."""
    from eulerdisk.analysis.linear import _pairs, linear_modes_modal, steady_state_modal

    cfg = _free(4)
    basis = build_basis(cfg)
    k = basis.k
    st = steady_state_modal(cfg)
    freqs = linear_modes_modal(cfg, st) / (2 * math.pi)
    assert freqs.size == 1 + k  # theta and each modal coordinate
    rng = np.random.default_rng(5)
    y0 = st.y.copy()
    y0[3] += 1e-4
    y0[5:5 + k] += rng.normal(size=k) * 2e-7
    y0[8 + k:8 + 2 * k] += rng.normal(size=k) * 2e-4
    y0[6 + k] += 1e-3
    dt = 1e-4
    t, Y = _integrate(cfg, basis, y0, 8.0, out_dt=dt, rtol=1e-11)
    # to the contact frame: each pair turned by n psi back to psi = 0
    Z = Y[:, 5:5 + k].copy()
    for jc, js, n in _pairs(basis):
        c, s = np.cos(n * Y[:, 4]), np.sin(n * Y[:, 4])
        # z = R(D) q with D = -psi: z_c = q_c cos(nD) + q_s sin(nD), z_s = -q_c sin(nD) + q_s cos(nD)
        Z[:, jc] = Y[:, 5 + jc] * c - Y[:, 5 + js] * s
        Z[:, js] = Y[:, 5 + jc] * s + Y[:, 5 + js] * c
    series = [Y[:, 3]] + [Z[:, j] for j in range(k)]
    n_fft = 1 << 22
    f = np.fft.rfftfreq(n_fft, dt)
    spec = sum(np.abs(np.fft.rfft((x - x.mean()) * np.hanning(x.size), n_fft)) / np.ptp(x) for x in series)
    for f0 in freqs:
        window = (f >= 0.97 * f0) & (f <= 1.03 * f0)
        i = np.nonzero(window)[0][np.argmax(spec[window])]
        a, b, c = np.log(spec[i - 1:i + 2])
        peak = f[i] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0])
        assert abs(peak - f0) <= 0.01 * f0, (f0, peak)


def test_modes_command_lists_the_free_plate_models_rolling_frequencies(capsys):
    """``eulerdisk modes --json`` with the free-plate basis: the plate's rows and the model's rolling
    ones (the nutation first), those the linearisation gives; a free-plate config with the exact
    moment law still lists them (the conservative motion has no moment law)."""
    import json

    from eulerdisk.analysis.linear import linear_modes_modal
    from eulerdisk.cli import main

    assert main(["modes", "pseudosteady", "--set", "model.basis=free-plate", "--set", "model.n_modes=2",
                 "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    rolling = [r for r in rows if r["rolling"]]
    assert rolling[0]["mode"] == "nutation (theta)" and len(rolling) == 4
    want = linear_modes_modal(_free(2)) / (2 * math.pi)
    assert np.allclose([r["frequency_hz"] for r in rolling], want, rtol=1e-6)
    assert [r["mode"] for r in rows if not r["rolling"]][:2] == ["(2,0)", "(0,1)"]


def test_the_animation_draws_the_deformed_plate_with_its_nodal_lines(tmp_path):
    """A free-plate run animates (GIF): the deflection field of the modes, exaggerated so that the
    largest rim deflection is 12 % of the radius, and its zero level drawn (contourpy)."""
    from eulerdisk import simulate
    from eulerdisk.analysis.animate import _nodal_lines, animate, auto_exaggeration

    r = simulate(_cfg(model__basis="free-plate", model__n_modes=2, run__t_end=0.3))
    ex = auto_exaggeration(r)
    peak = np.max(np.abs(r.dataset["rim_deflection"].values))
    assert 0.05 * 0.5 <= ex * peak <= 0.2 * 0.5
    info = animate(r, tmp_path / "a.gif", fps=10, speed=1.0, t_start=0.1, t_end=0.3, dpi=40)
    assert info.frames == 3 and (tmp_path / "a.gif").stat().st_size > 0

    class Axes:  # records what is drawn
        def __init__(self):
            self.lines = []

        def plot(self, x, y, z, **kw):
            self.lines.append(np.stack([x, y, z], axis=1))
            return [None]

    ax = Axes()
    rr = np.linspace(0, 0.5, 13)
    aa = np.linspace(0, 2 * np.pi, 97)
    RR, AA = np.meshgrid(rr, aa)
    _nodal_lines(ax, rr, aa, np.cos(2 * (AA - np.pi / 2)) * RR**2, 1.0, np.eye(3), np.zeros(3))
    # cos(2 alpha): two nodal diameters, at body angles +-45 deg and +-135 deg
    pts = np.concatenate(ax.lines)
    body_angle = np.arctan2(pts[:, 1], pts[:, 0])
    r = np.hypot(pts[:, 0], pts[:, 1])
    on = r > 0.05
    assert np.all(np.abs(np.cos(2 * body_angle[on])) < 1e-2)


def test_a_free_plate_result_plays_its_rim_deflection(tmp_path):
    """``eulerdisk sound`` on a free-plate result: the rim's deflection at P by default (no w1 there:
    asking for it is a one-line error naming the signals the result has)."""
    from eulerdisk import simulate
    from eulerdisk.analysis.sound import make_sound
    from eulerdisk.cli import main

    r = simulate(_cfg(model__basis="free-plate", model__n_modes=2, run__t_end=1.0))
    s = make_sound(r, "rim_deflection", speed=1.0, pitch=20.0)
    assert s.samples.size > 0 and np.max(np.abs(s.samples)) > 0
    with pytest.raises(ConfigError) as err:
        make_sound(r, "w1")
    assert "rim_deflection" in str(err.value)
    path = tmp_path / "r.nc"
    r.to_netcdf(path)
    assert main(["sound", str(path), "--speed", "1", "--pitch", "20"]) == 0
    assert (tmp_path / "sound_rim_deflection.wav").exists()
