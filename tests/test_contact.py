"""Unilateral contact with Coulomb friction (docs/contact.md): physics checks, each able to fail.

Tolerances: the runs use the presets' rtol = 1e-10, atol = 1e-12; quantities the equations
keep exactly (horizontal momentum on a frictionless table, the centre's parabola in flight) are
checked to round-off accumulated over the run (1e-10 of the scale), the energy balance to the
issue's 1e-8 relative.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import NO_DISSIPATION, rotation_matrix
from disk_quadrature import fields

import eulerdisk
from eulerdisk.config import ConfigError, parameter_vector
from eulerdisk.core import contact as CT
from eulerdisk.core import layout as LY
from eulerdisk.core.free import I_NORMAL, N_INFO, free_accelerations

COULOMB = {"contact.model": "coulomb"}


def _drop(e: float, mu: float, rigid: bool = True, t_end: float = 0.3, theta0: float = 20.0):
    """The paper's disk at rest, tilted, released 1 cm above the table."""
    return eulerdisk.load_preset("pseudosteady").replace({
        **COULOMB, **NO_DISSIPATION, "contact.mu": mu, "contact.restitution": e, "initial.mode": "axis",
        "initial.omega_axis": 0.0, "initial.gap": 0.01, "initial.theta0_deg": theta0, "run.t_end": t_end,
        "run.output_dt": 1e-3, "model.rigid": rigid})


# ----------------------------------------------------------------------------------------------
# mu large: the rolling result; mu = 0: no horizontal force
# ----------------------------------------------------------------------------------------------
def test_large_mu_gives_the_rolling_result_over_case_a(pseudosteady):
    rolling = eulerdisk.simulate(pseudosteady).dataset
    coulomb = eulerdisk.simulate(pseudosteady.replace({**COULOMB, "contact.mu": 1e6}))
    ds = coulomb.dataset
    assert coulomb.summary["slip_onset_s"] is None and coulomb.summary["first_flight_s"] is None
    assert np.all(ds.contact_state.values == 0)
    assert ds.sizes["t"] == rolling.sizes["t"]
    for name in ("theta", "normal_force", "w1"):
        scale = float(np.max(np.abs(rolling[name].values)))
        assert np.max(np.abs(ds[name].values - rolling[name].values)) <= 1e-10 * scale, name


@pytest.mark.parametrize("sgn", ["exact", "tanh"])
def test_frictionless_table_keeps_the_horizontal_momentum(pseudosteady, sgn):
    """mu = 0: the centre of mass moves uniformly in x, y (no horizontal force ever acts); the
    paper's disk from a pseudosteady launch with b = 0.1 m (its centre moving), for 1 s.

    The sliding state integrates the contact point's velocity v_P, not x1', y1' (docs/contact.md),
    so x1' = v_P - (the rotation's part) carries the integrator's error, not only round-off: its
    drift falls with the tolerance (exact law: 2.5e-8, 1.1e-9, 2.6e-11 m/s at rtol 1e-8, 1e-10,
    1e-12; tanh: 6.7e-9, 1.5e-10, 3.8e-12). Checked at rtol 1e-12 against 1e-10 of the scale (a
    margin of 40), and the drift must fall at least 10x from rtol 1e-10 to 1e-12: a horizontal
    force in the model (a wrong sliding row) would not fall with the tolerance."""
    cfg = pseudosteady.replace({**COULOMB, "contact.mu": 0.0, "initial.b": 0.1, "run.t_end": 1.0,
                                "run.output_dt": 1e-3, "model.rigid": True, "dissipation.sgn": sgn})
    drifts = []
    for rtol in (1e-10, 1e-12):
        r = eulerdisk.simulate(cfg.replace({"solver.rtol": rtol, "solver.atol": 1e-2 * rtol}))
        ds = r.dataset
        assert r.status == "completed"
        assert np.all(ds.contact_state.values == 1)  # it slides from the start
        assert np.max(np.abs(ds.Fx.values)) == 0 and np.max(np.abs(ds.Fy.values)) == 0
        t = ds.t.values
        rim_speed = cfg.disk.radius * float(np.max(np.abs(ds.psi_dot.values)))  # the scale of x1', y1'
        drifts.append(max(float(np.max(np.abs(ds[v].values - ds[v].values[0]))) for v in ("x1_dot", "y1_dot")))
        assert r.summary["energy_balance_error_rel"] < 1e-8
    for x, v in (("x1", "x1_dot"), ("y1", "y1_dot")):
        drift = ds[x].values - ds[x].values[0] - ds[v].values[0] * t
        assert np.max(np.abs(drift)) < 1e-10 * cfg.disk.radius, x
    assert drifts[1] < 1e-10 * rim_speed, drifts
    assert drifts[1] < 0.1 * drifts[0], drifts


def test_frictionless_steady_precession_matches_its_closed_form(pseudosteady):
    """On a frictionless table a rigid disk whose centre stands still precesses steadily at
    ``theta0`` if ``phi' sin(theta) (I3 omega3 - I1 phi' cos(theta)) = -m g R cos(theta)``
    (angular momentum about the centre turning with ``phi'``; ``I1 = m R^2/4``, ``I3 = m R^2/2``,
    ``omega3 = phi' cos(theta) + psi'``): integrated from that state, theta and the rates stay put."""
    cfg = pseudosteady.replace({**COULOMB, **NO_DISSIPATION, "contact.mu": 0.0, "model.rigid": True})
    p = parameter_vector(cfg)
    p[LY.P_RIGID] = 1.0
    R, g = cfg.disk.radius, cfg.gravity.g
    th, phid = math.radians(20.0), 3.0
    omega3 = phid * math.cos(th) / 2 - 2 * g * math.cos(th) / (R * phid * math.sin(th))
    psid = omega3 - phid * math.cos(th)
    yf = np.array([0.0, 0.0, R * math.sin(th), 0.0, th, 0.0, 0.0, 0.0, 0.0, 0.0, phid, 0.0, psid, 0.0])
    q = CT.with_state(p, LY.SLIDING)
    y = CT.from_free(yf, LY.SLIDING, 0.0, 0.0, q)
    from scipy.integrate import solve_ivp

    from eulerdisk.core.integrate import rhs

    def f(_t, yy):
        dy = np.empty_like(yy)
        rhs(np.ascontiguousarray(yy), q, True, dy)
        return dy

    sol = solve_ivp(f, (0, 2.0), y, method="DOP853", rtol=1e-12, atol=1e-14)
    assert sol.success
    assert np.max(np.abs(sol.y[3] - th)) < 1e-10
    assert np.max(np.abs(sol.y[8] - phid)) < 1e-9 * phid
    assert np.max(np.abs(sol.y[10] - psid)) < 1e-9 * abs(psid)
    # the twin: a psi' 1 % off the closed form is not steady
    y2 = y.copy()
    y2[10] *= 1.01
    sol2 = solve_ivp(f, (0, 2.0), y2, method="DOP853", rtol=1e-12, atol=1e-14)
    assert np.max(np.abs(sol2.y[3] - th)) > 1e-4


# ----------------------------------------------------------------------------------------------
# flight
# ----------------------------------------------------------------------------------------------
def _angular_momentum_about_centre(ds, cfg, i):
    """Rigid thin disk: ``H = A diag(I1, I1, I3) A^T omega``, ``omega`` from the Euler rates."""
    m, R = cfg.mass, cfg.disk.radius
    A = rotation_matrix(ds.phi.values[i], ds.theta.values[i], ds.psi.values[i])
    phi = ds.phi.values[i]
    e_z = np.array([0, 0, 1.0])
    e1 = np.array([math.cos(phi), math.sin(phi), 0.0])
    omega = ds.phi_dot.values[i] * e_z + ds.theta_dot.values[i] * e1 + ds.psi_dot.values[i] * A[:, 2]
    inertia = A @ np.diag([m * R**2 / 4, m * R**2 / 4, m * R**2 / 2]) @ A.T
    return inertia @ omega


@pytest.mark.parametrize("rigid", [True, False])
def test_flight_is_a_parabola_with_constant_angular_momentum(pseudosteady, rigid):
    cfg = pseudosteady.replace({**COULOMB, **NO_DISSIPATION, "contact.mu": 0.5, "initial.gap": 0.1,
                                "initial.gap_rate": 1.0, "run.t_end": 0.1, "run.output_dt": 1e-3,
                                "model.rigid": rigid})
    r = eulerdisk.simulate(cfg)
    ds = r.dataset
    assert r.status == "completed" and np.all(ds.contact_state.values == 2)
    assert np.all(ds.normal_force.values == 0) and np.all(ds.gap.values > 0)
    t = ds.t.values
    g = cfg.gravity.g
    # the centre of mass: r1 + <f> w1 a3 = r1 + w1/2 a3
    a3 = np.stack([np.sin(ds.phi) * np.sin(ds.theta), -np.cos(ds.phi) * np.sin(ds.theta), np.cos(ds.theta)])
    cm = np.stack([ds.x1.values, ds.y1.values, ds.z1.values]) + 0.5 * ds.w1.values * a3
    a3d0 = None
    v0 = np.array([ds.x1_dot.values[0], ds.y1_dot.values[0], ds.z1_dot.values[0]])
    if not rigid:
        i0 = 0
        dphi, dth = ds.phi_dot.values[i0], ds.theta_dot.values[i0]
        ph, th = ds.phi.values[i0], ds.theta.values[i0]
        a3d0 = np.array([math.cos(ph) * math.sin(th) * dphi + math.sin(ph) * math.cos(th) * dth,
                         math.sin(ph) * math.sin(th) * dphi - math.cos(ph) * math.cos(th) * dth,
                         -math.sin(th) * dth])
        v0 = v0 + 0.5 * (ds.w1_dot.values[0] * a3[:, 0] + ds.w1.values[0] * a3d0)
    expected = cm[:, :1] + v0[:, None] * t + np.array([0, 0, -0.5 * g])[:, None] * t**2
    assert np.max(np.abs(cm - expected)) < 1e-10 * cfg.disk.radius
    if rigid:
        H0 = _angular_momentum_about_centre(ds, cfg, 0)
        for i in range(0, ds.sizes["t"], 10):
            assert np.linalg.norm(_angular_momentum_about_centre(ds, cfg, i) - H0) < 1e-10 * np.linalg.norm(H0)
    assert r.summary["energy_balance_error_rel"] < 1e-8


# ----------------------------------------------------------------------------------------------
# impact
# ----------------------------------------------------------------------------------------------
def _falling_state(cfg, theta_deg: float, vz: float, vx: float = 0.0, thd: float = 0.0, psid: float = 0.0):
    R = cfg.disk.radius
    th = math.radians(theta_deg)
    return np.array([0.0, 0.0, R * math.sin(th), 0.3, th, 0.1, 0.0, vx, 0.0, vz, 0.0, thd, psid, 0.0])


@pytest.mark.parametrize("e", [0.0, 0.5, 1.0])
def test_frictionless_impact_restitution_and_its_closed_form_loss(e):
    """A rigid disk falling without rotation at a tilt onto a frictionless table: ``v_n+ = -e v_n-``
    and the kinetic energy lost is ``(1 - e^2) m_eff v_n-^2 / 2`` with the effective mass at P
    ``m_eff = m / (1 + 4 cos^2(theta))`` (the impulse turns the disk about the line of nodes,
    ``I1 = m R^2 / 4``, arm ``R cos(theta)``)."""
    cfg = _drop(e, 0.0)
    p = parameter_vector(cfg)
    for theta_deg in (10.0, 30.0, 60.0):
        yf = _falling_state(cfg, theta_deg, -1.3)
        imp = CT.impact(yf, p, e, rigid=True)
        assert imp.vn_before == pytest.approx(-1.3, rel=1e-14)
        assert imp.vn_after == pytest.approx(-e * imp.vn_before, rel=1e-12, abs=1e-14)
        th = math.radians(theta_deg)
        m_eff = cfg.mass / (1 + 4 * math.cos(th) ** 2)
        assert imp.loss == pytest.approx(0.5 * (1 - e**2) * m_eff * 1.3**2, rel=1e-11, abs=1e-12 * cfg.mass)
        assert imp.impulse[0] == 0 and imp.impulse[1] == 0
        if e < 1:  # the twin: a point mass's loss (the rotation forgotten) is off by (1 + 4 cos^2)
            assert 0.5 * (1 - e**2) * cfg.mass * 1.3**2 > 1.2 * imp.loss


def test_impacts_with_friction_stay_in_the_cone_and_lose_energy():
    cfg = _drop(0.5, 0.3)
    p = parameter_vector(cfg)
    rng = np.random.default_rng(8)
    stuck = slipped = capped = 0
    for _ in range(200):
        yf = _falling_state(cfg, rng.uniform(5, 80), -rng.uniform(0.1, 2), vx=rng.normal(0, 1),
                            thd=rng.normal(0, 3), psid=rng.normal(0, 10))
        if CT.contact_velocity(yf, p)[2] >= 0:  # P not moving into the table: no impact
            continue
        for e in (0.0, 0.5, 1.0):
            imp = CT.impact(yf, p, e, rigid=True)
            lam = imp.impulse
            assert lam[2] > 0
            assert math.hypot(lam[0], lam[1]) <= 0.3 * lam[2] * (1 + 1e-12)
            assert imp.loss >= -1e-12 * CT.total_energy(yf, p)
            if imp.capped:  # Newton's law would have created energy (Kane): the energy is conserved
                assert not imp.stuck and imp.loss == pytest.approx(0.0, abs=1e-10 * CT.total_energy(yf, p))
                assert 0 <= imp.vn_after < -e * imp.vn_before
                capped += 1
            else:
                assert imp.vn_after == pytest.approx(-e * imp.vn_before, rel=1e-10, abs=1e-12)
            stuck += imp.stuck
            slipped += not imp.stuck
    assert stuck > 0 and slipped > 0  # both branches of the impact law were exercised
    assert capped < 0.05 * (stuck + slipped)


@pytest.mark.parametrize("e", [0.0, 0.5])
def test_a_dropped_disk_bounces_settles_and_balances_its_energy(e):
    r = eulerdisk.simulate(_drop(e, 0.0, t_end=0.6))
    ds = r.dataset
    s = r.summary
    assert s["first_flight_s"] == 0.0 and ds.contact_state.values[0] == 2
    assert s["n_impacts"] >= 1
    assert s["energy_balance_error_rel"] < 1e-8
    # the impacts' losses are in the balance: energy + dissipated is conserved across them
    lost = float(np.sum(ds.event_energy_loss.values))
    assert lost > 0
    assert ds.impact_loss.values[-1] == pytest.approx(lost, rel=1e-12)
    # frictionless: the centre does not move sideways
    assert np.max(np.abs(ds.x1.values - ds.x1.values[0])) < 1e-12
    # never through the table: the impact event fires at gap = -1e-12 R
    assert np.min(ds.gap.values) > -2e-12 * 0.5
    if e > 0:  # a converging sequence of bounces, the flights shrinking by ~e
        times = ds.event_time.values[ds.event_kind.values == 3]
        assert times.size >= 3


# ----------------------------------------------------------------------------------------------
# stick -> slip
# ----------------------------------------------------------------------------------------------
def test_slip_starts_where_rolling_first_needs_mu():
    """The toy (rigid, to save time) with mu = 0.3: sliding starts at the instant the rolling
    run's |F_t|/N first reaches 0.3 (the rolling run stopped there by run.mu_max), to 1e-6 s."""
    base = eulerdisk.load_preset("toy").replace({"model.rigid": True, "run.t_end": 24.3, "run.output_dt": 1e-3})
    rolling = eulerdisk.simulate(base.replace({"contact.model": "rolling", "run.mu_max": 0.3}))
    assert rolling.status == "slip"
    t_need = rolling.summary["t_final_s"]
    ratio = rolling.dataset.friction_ratio.values
    assert ratio[-1] == pytest.approx(0.3, rel=1e-9) and np.all(ratio[:-1] < 0.3)
    coulomb = eulerdisk.simulate(base.replace({**COULOMB, "contact.mu": 0.3}))
    assert coulomb.summary["slip_onset_s"] == pytest.approx(t_need, abs=1e-6)
    assert coulomb.summary["energy_balance_error_rel"] < 1e-8
    ds = coulomb.dataset
    sliding = ds.contact_state.values == 1
    assert sliding.any()
    # while sliding the friction force is mu N
    ratio_s = ds.friction_ratio.values[sliding]
    assert np.max(np.abs(ratio_s - 0.3)) < 1e-12


def test_a_launch_that_needs_more_than_mu_starts_sliding(pseudosteady):
    cfg = pseudosteady.replace({**COULOMB, "contact.mu": 1e-3, "run.t_end": 0.2, "model.rigid": True})
    r = eulerdisk.simulate(cfg)
    assert r.dataset.contact_state.values[0] == 1
    assert r.summary["slip_onset_s"] == 0.0 and r.summary["time_sliding_s"] > 0


# ----------------------------------------------------------------------------------------------
# Newton's laws by quadrature in sliding and flight
# ----------------------------------------------------------------------------------------------
def _momenta(yf, cfg):
    names = ("x1", "y1", "z1", "phi", "theta", "psi", "w1")
    state = {n: np.array(yf[i]) for i, n in enumerate(names)}
    state.update({n + "_dot": np.array(yf[7 + i]) for i, n in enumerate(names)})
    pos, vel, W = fields(state, cfg.disk.radius, cfg.disk.thickness, thickness=False)
    rho = cfg.disk.density
    lin = rho * vel @ W
    ang = rho * np.cross(pos.T, vel.T).T @ W
    cm = (pos @ W) / W.sum()
    return lin, ang, cm


@pytest.mark.parametrize("state", [LY.SLIDING, LY.FLIGHT])
def test_newtons_laws_by_quadrature(pseudosteady, state):
    """The momenta of the disk's material points (quadrature, an independent route) change at
    the rate the external forces say: gravity, and in sliding the contact force
    ``N (-mu s, 1)`` at P and the dissipative moment."""
    cfg = pseudosteady.replace({**COULOMB, "contact.mu": 0.4, "dissipation.sgn": "tanh", "dissipation.sgn_width": 0.5})
    p = parameter_vector(cfg)
    q = CT.with_state(p, state)
    rng = np.random.default_rng(3)
    R = cfg.disk.radius
    for _ in range(5):
        th = rng.uniform(0.2, 1.2)
        yf = np.array([rng.normal(), rng.normal(), R * math.sin(th) + (0.05 if state == LY.FLIGHT else 0.0),
                       rng.uniform(0, 6), th, rng.uniform(0, 6), rng.normal(0, 1e-3),
                       rng.normal(0, 0.3), rng.normal(0, 0.3), 0.0, rng.normal(0, 2), rng.normal(0, 0.5),
                       rng.normal(0, 5), rng.normal(0, 0.05)])
        if state == LY.SLIDING:
            yf[9] = R * math.cos(th) * yf[11]
        qdd = np.empty(7)
        info = np.empty(N_INFO)
        free_accelerations(yf, q, state, False, 0.6, 0.8, qdd, info)
        h = 1e-6
        plus, minus = yf.copy(), yf.copy()
        plus[:7] += h * yf[7:] + 0.5 * h * h * qdd
        plus[7:] += h * qdd
        minus[:7] += -h * yf[7:] + 0.5 * h * h * qdd
        minus[7:] -= h * qdd
        lp, ap, _ = _momenta(plus, cfg)
        lm, am, _ = _momenta(minus, cfg)
        dlin = (lp - lm) / (2 * h)
        dang = (ap - am) / (2 * h)
        _, _, cm = _momenta(yf, cfg)
        m, g = cfg.mass, cfg.gravity.g
        force = np.array([0.0, 0.0, -m * g])
        torque = np.cross(cm, force)
        if state == LY.SLIDING:
            N, mu = info[I_NORMAL], info[6]
            F = N * np.array([-mu * info[4], -mu * info[5], 1.0])
            rP = yf[:3] + R * np.array([math.sin(yf[3]) * math.cos(th), -math.cos(yf[3]) * math.cos(th),
                                        -math.sin(th)])
            eps = cfg.dissipation.sgn_width
            phi, psid, phid, thd = yf[3], yf[12], yf[10], yf[11]
            e1 = np.array([math.cos(phi), math.sin(phi), 0.0])
            e2 = np.array([-math.sin(phi), math.cos(phi), 0.0])
            e3 = np.array([0.0, 0.0, 1.0])
            d = cfg.dissipation
            M = -(d.d1 * math.tanh(thd / eps) * e1 + d.d2 * math.tanh(-psid * math.sin(th) / eps) * e2
                  + d.d3 * math.tanh((phid + psid * math.cos(th)) / eps) * e3)
            force = force + F
            torque = torque + np.cross(rP, F) + M
        scale_f = m * g
        assert np.linalg.norm(dlin - force) < 1e-6 * scale_f
        assert np.linalg.norm(dang - torque) < 1e-6 * scale_f * R


# ----------------------------------------------------------------------------------------------
# bad input
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("changes, field", [
    ({"contact.model": "coulomb", "contact.mu": -0.1}, "contact.mu"),
    ({"contact.model": "coulomb"}, "contact.mu"),
    ({"contact.model": "coulomb", "contact.mu": 0.3, "contact.restitution": 1.5}, "contact.restitution"),
    ({"contact.model": "coulomb", "contact.mu": 0.3, "contact.restitution": -0.1}, "contact.restitution"),
    ({"contact.model": "coulomb", "contact.mu": 0.3, "contact.mu_kinetic": 0.4}, "contact.mu_kinetic"),
    ({"contact.model": "slippery"}, "contact.model"),
    ({"contact.model": "coulomb", "contact.mu": 0.3, "run.mu_max": 0.3}, "run.mu_max"),
    ({"initial.gap": 0.01}, "initial.gap"),
    ({"contact.model": "coulomb", "contact.mu": 0.3, "initial.gap_rate": -1.0}, "initial.gap_rate"),
])
def test_bad_contact_input_names_the_field(pseudosteady, changes, field):
    with pytest.raises(ConfigError) as err:
        pseudosteady.replace(changes)
    assert err.value.field == field
    assert "allowed" in str(err.value) and "\n" not in str(err.value)


def test_bad_contact_input_on_the_command_line_exits_2(tmp_path):
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "eulerdisk", "run", "pseudosteady", "--out", str(tmp_path / "o"),
                        "--set", "contact.model=coulomb", "--set", "contact.mu=0.3",
                        "--set", "contact.restitution=2"], capture_output=True, text=True)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "contact.restitution" in lines[0] and "[0, 1]" in lines[0]
    assert "Traceback" not in r.stderr


def test_sliding_normal_force_is_the_z1_row():
    """The normal force of the sliding equations is Newton's vertical law for the centre of mass
    (a second route: m (z_cm'' + g) from the accelerations)."""
    cfg = eulerdisk.load_preset("pseudosteady").replace({**COULOMB, "contact.mu": 0.4})
    p = parameter_vector(cfg)
    q = CT.with_state(p, LY.SLIDING)
    R = cfg.disk.radius
    th = 0.4
    yf = np.array([0, 0, R * math.sin(th), 0.2, th, 0.1, 1e-4, 0.1, 0.05, R * math.cos(th) * 0.3, 4.0, 0.3, -8.0, 0.01])
    qdd = np.empty(7)
    info = np.empty(N_INFO)
    free_accelerations(yf, q, LY.SLIDING, False, 1.0, 0.0, qdd, info)
    # z_cm = z1 + (w1/2) cos(theta): its second derivative
    w1, w1d, thd = yf[6], yf[13], yf[11]
    zcm_dd = (qdd[2] + 0.5 * (qdd[6] * math.cos(th) - 2 * w1d * math.sin(th) * thd
                              - w1 * (math.cos(th) * thd**2 + math.sin(th) * qdd[4])))
    assert info[I_NORMAL] == pytest.approx(cfg.mass * (zcm_dd + cfg.gravity.g), rel=1e-10)


def _slide_from_rest(cfg, slip_dir, t_stop):
    """Integrate (Radau, as the driver does) one sliding segment from the rolling launch state of
    ``cfg`` with ``v_P = 0`` and the onset direction ``slip_dir``, until an event or ``t_stop``:
    ``(status, t, y, p)``."""
    from eulerdisk.core import integrate as I
    from eulerdisk.simulation import _Stepper, initial_state

    p = parameter_vector(cfg)
    p[LY.P_RIGID] = 1.0
    yf = CT.to_free(initial_state(cfg), LY.ROLLING, p)[0]
    q = CT.with_state(p, LY.SLIDING, slip_dir)
    q[LY.P_V_POLAR] = math.inf
    y = CT.from_free(yf, LY.SLIDING, 0.0, 0.0, q)
    y[6:8] = 0.0
    f = np.empty_like(y)
    I.rhs(y, q, True, f)
    st = _Stepper("radau", y, f, q, True, 1e-10, 1e-12)
    out_t, out_y, counters = np.empty(64), np.empty((64, LY.N_FLIGHT)), np.zeros(3, dtype=np.int64)
    code, t, _h, _k = st.chunk(0.0, y, f, st.h, t_stop, t_stop, 10**6, q, True, 1e-10, 1e-12, np.inf, 0.0, 0.0,
                               1.0, out_t, out_y, 0, counters, *st.extra)
    return code, t, y, q


def test_a_slip_that_fails_is_a_stick(pseudosteady):
    """A slip started where the friction rolling needs is inside the cone (the paper's rigid disk at
    launch needs |F_t|/N = 0.0023, mu = 0.01) does not grow: mu N decelerates v_P back through 0.
    It never reaches v_stick, so the stick event is not armed; the failed-slip event ends it (status
    SLIP: a stick) when v_P has reversed by v_blend / 2 against the onset direction, within a few
    v_blend / |a_P| (|a_P| ~ mu g ~ 0.1 m/s^2, v_blend = 2.2e-9 m/s: ~1e-7 s). Without it the blended
    direction (v_P + v_blend s0) / |...| is undefined at v_P = -v_blend s0 and the step size
    collapses there (the toy with mu = 0.5 at 74.27 s). With mu below the friction rolling needs,
    the same start slips on along s0: no stick. (The raw stepper with the regularised moment law:
    the exact law's modes are chosen by the simulation driver, not by the stepper.)"""
    from eulerdisk.core import integrate as I
    from eulerdisk.simulation import initial_state

    cfg = pseudosteady.replace({**COULOMB, "contact.mu": 0.01, "model.rigid": True, "dissipation.sgn": "tanh"})
    p = parameter_vector(cfg)
    p[LY.P_RIGID] = 1.0
    yf = CT.to_free(initial_state(cfg), LY.ROLLING, p)[0]
    lam = CT.rolling_force(yf, p, True)
    s0 = -lam[:2] / math.hypot(lam[0], lam[1])
    assert math.hypot(lam[0], lam[1]) < 0.3 * cfg.contact.mu * lam[2]  # inside the cone
    code, t, y, q = _slide_from_rest(cfg, s0, 1e-3)
    assert code == I.SLIP and 0 < t < 1e-5
    v_blend, v_stick = q[LY.P_V_BLEND], q[LY.P_V_STICK]
    assert float(y[6:8] @ s0) == pytest.approx(-0.5 * v_blend, rel=1e-6)
    assert math.hypot(y[6], y[7]) < v_stick
    # the friction then settles it back on rolling
    state, _, _ = CT.settle(CT.to_free(y, LY.SLIDING, q)[0], p, True)
    assert state == LY.ROLLING
    # outside the cone (mu = 0.001 < 0.0023) the same start slips on
    code, t, y, _ = _slide_from_rest(cfg.replace({"contact.mu": 0.001}), s0, 1e-4)
    assert code == I.COMPLETED and t == pytest.approx(1e-4) and float(y[6:8] @ s0) > v_stick


def test_a_launch_into_a_painleve_state_ends_inconsistent(pseudosteady, monkeypatch):
    """Painleve's paradox exists for the disk: the rigid paper's disk at theta = 60 deg sliding along
    -e2 with mu = 2 has a negative normal compliance (-0.024 1/kg: more friction pushes it into the
    table less). The compliance event is armed only above 0, so a run that started there would
    integrate a meaningless state: the driver checks the launch and ends the run at once with status
    ``inconsistent``. No launch of the presets slides there (the friction rolling needs at 60 deg is
    0.36 of the normal force, far inside mu = 2): ``settle`` is made to return that sliding state, as a launch needing
    more friction would."""
    cfg = pseudosteady.replace({**COULOMB, "contact.mu": 2.0, "model.rigid": True, "initial.theta0_deg": 60.0,
                                "initial.b": 0.5, "run.t_end": 0.01})
    p = parameter_vector(cfg)
    p[LY.P_RIGID] = 1.0
    from eulerdisk.simulation import initial_state

    yf = CT.to_free(initial_state(cfg), LY.ROLLING, p)[0]
    down = (0.0, -1.0)
    assert CT.sliding_contact(yf, p, True, down)[1] == pytest.approx(-0.0237, abs=5e-4)
    assert CT.sliding_contact(yf, p, True, (0.0, 1.0))[1] > 0  # the other way it is consistent
    monkeypatch.setattr(CT, "settle", lambda yf_, p_, rigid: (LY.SLIDING, yf_, down))
    r = eulerdisk.simulate(cfg)
    assert r.status == "inconsistent" and "at launch" in r.summary["message"]
    assert r.dataset.sizes["t"] == 1 and r.dataset.contact_state.values[0] == 1


# ----------------------------------------------------------------------------------------------
# slip -> stick: a closed form
# ----------------------------------------------------------------------------------------------
def test_an_upright_disk_sliding_without_spin_sticks_at_its_closed_form_time(pseudosteady):
    """An upright rigid disk (theta = 90 deg, an equilibrium) sliding in its plane at u0 without
    spin: friction -mu m g decelerates the centre and spins the disk up about its axis
    (``I3 = m R^2 / 2``), so the slip velocity of P falls at ``3 mu g``: rolling starts at
    ``t* = u0 / (3 mu g)`` with the centre at ``2 u0 / 3`` (the sliding equations, integrated
    here by scipy's DOP853 with an event on the slip speed)."""
    from scipy.integrate import solve_ivp

    from eulerdisk.core.integrate import rhs

    mu, u0 = 0.25, 1.2
    cfg = pseudosteady.replace({**COULOMB, **NO_DISSIPATION, "contact.mu": mu, "model.rigid": True})
    p = parameter_vector(cfg)
    p[LY.P_RIGID] = 1.0
    q = CT.with_state(p, LY.SLIDING)
    R, g = cfg.disk.radius, cfg.gravity.g
    yf = np.array([0.0, 0.0, R, 0.0, math.pi / 2, 0.0, 0.0, u0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    y = CT.from_free(yf, LY.SLIDING, 0.0, 0.0, q)
    assert y[6] == pytest.approx(u0) and y[7] == 0.0

    def f(_t, yy):
        dy = np.empty_like(yy)
        rhs(np.ascontiguousarray(yy), q, True, dy)
        return dy

    def slip(_t, yy):
        return yy[6] - 1e-9 * u0

    slip.terminal = True
    slip.direction = -1
    t_star = u0 / (3 * mu * g)
    sol = solve_ivp(f, (0, 2 * t_star), y, method="DOP853", rtol=1e-12, atol=1e-14, events=slip)
    assert sol.status == 1
    assert sol.t_events[0][0] == pytest.approx(t_star, rel=1e-8)
    yf_end = CT.to_free(sol.y_events[0][0], LY.SLIDING, q)[0]
    assert yf_end[7] == pytest.approx(2 * u0 / 3, rel=1e-8)
    assert yf_end[4] == pytest.approx(math.pi / 2, abs=1e-9)  # still upright
    # friction work = the kinetic energy lost: m u0^2/2 - (m (2u0/3)^2/2 + I3 (2u0/(3R))^2/2) = m u0^2/6
    assert sol.y_events[0][0][13] == pytest.approx(cfg.mass * u0**2 / 6, rel=1e-8)


# ----------------------------------------------------------------------------------------------
# the independent route: smooth friction converges to the exact law
# ----------------------------------------------------------------------------------------------
SMOOTH_SPEEDS = (1e-3, 1e-4, 1e-5, 1e-6)


def test_smooth_friction_converges_to_the_exact_law(pseudosteady):
    """The paper's disk (rigid) with mu = 0.01 for 1 s slips at 0.30 s, sticks at 0.46 s and slips
    again at 0.78 s (exact law, events). The same with the smooth law -mu N tanh(|v_P|/v_eps)
    v_P/|v_P| on Radau converges to it as v_eps -> 0, at first order (the tanh law creeps at
    slip speeds ~ v_eps where the exact one sticks): theta at 1 s within 1e-6 rad at
    v_eps = 1e-6 m/s, the error falling by >= 5x per decade. The table is in docs/contact.md."""
    base = pseudosteady.replace({**COULOMB, "contact.mu": 0.01, "run.t_end": 1.0, "run.output_dt": 1e-3,
                                 "model.rigid": True})
    exact = eulerdisk.simulate(base)
    kinds = list(exact.dataset.event_kind.values)
    assert kinds[:3] == [0, 1, 0]  # slip, stick, slip
    theta = exact.dataset.theta.values[-1]
    errors = []
    for v_eps in SMOOTH_SPEEDS:
        smooth = eulerdisk.simulate(base.replace({"contact.friction": "tanh", "contact.tanh_speed": v_eps,
                                                  "solver.method": "radau"}))
        assert smooth.dataset.event_time.size == 0 or 1 not in smooth.dataset.event_kind.values  # never sticks
        assert smooth.summary["energy_balance_error_rel"] < 1e-8
        errors.append(abs(smooth.dataset.theta.values[-1] - theta))
    for coarse, fine in zip(errors, errors[1:]):
        assert fine < coarse / 5
    assert errors[-1] < 1e-6


def test_the_bending_mode_is_damped_in_flight(pseudosteady):
    """A deformable disk thrown up without rotation, its bending mode excited (w1 = 0.1 mm): the
    energy falls by the structural damping's work, integral of beta w1'^2 dt (trapezoid over the
    samples, 60 per period of the mode), and nothing else acts on the energy in flight."""
    beta = 100.0
    cfg = pseudosteady.replace({**COULOMB, **NO_DISSIPATION, "dissipation.beta": beta, "contact.mu": 0.5,
                                "initial.mode": "axis", "initial.omega_axis": 0.0, "initial.gap": 0.05,
                                "initial.gap_rate": 0.5, "initial.w1": 1e-4, "run.t_end": 0.05,
                                "run.output_dt": 1e-5})
    r = eulerdisk.simulate(cfg)
    ds = r.dataset
    assert r.status == "completed" and np.all(ds.contact_state.values == 2)
    e = ds.energy.values
    work = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(ds.t.values)
                                            * (beta * ds.w1_dot.values[1:] ** 2 + beta * ds.w1_dot.values[:-1] ** 2))])
    assert work[-1] > 0.05 * ds.elastic_energy.values[0]  # the damping matters over the run
    assert np.max(np.abs(e[0] - e - work)) < 1e-3 * work[-1]
    assert r.summary["energy_balance_error_rel"] < 1e-8


# ----------------------------------------------------------------------------------------------
# both solvers; the quasi-static reduction in every state
# ----------------------------------------------------------------------------------------------
def test_radau_and_dop853_agree_through_slip_and_stick():
    """The toy (rigid) with mu = 0.3 through its first slip (24.11 s), stick (25.37 s) and slip
    (25.38 s), on each integrator: the same events, at the same instants, and the same state
    (theta to 1e-8 rad). The first slip agrees to 1e-9 s; the stick (and the slip after it) ends a creeping
    slip (|v_P| ~ 1e-4 m/s) that decelerates slowly, so a slip-velocity error dv of the order
    of the tolerances over 1.25 s of sliding (~1e-9 m/s) moves it by dv / |a_P| (~1e-6 s): 1e-5 s."""
    base = eulerdisk.load_preset("toy").replace({**COULOMB, "contact.mu": 0.3, "model.rigid": True,
                                                 "run.t_end": 25.45, "run.output_dt": 1e-3})
    runs = [eulerdisk.simulate(base.replace({"solver.method": m})) for m in ("dop853", "radau")]
    for r in runs:
        assert r.status == "completed" and r.summary["energy_balance_error_rel"] < 1e-8
    a, b = (r.dataset for r in runs)
    assert a.sizes["event"] == b.sizes["event"] >= 2
    assert list(a.event_kind.values) == list(b.event_kind.values)
    dt = np.abs(a.event_time.values - b.event_time.values)
    assert dt[0] < 1e-9 and dt[1] < 1e-5 and dt[2] < 1e-5
    assert np.max(np.abs(a.theta.values - b.theta.values)) < 1e-8


def test_the_quasi_static_bending_is_continuous_through_slip_onset():
    """The toy on its default method (the quasi-static reduction): w1 at the sliding samples comes
    from the unreduced equations (``outputs.quasi_static_free_w1``), at the rolling ones from the
    reduced (``quasi_static_w1``): with mu_kinetic = mu the accelerations are continuous at slip
    onset, so the two must join there, to the change of w1 over one sample. (Not w1': it follows
    the jerk, which jumps at the onset, where the friction stops following the demand.)"""
    cfg = eulerdisk.load_preset("toy").replace({**COULOMB, "contact.mu": 0.3, "run.t_end": 24.2,
                                                "solver.method": "quasistatic", "run.output_dt": 1e-4})
    r = eulerdisk.simulate(cfg)
    assert r.summary["method"] == "quasistatic"
    ds = r.dataset
    state = ds.contact_state.values
    i = int(np.argmax(state == 1))  # the first sliding sample
    assert i > 2 and state[i - 1] == 0
    w1 = ds.w1.values
    step = abs(w1[i - 1] - w1[i - 2])  # the change over one sample while rolling
    assert abs(w1[i] - w1[i - 1]) < 3 * step + 1e-15
    assert np.all(np.isfinite(ds.w1_dot.values))
    assert np.all(np.isfinite(w1)) and np.max(np.abs(w1)) < cfg.disk.thickness


# ----------------------------------------------------------------------------------------------
# the command line and the files
# ----------------------------------------------------------------------------------------------
def test_eulerdisk_run_writes_the_contact_outputs(tmp_path):
    """`eulerdisk run` of a dropped disk that bounces and lands: result.nc carries the contact
    variables and the events (read back by Result.from_netcdf), summary.json the contact keys."""
    import json

    from eulerdisk.cli import main
    from eulerdisk.result import Result

    out = tmp_path / "o"
    code = main(["run", "pseudosteady", "--out", str(out), "--quiet", "--no-figures",
                 "--set", "contact.model=coulomb", "--set", "contact.mu=0.3", "--set", "contact.restitution=0.5",
                 "--set", "initial.mode=axis", "--set", "initial.omega_axis=0", "--set", "initial.gap=0.01",
                 "--set", "run.t_end=0.2", "--set", "run.output_dt=1e-3", "--set", "model.rigid=true"])
    assert code == 0
    s = json.loads((out / "summary.json").read_text())
    for key in ("contact_model", "slip_onset_s", "first_flight_s", "n_impacts", "time_sliding_s",
                "time_in_flight_s", "min_normal_force_N"):
        assert key in s, key
    assert s["contact_model"] == "coulomb" and s["first_flight_s"] == 0.0 and s["n_impacts"] >= 1
    r = Result.from_netcdf(out / "result.nc")
    ds = r.dataset
    assert ds.contact_state.attrs["flag_meanings"] == "rolling sliding flight"
    assert ds.event_state_after.attrs["flag_meanings"] == "rolling sliding flight"  # the contact states
    assert list(ds.contact_state.attrs["flag_values"]) == [0, 1, 2]
    assert ds.sizes["event"] == len(ds.event_time) >= 1
    assert ds.event_kind.attrs["flag_meanings"].split()[3] == "impact"
    for name in ("gap", "slip_velocity_x", "slip_velocity_y", "friction_work", "impact_loss"):
        assert ds[name].attrs["units"] in ("m", "m/s", "J"), name
    assert np.all(ds.gap.values[ds.contact_state.values == 2] > -1e-9)


def test_an_accumulation_of_events_ends_a_run_by_the_zeno_rule():
    """``core.contact.zeno_message``, the rule both contact drivers (the rigid disk's and the modes')
    and the exact moment law's events share: ZENO_EVENTS events within ZENO_WINDOW_S end the run; one
    fewer, or the same number spread a little wider, do not."""
    from eulerdisk.core import contact as CT

    n, w = CT.ZENO_EVENTS, CT.ZENO_WINDOW_S
    t = 1.0
    packed = [t - 0.9 * w * (1 - i / n) for i in range(n)]
    message = CT.zeno_message(packed, t, "contact events", "docs/contact.md")
    assert message is not None and message.startswith(f"{n} contact events within") and "docs/contact.md" in message
    assert CT.zeno_message(packed[1:], t, "contact events", "docs/contact.md") is None
    spread = [t - 1.1 * w * (1 - i / n) for i in range(n)]
    assert CT.zeno_message(spread, t, "contact events", "docs/contact.md") is None
