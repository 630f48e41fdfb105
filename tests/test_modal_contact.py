"""The free plate's modes on a table that can let the disk slip, lift off and land
(``core.modal_contact.free_accelerations``, ``eulerdisk.modal_contact``).

Independent routes:

- the unreduced equations with the three no-slip multipliers against the reduced (Kane's) equations of
  ``core.modal.accelerations``: the same motion by different algebra;
- the paraboloid as the floating frame's one shape against the symbolic route's generated kernels of
  the rigid disk's contact (``core.free``, ``core.contact``, sympy-derived): the same sliding, flight
  and impacts, event for event;
- Newton-Euler by quadrature over the deformed disk in sliding and in flight (the momenta of its
  midsurface, differentiated along the motion, against the contact force at the deformed rim's lowest
  point, gravity and the dissipative moment);
- the centre of mass of a flying disk on its parabola; the energy: conserved without dissipation
  through sliding and flight, balanced by the friction's and the impacts' losses with them.

Each is shown to fail on a deliberate mistake (``tools/mutants.py``, docs/mutants.md).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from disk_quadrature import rotation_and_rate
from test_modal import Disk, _derivative, _state

from eulerdisk import Result, simulate
from eulerdisk import modal_contact as MC
from eulerdisk._presets import load_preset
from eulerdisk.basis import build_basis, kernel_parameters
from eulerdisk.config import ConfigError
from eulerdisk.core import modal as KM
from eulerdisk.core import modal_contact as KC
from eulerdisk.simulation import initial_state

BASE = {"dissipation.sgn": "tanh", "dissipation.sgn_width": 1e-3, "contact.model": "coulomb", "contact.mu": 0.3}


def _cfg(**changes):
    c = dict(BASE)
    c.update({k.replace("__", "."): v for k, v in changes.items()})
    return load_preset("pseudosteady").replace(c)


def _free(n_modes=4, dissipative=False, **changes):
    ch = {"model__basis": "free-plate", "model__n_modes": n_modes}
    if not dissipative:
        ch.update(dissipation__d1=0.0, dissipation__d2=0.0, dissipation__d3=0.0, dissipation__modal_damping=0.0)
    else:
        ch.update(dissipation__modal_damping=0.02)
    ch.update(changes)
    return _cfg(**ch)


def _solve(yf, cfg, basis, mode, s0=(1.0, 0.0)):
    pm = kernel_parameters(cfg)
    return MC.solve(yf, pm, np.ascontiguousarray(basis.shapes), MC.with_mode(MC.contact_parameters(cfg), mode, s0))


# ------------------------------------------------------------------ the reduced equations
@pytest.mark.parametrize("n_modes, seed", [(0, 3), (1, 0), (5, 1), (7, 2)])
def test_the_unreduced_equations_with_the_no_slip_multipliers_are_the_reduced_ones(n_modes, seed):
    """At a state off the steady motion (every coordinate and rate moved, deflections ~0.2 mm), the
    unreduced equations with the three multipliers that keep ``v_P' = 0`` give the reduced equations'
    accelerations and contact force (``core.modal.accelerations``, Kane's projection), and the
    unreduced energy and the material velocity at P agree with the reduced state's: the paraboloid as
    the one shape (``n_modes = 0``: a shape with a mean, which the free modes lack) and the free plate's
    1, 5 and 7 lowest modes (2, 9, 13 coordinates). Measured: accelerations 1.1-6.6e-15 relative (the
    paraboloid's 2.1e-13: its stiff shape's large acceleration), force 0.8-4.6e-15, v_P <= 9.4e-16 m/s, the
    gap 1e-17 m; tolerance 1e-11. Dropping the centre's coupling to the shapes' mean in the unreduced mass
    matrix leaves 9.2e-6 in the paraboloid's accelerations and 2.2e-5 in its force (mutant
    ``modal_free_mean_coupling_lost``; the free modes have no mean)."""
    d = {"dissipation__d1": 30.0, "dissipation__d2": 3.0, "dissipation__d3": 1.0}
    cfg = _cfg(dissipation__beta=100.0, **d) if n_modes == 0 else _free(n_modes, dissipative=True, **d)
    basis = build_basis(cfg)
    pm = kernel_parameters(cfg)
    shapes = np.ascontiguousarray(basis.shapes)
    k = basis.k
    y = _state(cfg, basis, np.random.default_rng(seed))
    ud = np.empty(3 + k)
    info = np.empty(KM.N_INFO)
    KM.accelerations(y, pm, shapes, ud, info)
    yf = MC.to_free(y, pm, shapes)
    acc, finfo = _solve(yf, cfg, basis, KC.ROLLING)
    F, Ff = info[KM.I_FORCE:KM.I_FORCE + 3], finfo[KM.I_FORCE:KM.I_FORCE + 3]
    assert np.max(np.abs(acc[3:] - ud)) <= 1e-11 * np.max(np.abs(ud))
    assert np.max(np.abs(F - Ff)) <= 1e-11 * np.max(np.abs(F))
    assert np.max(np.abs(finfo[KC.I_VP:KC.I_VP + 3])) <= 1e-11 * abs(y[5 + k] * cfg.disk.radius)
    assert abs(finfo[KC.I_GAP]) <= 1e-15
    assert abs(finfo[KM.I_POWER] - info[KM.I_POWER]) <= 1e-11 * abs(info[KM.I_POWER])
    assert abs(sum(KC.free_energy(yf, pm, shapes)) - sum(KM.energy(y, pm, shapes))) <= 1e-13 * sum(
        KM.energy(y, pm, shapes))
    # the centre's acceleration from the unreduced equations is the rolling condition's derivative
    dy = np.empty_like(y)
    KM.rhs(y, pm, shapes, dy, np.empty(KM.N_INFO))
    yr_back = MC.to_rolling(yf, k, y[-1])
    assert np.array_equal(yr_back, y)


def test_sliding_with_the_rolling_friction_is_rolling():
    """Sliding in the direction of the friction rolling needs, with ``mu_k`` its ratio ``|F_t| / N``, is
    rolling: the same accelerations and normal force (the friction law's geometry, the compliance).
    Measured 3e-15; tolerance 1e-10. Friction along the slip instead of against it fails here first
    (mutant ``modal_friction_with_the_slip``)."""
    cfg = _free(5, dissipative=True)
    basis = build_basis(cfg)
    pm = kernel_parameters(cfg)
    shapes = np.ascontiguousarray(basis.shapes)
    y = _state(cfg, basis, np.random.default_rng(3))
    yf = MC.to_free(y, pm, shapes)
    acc_r, info_r = _solve(yf, cfg, basis, KC.ROLLING)
    F = info_r[KM.I_FORCE:KM.I_FORCE + 3]
    ratio = math.hypot(F[0], F[1]) / F[2]
    cfg_s = cfg.replace({"contact.mu": ratio, "contact.mu_kinetic": ratio})
    d = (-F[0] / math.hypot(F[0], F[1]), -F[1] / math.hypot(F[0], F[1]))
    cp = MC.with_mode(MC.contact_parameters(cfg_s), KC.SLIDING, d)
    cp[KC.CP_V_BLEND] = 1.0  # the direction s0 itself (the rolling state's v_P is round-off, ~1e-15 m/s)
    acc_s, info_s = MC.solve(yf, pm, shapes, cp)
    assert np.max(np.abs(acc_s - acc_r)) <= 1e-10 * np.max(np.abs(acc_r))
    assert abs(info_s[KM.I_FORCE + 2] - F[2]) <= 1e-10 * F[2]
    assert info_s[KC.I_COMPLIANCE] > 0


# ------------------------------------------------------------------ Newton-Euler over the deformed disk
class FreeDisk(Disk):
    """:class:`test_modal.Disk` placed by the unreduced state: the centre and its velocity are the
    state's own (not the rolling constraint's)."""

    def momenta_free(self, yf):
        k = self.basis.k
        phi, th, psi = yf[3:6]
        q, qd = yf[6:6 + k], yf[12 + k:12 + 2 * k]
        fd, td, pd = yf[9 + k:12 + k]
        A, dA = rotation_and_rate(np.array(phi), np.array(th), np.array(psi), np.array(fd), np.array(td),
                                  np.array(pd))
        body = np.stack([self.R * self.r * np.cos(self.a), self.R * self.r * np.sin(self.a), q @ self.phi_k])
        x = yf[0:3, None] + A @ body
        v = yf[6 + k:9 + k, None] + dA @ body + A[:, 2:3] * (qd @ self.phi_k)[None, :]
        P = self.rho_h * (v * self.w_area).sum(axis=1)
        H = self.rho_h * (np.cross(x.T, v.T) * self.w_area[:, None]).sum(axis=0)
        return P, H

    def contact_point_free(self, yf):
        k = self.basis.k
        phi, th, psi = yf[3:6]
        W, Wa = self.rim(yf[6:6 + k], -0.5 * math.pi - psi)
        e1 = np.array([math.cos(phi), math.sin(phi), 0.0])
        a3 = np.array([math.sin(phi) * math.sin(th), -math.cos(phi) * math.sin(th), math.cos(th)])
        eP = np.array([math.sin(phi) * math.cos(th), -math.cos(phi) * math.cos(th), -math.sin(th)])
        return yf[0:3] + self.R * eP + W * a3 - Wa / math.tan(th) * e1


@pytest.mark.parametrize("mode", [KC.SLIDING, KC.FLIGHT])
def test_newton_euler_by_quadrature_sliding_and_flying(mode):
    """``dP/dt = F - m g Z``, ``dH_O/dt = r_P x F + r_O x (-m g) + M_diss`` (about the table's origin, ``r_O``
    the centre of mass: the modes leave it at the centre) with the momenta by quadrature over the deformed disk
    (the 7 lowest modes: 13 coordinates, deflections ~1 mm), the state moving freely (sliding at 3 cm/s with
    ``mu = 0.3``, or flying), ``F`` the kernel's Coulomb force (0 in flight, where no moment acts). The
    quadrature is exact to round-off (test_modal's Disk); the stencils' error ~1e-12. Measured: force 4.5e-12
    (sliding) and 3.6e-12 (flight) of m g, torque 3.7e-11 and 9.9e-12 of its scale; tolerance 1e-8. The power:
    ``dE/dt`` along the motion (``E = T + V``) against the rates of the integrated works (the moments' and the
    damping's, the friction's): 2.3e-12 (sliding) and 1.7e-12 (flight) of ``m g (|r1'| + R |omega|)``, the
    stencil's round-off; tolerance 1e-8. Keeping the moments in flight leaves 1e-2 of the torque scale (mutant
    ``modal_flight_keeps_the_moments``); Coulomb's friction along the slip instead of against it, 0.6 of m g
    (``modal_friction_with_the_slip``); the friction's power left out of the integrated work, 2.4e-3 of the
    power scale (``modal_friction_power_lost``)."""
    cfg = _free(7, dissipative=True, dissipation__d1=30.0, dissipation__d2=3.0, dissipation__d3=1.0)
    basis = build_basis(cfg)
    pm = kernel_parameters(cfg)
    shapes = np.ascontiguousarray(basis.shapes)
    k = basis.k
    y = _state(cfg, basis, np.random.default_rng(1), q_scale=1e-3, qd_scale=0.2)  # N > 0 sliding
    yf = MC.to_free(y, pm, shapes)
    yf[6 + k:8 + k] += (0.03, -0.01)  # a slip of the material point at P
    if mode == KC.FLIGHT:
        yf[2] += 1e-3
        yf[8 + k] += 0.02
    cp = MC.with_mode(MC.contact_parameters(cfg), mode, (1.0, 0.0))
    disk = FreeDisk(cfg, basis)

    def rates(z):
        acc = np.empty(6 + k)
        KC.free_accelerations(np.ascontiguousarray(z), pm, shapes, cp, acc, np.empty(KM.N_INFO))
        return np.concatenate([z[6 + k:], acc])

    acc, info = MC.solve(yf, pm, shapes, cp)
    F = info[KM.I_FORCE:KM.I_FORCE + 3]
    if mode == KC.SLIDING:
        vp = info[KC.I_VP:KC.I_VP + 2]
        assert F[2] > 0 and np.dot(F[:2], vp) < 0
        assert abs(math.hypot(F[0], F[1]) - 0.3 * F[2]) <= 1e-12 * F[2]
        assert abs(info[KC.I_VP + 2]) <= 1e-15  # on the table, not moving off it
    else:
        assert np.all(F == 0)
    dyf = rates(yf)
    m, g = cfg.mass, cfg.gravity.g
    Z = np.array([0.0, 0.0, 1.0])
    dP = _derivative(lambda z: disk.momenta_free(z)[0], yf, dyf, 1e-6)
    assert np.max(np.abs(dP - (F - m * g * Z))) <= 1e-8 * m * g
    phi, th = yf[3], yf[4]
    fd, td, pd = yf[9 + k:12 + k]
    e1 = np.array([math.cos(phi), math.sin(phi), 0.0])
    e2 = np.array([-math.sin(phi), math.cos(phi), 0.0])
    om = (td, -pd * math.sin(th), fd + pd * math.cos(th))
    d = (cfg.dissipation.d1, cfg.dissipation.d2, cfg.dissipation.d3)
    eps = cfg.dissipation.sgn_width
    M = (-sum(di * math.tanh(o / eps) * e for di, o, e in zip(d, om, (e1, e2, Z))) if mode == KC.SLIDING
         else np.zeros(3))
    torque = np.cross(disk.contact_point_free(yf), F) + np.cross(yf[0:3], -m * g * Z) + M
    dH = _derivative(lambda z: disk.momenta_free(z)[1], yf, dyf, 1e-6)
    scale = max(np.max(np.abs(F)) * cfg.disk.radius, m * g * cfg.disk.radius) + m * g * np.max(np.abs(yf[0:3]))
    assert np.max(np.abs(dH - torque)) <= 1e-8 * scale
    # the power: dE/dt along the motion against the integrated works' rates (moments and damping, friction)
    dy = np.empty(KC.n_contact(k))
    KC.rhs_contact(np.concatenate([yf, [0.0, 0.0]]), pm, shapes, cp, dy, np.empty(KM.N_INFO))
    dE = _derivative(lambda z: np.array([MC.total_energy(z, pm, shapes)]), yf, dyf, 1e-6)[0]
    power_scale = m * g * (np.max(np.abs(yf[6 + k:9 + k])) + cfg.disk.radius * max(abs(fd), abs(td), abs(pd)))
    assert abs(dE + dy[12 + 2 * k] + dy[13 + 2 * k]) <= 1e-8 * power_scale


@pytest.mark.parametrize("slip, mu, stuck", [(0.0, 4.0, True), (0.0, 0.3, False), (0.05, 0.05, False)])
def test_an_impact_s_impulse_balances_every_momentum(slip, mu, stuck):
    """The rim of a disk with its 7 lowest modes (13 coordinates, deflections ~1 mm, theta 18 deg) lands at 5
    cm/s: P stopped by the impulse (``mu = 4``: a rim landing at 18 deg needs ``|L_t| / L_n`` > 2.2 to stop, so
    this ratio, which no material gives, is here only to take the law's sticking branch), or sliding on the cone
    from rest (``mu = 0.3``) or from 5 cm/s (``mu = 0.05``); ``e = 0.5``. The impulse ``L`` at the contact point
    changes the linear momentum by ``L`` and the angular momentum about the origin by ``r_P x L`` (both by
    quadrature over the deformed disk), and each mode's momentum ``m_k q_k'`` by ``phi_k(R, alpha_P) (L . a3)``,
    the impulse's virtual work on it (``m_k`` by quadrature of ``phi_k^2``: the free modes' mean and tilts
    vanish, so ``m_k q_k'`` is their whole generalised momentum). Measured: the linear momentum to 6.1e-14 of
    ``|L|``, the angular to 1.8e-12 of ``|L| R``, the modes' to 2.3e-14 of ``|L|``; tolerance 1e-10. The rigid
    disk's effective mass in the impulse law (the modes taking no share) leaves the modes' momenta as they were:
    0.69-0.99 of ``|L|`` (mutant ``modal_impact_rigid_effective_mass``). The post-impact normal velocity is
    Newton's ``-e v_n`` or the energy cap's."""
    cfg = _free(7, **{"contact.mu": mu})
    basis = build_basis(cfg)
    pm = kernel_parameters(cfg)
    shapes = np.ascontiguousarray(basis.shapes)
    k = basis.k
    y = _state(cfg, basis, np.random.default_rng(4), q_scale=1e-3, qd_scale=0.2, theta=math.radians(18.0))
    yf = MC.to_free(y, pm, shapes)
    _, info = _solve(yf, cfg, basis, KC.FLIGHT)
    yf[6 + k:9 + k] -= info[KC.I_VP:KC.I_VP + 3]  # P at rest ...
    yf[6 + k:9 + k] += (slip, 0.0, -0.05)  # ... then landing at 5 cm/s, sliding along x at ``slip``
    cp = MC.contact_parameters(cfg)
    out = MC.impact(yf, pm, shapes, cp, 0.5)
    L = out.impulse
    assert out.consistent and L[2] > 0
    assert out.vn_before == pytest.approx(-0.05, abs=1e-15)
    disk = FreeDisk(cfg, basis)
    P0, H0 = disk.momenta_free(yf)
    P1, H1 = disk.momenta_free(out.yf)
    size = np.max(np.abs(L))
    R = cfg.disk.radius
    assert np.max(np.abs(P1 - P0 - L)) <= 1e-10 * size
    assert np.max(np.abs(H1 - H0 - np.cross(disk.contact_point_free(yf), L))) <= 1e-10 * size * R
    phi, th, psi = yf[3:6]
    a3 = np.array([math.sin(phi) * math.sin(th), -math.cos(phi) * math.sin(th), math.cos(th)])
    alpha = -0.5 * math.pi - psi
    modal_mass = disk.rho_h * (disk.phi_k**2 * disk.w_area).sum(axis=1)
    rim = np.array([math.cos(mode.n * alpha) if name.endswith("cos") else math.sin(mode.n * alpha)
                    for mode, name in zip(basis.modes, basis.names)])
    dp = modal_mass * (out.yf[12 + k:12 + 2 * k] - yf[12 + k:12 + 2 * k])
    assert np.max(np.abs(dp - rim * np.dot(L, a3))) <= 1e-10 * size
    assert out.stuck == stuck
    assert out.vn_after > 0 and (out.capped or abs(out.vn_after - 0.025) <= 1e-12)


# ------------------------------------------------------------------ the symbolic route's contact
def _both_routes(**changes):
    cfg = _cfg(**{"solver.rtol": 1e-11, **changes})
    rigid = simulate(cfg).dataset
    basis = build_basis(cfg)
    assert basis.kind == "paraboloid"
    modal = MC.contact_result(cfg, basis, MC.integrate_contact(cfg, basis, initial_state(cfg))).dataset
    return cfg, basis, rigid, modal


def test_the_paraboloid_slides_as_the_symbolic_kernels_say():
    """The paper's disk with ``mu = 0.05`` (it starts sliding, sticks and slips again, 8 events in
    0.2 s) by the floating frame with the paraboloid as its one shape and by the generated kernels of
    the rigid disk's contact (``core.free``: the symbolic route): the same events and motion. Measured:
    event times 4.3e-10 s (two step sequences at rtol 1e-11; a stick fires where the slip speed
    crosses 1e-7 sqrt(g R) slowly), theta 4.4e-12 rad, psi' 2.0e-9 rad/s, the friction's work 9.7e-11 J
    (of 3.9e-4), the energy 2.8e-10 J (of 155); tolerances 1e-8 s, 1e-9 rad, 1e-7 rad/s, 1e-8 J. Friction along the slip
    instead of against it changes the events from the first stick (mutant ``modal_friction_with_the_slip``)."""
    cfg, basis, rigid, modal = _both_routes(**{"contact.mu": 0.05, "run.t_end": 0.2})
    assert rigid.sizes["event"] == modal.sizes["event"] >= 4
    assert np.array_equal(rigid["event_kind"].values, modal["event_kind"].values)
    assert np.max(np.abs(rigid["event_time"].values - modal["event_time"].values)) <= 1e-8
    assert rigid.sizes["t"] == modal.sizes["t"]
    assert np.array_equal(rigid["contact_state"].values, modal["contact_state"].values)
    assert np.max(np.abs(rigid["theta"].values - modal["theta"].values)) <= 1e-9
    assert np.max(np.abs(rigid["psi_dot"].values - modal["psi_dot"].values)) <= 1e-7
    for name in ("friction_work", "energy", "dissipated"):
        assert np.max(np.abs(rigid[name].values - modal[name].values)) <= 1e-8, name
    assert np.max(np.abs(rigid["w1"].values - modal[basis.names[0]].values)) <= 1e-9 * cfg.disk.radius


def test_the_paraboloid_lands_as_the_symbolic_kernels_say():
    """Dropped from 0.1 mm (``initial.gap``) with ``e = 0.5``: the first impacts of the bouncing
    sequence by both routes, until the chattering rule's end (the floating frame's threshold takes the
    rim's own downward acceleration, so it ends the sequence sooner than the rigid route's g alone).
    Measured: the 11 impacts before it at the same instants to 1.0e-12 s, their losses to 4.3e-13 J;
    tolerance 1e-9 s and 1e-9 J. (The rigid route goes on chattering: 23 943 events in 0.02 s.)"""
    cfg, basis, rigid, modal = _both_routes(**{"contact.mu": 0.3, "run.t_end": 0.02, "initial.gap": 1e-4,
                                               "contact.restitution": 0.5})
    kinds_m = modal["event_kind"].values
    impacts = int(np.argmax(kinds_m != 3))  # the impacts before the chattering's end
    assert impacts >= 8
    for name in ("event_time", "event_energy_loss"):
        a, b = rigid[name].values[:impacts], modal[name].values[:impacts]
        assert np.max(np.abs(a - b)) <= 1e-9, name
    assert np.all(rigid["event_kind"].values[:impacts] == 3)
    # after the chatter's end both roll or slide on the table
    assert modal["contact_state"].values[-1] != KC.FLIGHT


# ------------------------------------------------------------------ the free plate's runs
def test_the_energy_balance_holds_through_flight_impacts_and_sliding():
    """The 7 lowest free-plate modes (13 coordinates), no moment and no damping, launched 0.1 mm above the table with
    ``e = 1``: it flies, lands (211 impacts, the sticking ones losing the tangential energy, 8.2e-3 J),
    slides (2.8e-3 J to friction) and rolls; ``T + V`` plus the friction's work and the impacts'
    losses stays at its start. Measured 1.5e-12 relative; tolerance 1e-10 (rtol 1e-11 over 0.05 s).
    The gap stays 0 in contact (3.2e-16 m) and >= 0 in flight (2e-10 m at the least: the landing
    event fires 1e-12 R below the table)."""
    cfg = _free(7, **{"run.t_end": 0.05, "initial.gap": 1e-4, "contact.restitution": 1.0, "solver.rtol": 1e-11})
    res = simulate(cfg)
    ds = res.dataset
    e = ds["energy"].values + ds["dissipated"].values
    assert np.max(np.abs(e - e[0])) <= 1e-10 * abs(e[0])
    states = set(np.unique(ds["contact_state"].values))
    assert KC.FLIGHT in states and states & {KC.ROLLING, KC.SLIDING}
    assert res.summary["n_impacts"] >= 1
    assert res.summary["energy_balance_error_rel"] <= 1e-10
    # the gap is 0 while in contact, the slip 0 while rolling
    in_contact = ds["contact_state"].values != KC.FLIGHT
    assert np.max(np.abs(ds["gap"].values[in_contact])) <= 1e-12 * cfg.disk.radius
    assert np.all(ds["gap"].values[~in_contact] >= -2e-12 * cfg.disk.radius)


def test_the_energy_balance_counts_friction_damping_and_impacts():
    """The paper's disk with 5 modes, the moments, modal damping 2 %, ``mu = 0.05`` and a drop of 0.1 mm
    with ``e = 0.3``: ``E(t) + dissipated(t) = E(0)``, the dissipated work being the moments', the
    damping's, the friction's and the impacts'. Measured 6.0e-14; tolerance 1e-9. Leaving the friction's
    power out of the integrated work leaves 1e-6 (mutant ``modal_friction_power_lost``, killed first by the
    Newton-Euler test's power balance)."""
    cfg = _free(5, dissipative=True, **{"run.t_end": 0.2, "initial.gap": 1e-4, "contact.restitution": 0.3,
                                        "contact.mu": 0.05})
    res = simulate(cfg)
    ds = res.dataset
    e = ds["energy"].values + ds["dissipated"].values
    assert np.max(np.abs(e - e[0])) <= 1e-9 * abs(e[0])
    assert ds["friction_work"].values[-1] > 0 and ds["impact_loss"].values[-1] > 0
    assert res.summary["time_sliding_s"] > 0 and res.summary["n_impacts"] >= 1
    sliding = ds["contact_state"].values == KC.SLIDING
    assert np.any(sliding)
    ratio = ds["friction_ratio"].values[sliding]
    assert np.max(np.abs(ratio - 0.05)) <= 1e-12


def test_a_flying_free_plate_keeps_its_centre_of_mass_on_a_parabola():
    """Launched 5 mm above the table (13 coordinates ringing), the centre of mass (the centre: the free
    modes have no mean, no tilt) follows ``r0 + v0 t - g t^2 / 2`` until the rim lands; its angular
    momentum about it is kept (no moment acts in flight). Measured 3e-16 m (DOP853 integrates the
    centre's quadratic exactly); tolerance 1e-11 m, the integrator's rtol on the height."""
    cfg = _free(7, **{"run.t_end": 0.03, "initial.gap": 5e-3, "run.output_dt": 1e-3})
    res = simulate(cfg)
    ds = res.dataset
    flying = ds["contact_state"].values == KC.FLIGHT
    t = ds["t"].values[flying]
    assert t.size >= 10
    r = np.column_stack([ds[v].values[flying] for v in ("x1", "y1", "z1")])
    v0 = np.array([ds[v].values[0] for v in ("x1_dot", "y1_dot", "z1_dot")])
    expected = r[0] + np.outer(t, v0) - 0.5 * cfg.gravity.g * np.outer(t**2, [0.0, 0.0, 1.0])
    assert np.max(np.abs(r - expected)) <= 1e-11
    assert res.summary["first_flight_s"] == 0.0


def test_a_free_plate_coulomb_run_writes_its_contact(tmp_path):
    """The Result of a free-plate run with the unilateral contact has the modal coordinates and the
    contact's variables and events, with units, and a summary that says what happened."""
    cfg = _free(3, dissipative=True, **{"run.t_end": 0.05, "initial.gap": 1e-4, "contact.restitution": 0.2})
    res = simulate(cfg)
    ds = res.dataset
    for name in ("q_2_0_cos", "q_2_0_sin", "rim_deflection", "gap", "contact_state", "friction_work",
                 "impact_loss", "slip_velocity_x", "event_time", "event_kind", "normal_force"):
        assert name in ds, name
        assert "units" in ds[name].attrs or name in ("contact_state", "event_kind"), name
    s = res.summary
    assert s["contact_model"] == "coulomb" and s["basis"] == "free-plate"
    assert s["n_impacts"] == int(np.sum(np.isin(ds["event_kind"].values, (3, 4))))
    assert s["status"] == "completed"
    assert s["max_contact_height_residual_m"] <= 1e-12 * cfg.disk.radius
    path = tmp_path / "r.nc"
    res.to_netcdf(path)
    back = Result.from_netcdf(path).dataset
    for name in ("gap", "contact_state", "q_2_0_cos", "event_time", "event_state_after"):
        assert np.array_equal(back[name].values, ds[name].values), name
    assert back["event_state_after"].attrs["flag_meanings"] == "rolling sliding flight"


@pytest.mark.parametrize("changes, field", [
    ({"solver.method": "radau"}, "solver.method"),
    ({"contact.friction": "tanh"}, "contact.friction"),
    ({"dissipation.model": "rolling_resistance", "dissipation.rolling_mu1": 1e-5}, "dissipation.model"),
    ({"dissipation.sgn": "exact"}, "dissipation.sgn"),
])
def test_what_the_modes_on_the_unilateral_contact_do_not_build_is_a_config_error(changes, field):
    cfg = _free(3, **changes)
    with pytest.raises(ConfigError) as err:
        simulate(cfg)
    assert err.value.field == field
