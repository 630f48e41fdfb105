"""The exact (set-valued) dry-friction moments, ``dissipation.sgn = "exact"`` (core.stick,
docs/dissipation.md: "The exact moment law").

Each check can fail: the regularised runs must converge to the exact one at the derived rate; a
sticking component must keep ``omega . e_i = 0`` to round-off, with the closed-form motion that
this implies for the rigid disk; slip must start at the instant the required moment reaches its
bound; the moments may only dissipate; Newton-Euler's angular-momentum balance must hold with the
stored moment (a sticking component's multiplier), at sticking and slipping states.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import eulerdisk
from eulerdisk.config import parameter_vector
from eulerdisk.core import layout as LY
from eulerdisk.core import stick as ST
from eulerdisk.core._generated import reduced_unit_moments
from eulerdisk.core.integrate import rhs
from eulerdisk.result import Result
from eulerdisk.simulation import _run_compiled, initial_state


def _exact(cfg, **changes):
    return cfg.replace({"dissipation.sgn": "exact", **changes})


@pytest.fixture(scope="module")
def theta16(pseudosteady):
    """theta(16 s) of the paper's case A with the exact law and with tanh of several widths."""
    cache = {}

    def run(sgn, eps=1e-5):
        if (sgn, eps) not in cache:
            r = eulerdisk.simulate(pseudosteady.replace({"dissipation.sgn": sgn, "dissipation.sgn_width": eps}))
            assert r.summary["status"] == "completed"
            cache[sgn, eps] = float(r.columns["theta"].values[-1])
        return cache[sgn, eps]

    return run


def test_sticking_multiplier_is_the_moment_that_holds_the_rate(pseudosteady):
    """The sticking solve against its closed form, no integration: with the generated reduced
    equations ``Mr u' = fr`` (the kernels' own d_i are 0 under the exact law), the moment about
    ``e_i`` that keeps ``d omega_i/dt = B_i . u' + r_i = 0`` is ``m_i = -(r_i + B_i . Mr^-1 fr) /
    (B_i . Mr^-1 B_i)``, and ``u' = Mr^-1 (fr + m_i B_i)``; at the launch state of case A with a
    nutation (theta' = 0.3 rad/s, so that r_2, r_3 act), for each component sticking alone (the
    others without a bound). Tolerance 1e-10 relative (round-off of 4 x 4 solves)."""
    from eulerdisk.core._generated import reduced_system

    for comp in range(3):
        cfg = _exact(pseudosteady, **{"dissipation.d1": 0.0, "dissipation.d2": 0.0, "dissipation.d3": 0.0})
        p = parameter_vector(cfg)
        y = initial_state(cfg)
        y[7] = 0.3
        p[LY.P_D_EXACT + comp] = 1e6
        p[LY.P_MOMENT_MODE + comp] = ST.MODE_STICK
        ud, m, info = np.empty(4), np.empty(3), np.empty(2)
        assert ST.exact_accelerations(y, p, False, ud, m, info)
        Mr, fr = np.empty((4, 4)), np.empty(4)
        reduced_system(y, p, Mr, fr)
        Mr = np.triu(Mr) + np.triu(Mr, 1).T
        B, r = np.empty((4, 3)), np.empty(3)
        ST.moment_axes(y, B, r)
        b = B[:, comp]
        m_closed = -(r[comp] + b @ np.linalg.solve(Mr, fr)) / (b @ np.linalg.solve(Mr, b))
        ud_closed = np.linalg.solve(Mr, fr + m_closed * b)
        assert m[comp] == pytest.approx(m_closed, rel=1e-10)
        assert np.allclose(ud, ud_closed, rtol=1e-10, atol=1e-10 * np.abs(ud_closed).max())
        assert abs(m[comp]) > 1.0  # a moment is needed: the check is not of 0 against 0


def test_moment_axes_are_the_generated_unit_moments(pseudosteady):
    """``core.stick.moment_axes`` (written by hand) against the symbolic route: the generated unit
    moments are ``G[:, i] = -sgn(omega_i) B[:, i]`` (tanh of width 1e-300: the sign itself), and
    ``r_i = dB_i/dt . u`` against a central difference of ``B_i(theta(t)) . u`` along the flow
    (``d omega_i/dt = B_i . u' + r_i``), at states of a run. Tolerances: round-off, 1e-14 of the
    entries; 1e-9 for the difference (h = 1e-5 s: truncation (h theta')^2 / 6 ~ 1e-13 relative,
    round-off 1e-16 |psi'| / h ~ 1e-10 rad/s^2)."""
    cfg = pseudosteady.replace({"run.t_end": 2.0})
    Y = _stored_states(eulerdisk.simulate(cfg))
    p = parameter_vector(cfg)
    p[11] = 1e-300  # the kernels' sgn width: tanh(x / 1e-300) is the sign
    B, r, G = np.empty((4, 3)), np.empty(3), np.empty((4, 4))
    om = np.empty(3)
    for y in Y[np.linspace(5, len(Y) - 1, 8).astype(int)]:
        ST.moment_axes(y, B, r)
        ST.omega_components(y, om)
        reduced_unit_moments(y, p, G)
        assert np.allclose(G[:, :3], -np.sign(om) * B, rtol=0, atol=1e-14)
        dy = np.empty_like(y)
        rhs(y, p, False, dy)
        h = 1e-5
        Bp, Bm, rr = np.empty((4, 3)), np.empty((4, 3)), np.empty(3)
        ST.moment_axes(y + h * dy, Bp, rr)
        ST.moment_axes(y - h * dy, Bm, rr)
        u = y[6:10]
        assert np.allclose((Bp - Bm).T @ u / (2 * h), r, rtol=0, atol=1e-9 * (1 + np.abs(r).max()))


def _stored_states(result):
    ds = result.columns
    names = ["x1", "y1", "phi", "theta", "psi", "w1", "phi_dot", "theta_dot", "psi_dot", "w1_dot", "dissipated"]
    return np.column_stack([ds[n].values for n in names])


def test_tanh_converges_to_the_exact_law(theta16):
    """|theta_tanh(eps) - theta_exact| at 16 s falls as eps (a ln(1/eps) + b) (docs/dissipation.md:
    the regularised law holds a sticking component at the creep rate eps atanh(m/b_i), which grows
    like ln(1/eps) where the multiplier reaches its bound), so each decade divides it by
    10 (ln(1/eps) + b/a) / (ln(10/eps) + b/a), between 6 and 10 here (measured 7.6, 6.7, 7.6, 8.0 for
    eps = 1e-3 ... 1e-7). The limit extrapolated from eps = 1e-4, 1e-5, 1e-6 with that law
    (three unknowns: the limit, a, b) lies within 1e-8 rad of the exact run (measured 1.1e-9), the
    one from 1e-5, 1e-6, 1e-7 within 1e-9 rad (measured 1e-10); the issue asks 1e-7."""
    exact = theta16("exact")
    eps = np.array([1e-3, 1e-4, 1e-5, 1e-6, 1e-7])
    err = np.array([theta16("tanh", e) - exact for e in eps])
    assert np.all(err > 0), err  # the creep lags behind the exact law's stick: theta stays higher
    ratios = err[:-1] / err[1:]
    assert np.all((ratios > 6.0) & (ratios < 10.0)), ratios
    for sl, tol in ((slice(1, 4), 1e-8), (slice(2, 5), 1e-9)):
        e = eps[sl]
        A = np.column_stack([np.ones(3), e * np.log(1 / e), e])
        limit = np.linalg.solve(A, err[sl])[0]
        assert abs(limit) < tol, (limit, err)


def test_exact_run_against_the_regularised_default(pseudosteady):
    """Case A with the exact law: a sticking theta' (about 1.07 s of the 16 s: the tanh run's
    |theta'| < 3 eps for 6.7% of its samples), sticking samples with theta' = 0 to round-off,
    |m_1| <= d_1 everywhere, the energy balance to 1e-9, and the moments only dissipate."""
    r = eulerdisk.simulate(_exact(pseudosteady))
    s = r.summary
    assert s["status"] == "completed" and s["moment_law"] == "exact"
    assert s["energy_balance_error_rel"] < 1e-9
    assert 0.9 < s["time_sticking_e1_s"] < 1.3 and s["time_sticking_e2_s"] == 0.0
    ds = r.columns
    stuck = ds["moment_state_e1"].values == 2
    assert 0.05 < stuck.mean() < 0.09
    assert np.max(np.abs(ds["theta_dot"].values[stuck])) < 1e-15
    m1 = ds["moment_e1"].values
    assert np.max(np.abs(m1)) <= 30.0 * (1 + 1e-12)
    assert np.all(np.abs(m1[~stuck]) == 30.0)
    _assert_dissipative(ds)


def _assert_dissipative(ds):
    """Each moment's power m_i omega_i <= 0 at every sample (round-off: 1e-12 of |m_i| |omega_i|'s
    scale), and the dissipated energy never falls."""
    th = ds["theta"].values
    om = (ds["theta_dot"].values, -ds["psi_dot"].values * np.sin(th),
          ds["phi_dot"].values + ds["psi_dot"].values * np.cos(th))
    for i in range(3):
        power = ds[f"moment_e{i + 1}"].values * om[i]
        assert np.max(power) <= 1e-12 * (1 + np.max(np.abs(power))), (i, np.max(power))
    assert np.min(np.diff(ds["dissipated"].values)) >= -1e-12 * abs(ds["energy"].values[0])


def _assert_sticking_time(r, i=1):
    """The summary's sticking time of component i (from every change of the modes, exact times)
    against the samples flagged sticking: each stick interval of duration T holds T / dt samples
    to within one, so the two differ by at most dt per interval."""
    stuck = r.dataset[f"moment_state_e{i}"].values == 2
    intervals = int(np.sum(np.diff(stuck.astype(int)) == 1) + stuck[0])
    dt = r.config.run.output_dt
    assert intervals > 0
    assert abs(r.summary[f"time_sticking_e{i}_s"] - dt * stuck.sum()) <= dt * intervals


def _stuck_run(cfg, comp):
    """A run launched with omega_comp = 0 and d_comp = 1e6 N m, which sticks at once and for good:
    from case A's steady state, theta' = 0 (comp 0) with psi' off by 2% (it would nutate); psi' = 0
    (comp 1: it cannot roll, so it falls: 0.2 s) or phi' = -psi' cos(theta) (comp 2), both with
    theta' = 0.3 rad/s, so that the r_i terms act."""
    names = ("d1", "d2", "d3")
    base = {f"dissipation.{n}": (1e6 if i == comp else 0.0) for i, n in enumerate(names)}
    t_end = 0.2 if comp == 1 else 2.0
    cfg = _exact(cfg, **{"dissipation.beta": 0.0, "run.t_end": t_end, "run.output_dt": 0.002, **base})
    p = parameter_vector(cfg)
    y0 = initial_state(cfg)
    y0[8] *= 1.02
    if comp == 1:
        y0[8] = 0.0
    elif comp == 2:
        y0[6] = -y0[8] * math.cos(y0[3])
    if comp:
        y0[7] = 0.3
    raw = _run_compiled(cfg, y0, p, False)
    return cfg, raw


@pytest.mark.parametrize("comp", [0, 1, 2])
def test_a_sticking_component_keeps_its_rate_zero(pseudosteady, comp):
    """A component whose bound exceeds any moment the motion needs sticks for good: omega . e_i
    stays 0 to round-off (1e-13 rad/s; measured <= 1e-16) over the run of a deformable disk whose
    other rates move (for components 2 and 3 with theta' != 0, so that d omega_i/dt = B_i . u' + r_i
    = 0 is kept with the r_i terms), no event, and the energy balance holds (1e-9)."""
    cfg, raw = _stuck_run(pseudosteady, comp)
    assert raw.status in ("completed", "theta_min") and raw.moment_events == []
    assert np.all(raw.moment_modes[:, comp] == ST.MODE_STICK)
    y = raw.y
    om = np.column_stack([y[:, 7], -y[:, 8] * np.sin(y[:, 3]), y[:, 6] + y[:, 8] * np.cos(y[:, 3])])
    assert np.max(np.abs(om[:, comp])) < 1e-13
    if comp:  # (with theta' stuck the rigid motion is uniform: test_stuck_rigid_disk_moves_uniformly)
        others = [i for i in range(3) if i != comp]
        assert np.all(np.ptp(om[:, others], axis=0) > 1e-3), np.ptp(om, axis=0)
    r = Result.from_raw(cfg, raw)
    assert r.summary["energy_balance_error_rel"] < 1e-9


def test_stuck_rigid_disk_moves_uniformly(pseudosteady):
    """Closed form: a rigid disk whose inclination sticks (theta' = 0 to round-off: the solve's
    theta'' is ~1e-17 rad/s^2) has a constant reduced mass
    matrix and no gyroscopic terms in its phi and psi rows, so Mr u' = Q with Q constant: phi' and
    psi' are constant without d2 and linear in t with it (slipping d2 = 3 N m), and the sticking
    multiplier, quadratic in the rates, is a quadratic in t. Residuals of the fits: 1e-12 relative
    (measured 6e-16 for the rates, 2e-14 for the moment)."""
    base = _exact(pseudosteady, **{"model.rigid": True, "dissipation.d1": 1e6, "dissipation.d2": 0.0,
                                   "dissipation.beta": 0.0, "run.t_end": 2.0, "run.output_dt": 0.01})
    for d2, degree in ((0.0, 0), (3.0, 1)):
        cfg = base.replace({"dissipation.d2": d2})
        p = parameter_vector(cfg)
        y0 = initial_state(cfg)
        y0[8] *= 1.02
        raw = _run_compiled(cfg, y0, p, False)
        assert raw.status == "completed" and raw.moment_events == []
        assert np.max(np.abs(raw.y[:, 7])) < 1e-15 and np.ptp(raw.y[:, 3]) < 1e-15
        t = raw.t
        for k in (6, 8):
            v = raw.y[:, k]
            fit = np.polyval(np.polyfit(t, v, degree), t)
            assert np.max(np.abs(fit - v)) < 1e-12 * np.max(np.abs(v))
        m1 = Result.from_raw(cfg, raw).columns["moment_e1"].values
        fit = np.polyval(np.polyfit(t, m1, 2 * degree), t)
        assert np.max(np.abs(fit - m1)) < 1e-12 * np.max(np.abs(m1))


def test_slip_starts_when_the_required_moment_reaches_the_bound(pseudosteady):
    """The rigid disk of the closed form above with d1 = 40 N m: it sticks at launch (|m_1| = 34 N m)
    and slips where the multiplier of the uniform stuck motion, m_1(t) = m_1(theta0, u0 + a t) with
    the stuck accelerations a (constant), reaches 40 N m: t* by root-finding on that function of t
    (no integration), against the run's first event (located by bisection on the dense output):
    1e-8 s (measured 1e-12 s). Then it slips in the direction the multiplier drove it (s = -1:
    m_1 = +d_1)."""
    cfg = _exact(pseudosteady, **{"model.rigid": True, "dissipation.d1": 40.0, "dissipation.d2": 3.0,
                                  "dissipation.beta": 0.0, "run.t_end": 2.0})
    p = parameter_vector(cfg)
    y0 = initial_state(cfg)
    y0[8] *= 1.02
    raw = _run_compiled(cfg, y0, p.copy(), False)
    assert raw.moment_modes[0, 0] == ST.MODE_STICK
    t_event, comp, before, after, _ = raw.moment_events[0]
    assert (comp, before, after) == (0, ST.MODE_STICK, -1)
    q = p.copy()
    ST.initial_modes(y0.copy(), q, True)
    ud, m, info = np.empty(4), np.empty(3), np.empty(2)
    ST.exact_accelerations(y0, q, True, ud, m, info)

    def excess(t):
        y = y0.copy()
        y[6:9] += ud[:3] * t
        ST.exact_accelerations(y, q, True, np.empty(4), m, info)
        return m[0] - 40.0

    assert excess(0.0) < 0
    t_star = brentq(excess, 0.0, 2.0, xtol=1e-14)
    assert t_event == pytest.approx(t_star, abs=1e-8)


def test_newton_euler_with_the_exact_moments(pseudosteady):
    """dH_G/dt = (rP - rG) x F + M by quadrature over the deformed disk (tests/test_newton_euler.py)
    with M = sum_i m_i e_i from the stored moments: at sticking states (m_1 the multiplier) and at
    slipping ones, tolerance 1e-7 m g R. Must-fail twin: the multiplier with its sign flipped misses
    by 2 |m_1| (> 100 times the tolerance)."""
    from test_newton_euler import _contact_point, _ddt, _momenta

    from eulerdisk.core.integrate import force_of

    cfg = _exact(pseudosteady, **{"run.t_end": 3.0})
    r = eulerdisk.simulate(cfg)
    ds = r.columns
    Y = _stored_states(r)
    st = ds["moment_state_e1"].values
    picks = list(np.flatnonzero(st == 2)[::200][:4]) + list(np.flatnonzero(st == 1)[::1000][1:5])
    assert len(picks) == 8
    R = cfg.disk.radius
    tol = 1e-7 * cfg.mass * cfg.gravity.g * R
    p0 = parameter_vector(cfg)
    for i in picks:
        y = Y[i].copy()
        p = p0.copy()
        p[LY.P_MOMENT_MODE:LY.P_MOMENT_MODE + 3] = [ds[f"moment_state_e{k}"].values[i] for k in (1, 2, 3)]
        for k in range(3):  # slipping: the sign of the rate (modes +1 / -1)
            if p[LY.P_MOMENT_MODE + k] == 1:
                p[LY.P_MOMENT_MODE + k] = ST.MODE_SIGN
        G, _, _, dy, _ = _momenta(y, p)
        dH = _ddt(lambda z: _momenta(z, p)[2], y, dy)
        F = np.empty(3)
        force_of(y, dy, p, F)
        phi = y[2]
        e = np.array([[math.cos(phi), math.sin(phi), 0.0], [-math.sin(phi), math.cos(phi), 0.0], [0, 0, 1.0]])
        m = np.array([ds[f"moment_e{k}"].values[i] for k in (1, 2, 3)])
        torque = np.cross(_contact_point(y, R) - G, F)
        assert np.allclose(dH, torque + m @ e, rtol=0, atol=tol), (i, st[i], dH - torque - m @ e)
        if st[i] == 2:
            m_wrong = m * np.array([-1.0, 1.0, 1.0])
            assert np.max(np.abs(dH - torque - m_wrong @ e)) > 100 * tol


def test_radau_and_dop853_agree_under_the_exact_law(pseudosteady):
    """Both integrators on the exact law over 4 s of case A: the same stick and slip events (count
    and times to 1e-9 s) and theta, psi' within 1e-9 (rad, rad/s) at the end."""
    runs = [eulerdisk.simulate(_exact(pseudosteady, **{"run.t_end": 4.0, "solver.method": m}))
            for m in ("dop853", "radau")]
    a, b = (x.columns for x in runs)
    ta, tb = a["moment_event_time"].values, b["moment_event_time"].values
    assert ta.size == tb.size > 20
    assert np.max(np.abs(ta - tb)) < 1e-9
    for name in ("theta", "psi_dot"):
        assert abs(a[name].values[-1] - b[name].values[-1]) < 1e-9


def test_rolling_resistance_bound_follows_the_normal_force(pseudosteady):
    """The rolling resistance under the exact law (bounds mu_i N): |m_i| <= mu_i N at every sample,
    equal to it while slipping, a sticking theta', the moments dissipative and the balance to 1e-9;
    and by the quasi-static route (rigid integration, w1 and the outputs from the sample's modes),
    whose energy balance is the reduction's, not exact (1.7e-5 on this soft disk, for tanh alike:
    docs/dissipation.md), so it is checked only against that of the regularised run."""
    cfg = _exact(pseudosteady, **{"dissipation.model": "rolling_resistance", "dissipation.d1": 0.0,
                                  "dissipation.d2": 0.0, "dissipation.rolling_mu1": 0.05,
                                  "dissipation.rolling_mu2": 0.005, "run.t_end": 4.0})
    for method in ("dop853", "quasistatic"):
        r = eulerdisk.simulate(cfg.replace({"solver.method": method}))
        ds = r.columns
        if method == "dop853":
            assert r.summary["energy_balance_error_rel"] < 1e-9
        else:
            tanh = eulerdisk.simulate(cfg.replace({"solver.method": method, "dissipation.sgn": "tanh"}))
            assert r.summary["energy_balance_error_rel"] < 1.1 * tanh.summary["energy_balance_error_rel"]
        N = ds["normal_force"].values
        for i, mu in ((1, 0.05), (2, 0.005)):
            m = np.abs(ds[f"moment_e{i}"].values)
            stuck = ds[f"moment_state_e{i}"].values == 2
            assert np.all(m <= mu * N * (1 + 1e-9))
            assert np.allclose(m[~stuck], mu * N[~stuck], rtol=1e-12)
        assert r.summary["time_sticking_e1_s"] > 0.1
        _assert_sticking_time(r)
        _assert_dissipative(ds)


# ----------------------------------------------------------------------------------------------
# the exact law with the Coulomb contact: the sliding state (core.free.exact_sliding)
# ----------------------------------------------------------------------------------------------
SLIDE = {"contact.model": "coulomb", "contact.mu": 0.005, "run.t_end": 2.0}


def _sliding_state(cfg, rng, theta_dot=None):
    """A sliding unreduced state near case A's (gap 0 and its rate 0), its rates perturbed."""
    R = cfg.disk.radius
    th = rng.uniform(0.2, 1.2)
    yf = np.array([rng.normal(), rng.normal(), R * math.sin(th), rng.uniform(0, 6), th, rng.uniform(0, 6),
                   rng.normal(0, 1e-3), rng.normal(0, 0.3), rng.normal(0, 0.3), 0.0, rng.normal(0, 2),
                   rng.normal(0, 0.5) if theta_dot is None else theta_dot, rng.normal(0, 5), rng.normal(0, 0.05)])
    yf[9] = R * math.cos(th) * yf[11]
    return yf


def _free_solve(yf, q, sx=0.6, sy=0.8, rigid=False):
    from eulerdisk.core.free import N_INFO, free_accelerations

    qdd = np.empty(7)
    info = np.empty(N_INFO)
    free_accelerations(yf, q, LY.SLIDING, rigid, sx, sy, qdd, info)
    return qdd, info


@pytest.mark.parametrize("model", ["constant_moment", "rolling_resistance"])
def test_sliding_solve_with_slipping_moments_is_the_saturated_tanh(pseudosteady, model):
    """No integration: with every component slipping, the exact sliding solve (one linear system
    for q'', N and no multiplier) must equal the regularised one where tanh has saturated to +-1
    (width 1e-12 rad/s against rates of order 1: tanh is 1.0 to the last bit), which uses the
    generated moment forces and unit moments, not the hand-written axes: the same q'', N,
    compliance and powers to 1e-11 relative (round-off of two 7 x 7 routes)."""
    from eulerdisk.core.free import I_COMPLIANCE, I_MOMENT, I_NORMAL, I_POWER

    extra = {"dissipation.model": model, "dissipation.rolling_mu1": 1e-3, "dissipation.rolling_mu2": 2e-3,
             "dissipation.rolling_mu3": 5e-4} if model == "rolling_resistance" else {}
    base = pseudosteady.replace({"contact.model": "coulomb", "contact.mu": 0.3, **extra})
    q_tanh = CT_with(parameter_vector(base.replace({"dissipation.sgn": "tanh", "dissipation.sgn_width": 1e-12})))
    q_exact = CT_with(parameter_vector(_exact(base)))
    rng = np.random.default_rng(11)
    for _ in range(6):
        yf = _sliding_state(base, rng)
        om = np.array([yf[11], -yf[12] * math.sin(yf[4]), yf[10] + yf[12] * math.cos(yf[4])])
        assert np.all(np.abs(om) > 1e-3)
        q_exact[LY.P_MOMENT_MODE:LY.P_MOMENT_MODE + 3] = np.sign(om)
        a_t, i_t = _free_solve(yf, q_tanh)
        a_e, i_e = _free_solve(yf, q_exact)
        assert np.allclose(a_e, a_t, rtol=1e-11, atol=1e-11 * np.max(np.abs(a_t)))
        for k in (I_NORMAL, I_COMPLIANCE, I_POWER):
            assert i_e[k] == pytest.approx(i_t[k], rel=1e-11), k
        d = np.array([base.dissipation.d1, base.dissipation.d2, base.dissipation.d3])
        mu = np.array([base.dissipation.rolling_mu1, base.dissipation.rolling_mu2, base.dissipation.rolling_mu3])
        bound = d + (mu * i_e[I_NORMAL] if model == "rolling_resistance" else 0.0)
        assert np.allclose(i_e[I_MOMENT:I_MOMENT + 3], -bound * np.sign(om), rtol=1e-13)


def CT_with(p):
    from eulerdisk.core import contact as CT

    return CT.with_state(p, LY.SLIDING)


@pytest.mark.parametrize("comp", [0, 1, 2])
def test_sliding_sticking_multiplier_holds_the_rate_and_the_gap(pseudosteady, comp):
    """No integration: a component sticking in sliding must have ``d omega_i / dt = 0`` and the gap's
    acceleration ``0`` (round-off: 1e-10 of the accelerations' scale), and its multiplier must be
    the moment that, applied as a slipping moment of that size (the other branch of the solve),
    gives the same motion; ``omega_i`` is set to 0 first (``omega_i = 0`` at a sticking state)."""
    from eulerdisk.core._generated import contact_jacobian
    from eulerdisk.core.free import I_MOMENT, I_NORMAL

    names = ("d1", "d2", "d3")
    cfg = _exact(pseudosteady, **{"contact.model": "coulomb", "contact.mu": 0.3,
                                  **{f"dissipation.{n}": (1e6 if i == comp else 0.0) for i, n in enumerate(names)}})
    q = CT_with(parameter_vector(cfg))
    rng = np.random.default_rng(5 + comp)
    for _ in range(4):
        yf = _sliding_state(cfg, rng)
        if comp == 0:
            yf[11] = 0.0
            yf[9] = 0.0
        elif comp == 1:
            yf[12] = 0.0
        else:
            yf[10] = -yf[12] * math.cos(yf[4])
        q[LY.P_MOMENT_MODE:LY.P_MOMENT_MODE + 3] = 0.0
        q[LY.P_MOMENT_MODE + comp] = ST.MODE_STICK
        qdd, info = _free_solve(yf, q)
        B = np.empty((7, 3))
        r = np.empty(3)
        ST.free_moment_axes(yf, B, r)
        scale = np.max(np.abs(qdd))
        assert abs(B[:, comp] @ qdd + r[comp]) < 1e-10 * scale
        C = np.empty((3, 7))
        cdq = np.empty(3)
        contact_jacobian(yf, q, C, cdq)
        assert abs(C[2] @ qdd + cdq[2]) < 1e-10 * scale * cfg.disk.radius
        m = info[I_MOMENT + comp]
        slip = cfg.replace({f"dissipation.{names[comp]}": abs(m)})
        qs = CT_with(parameter_vector(slip))
        qs[LY.P_MOMENT_MODE:LY.P_MOMENT_MODE + 3] = 0.0
        qs[LY.P_MOMENT_MODE + comp] = -np.sign(m)
        qdd_s, info_s = _free_solve(yf, qs)
        assert np.allclose(qdd_s, qdd, rtol=1e-9, atol=1e-10 * scale)
        assert info_s[I_NORMAL] == pytest.approx(info[I_NORMAL], rel=1e-10)


@pytest.fixture(scope="module")
def sliding_runs(pseudosteady):
    """Case A's disk on a slippery table (mu = 0.005: it slides from the launch for 1.7 of its 2 s,
    its theta' sticking and slipping meanwhile), with the exact law (Radau, the preset's, and
    DOP853) and with tanh of several widths: theta(2 s) and the results."""
    cache = {}
    base = pseudosteady.replace(SLIDE)

    def run(sgn, eps=1e-5, method="auto"):
        key = (sgn, eps, method)
        if key not in cache:
            r = eulerdisk.simulate(base.replace({"dissipation.sgn": sgn, "dissipation.sgn_width": eps,
                                                 "solver.method": method}))
            assert r.summary["status"] == "completed"
            cache[key] = r
        return cache[key]

    return run


def test_exact_law_while_sliding_sticks_holds_and_balances(sliding_runs):
    """The exact law through the contact's slip and stick: theta' sticks while the disk slides (both
    happen in this run), the stuck rate is 0 to round-off (1e-13 rad/s), the moments stay within
    their bounds and only dissipate, and the energy balance (moments, damping, friction work and
    the transitions' projections) closes to 1e-10 relative (measured 1.3e-13)."""
    r = sliding_runs("exact")
    ds = r.dataset
    state = ds["contact_state"].values
    stuck = ds["moment_state_e1"].values == 2
    assert np.sum((state == 1) & stuck) > 100 and np.sum((state == 1) & ~stuck) > 100
    assert np.sum(state == 0) > 100  # and it ends rolling
    assert np.max(np.abs(ds["theta_dot"].values[stuck])) < 1e-13
    d1 = r.config.dissipation.d1
    assert np.max(np.abs(ds["moment_e1"].values)) <= d1 * (1 + 1e-9)
    slipping = ~stuck
    assert np.allclose(np.abs(ds["moment_e1"].values[slipping]), d1, rtol=1e-12)
    _assert_dissipative(ds)
    assert r.summary["energy_balance_error_rel"] < 1e-10
    assert r.summary["n_moment_events"] > 10
    _assert_sticking_time(r)


def test_radau_and_dop853_agree_while_sliding(sliding_runs):
    """Two integrators through the same stick-slip of the moment and the contact: theta(2 s) within
    1e-8 rad (rtol 1e-10; measured 4.7e-10), the same number of moment events."""
    a, b = sliding_runs("exact"), sliding_runs("exact", method="dop853")
    assert a.summary["n_moment_events"] == b.summary["n_moment_events"]
    assert abs(a.columns["theta"].values[-1] - b.columns["theta"].values[-1]) < 1e-8


def test_tanh_converges_to_the_exact_law_while_sliding(sliding_runs):
    """The regularised runs converge to the exact one in the sliding state too: |theta_tanh(eps) -
    theta_exact| at 2 s falls 8-12x per decade of eps = 1e-4 .. 1e-6 (first order, measured 10.3,
    9.9), and the exact run is within 1e-8 rad of the limit extrapolated from 1e-5 and 1e-6
    (measured 2.5e-9; the rolling state's derivation, docs/dissipation.md, gives eps (a ln(1/eps) +
    b), whose log term is small here)."""
    ex = float(sliding_runs("exact").columns["theta"].values[-1])
    th = {eps: float(sliding_runs("tanh", eps).columns["theta"].values[-1]) for eps in (1e-4, 1e-5, 1e-6)}
    err = {eps: abs(v - ex) for eps, v in th.items()}
    assert 8 < err[1e-4] / err[1e-5] < 12
    assert 8 < err[1e-5] / err[1e-6] < 12
    limit = th[1e-6] + (th[1e-6] - th[1e-5]) / 9
    assert abs(ex - limit) < 1e-8


def test_large_mu_with_the_exact_law_gives_the_rolling_result(pseudosteady):
    """mu = 10 never slips: the Coulomb contact with the exact law gives the rolling contact's exact
    run over case A (16 s): theta, N, w1 to 1e-10 and the same moment events."""
    a = eulerdisk.simulate(_exact(pseudosteady))
    b = eulerdisk.simulate(_exact(pseudosteady, **{"contact.model": "coulomb", "contact.mu": 10.0}))
    assert b.summary["time_sliding_s"] == 0.0
    assert a.summary["n_moment_events"] == b.summary["n_moment_events"] > 0
    for name in ("theta", "normal_force", "w1"):
        x, y = a.columns[name].values, b.columns[name].values
        assert np.max(np.abs(x - y)) <= 1e-10 * np.max(np.abs(x)), name


def test_exact_law_through_flight_and_landing(pseudosteady):
    """Case A's rigid disk launched 1 cm above the table (mu = 0.3, e = 0.5): in flight no moment acts
    (``moment_state`` 3, the moment 0), after the landing's impacts the modes are chosen again and
    theta' sticks (measured 0.10 s); the energy balance with the impacts' losses and the moments'
    dissipation closes to 1e-10 relative (measured 2.9e-13), and the moments only dissipate."""
    cfg = _exact(pseudosteady, **{"contact.model": "coulomb", "contact.mu": 0.3, "contact.restitution": 0.5,
                                  "initial.gap": 0.01, "run.t_end": 0.6, "run.output_dt": 1e-3,
                                  "model.rigid": True})
    r = eulerdisk.simulate(cfg)
    s, ds = r.summary, r.dataset
    assert s["status"] == "completed" and s["first_flight_s"] == 0.0 and s["n_impacts"] >= 3
    flight = ds["contact_state"].values == 2
    assert flight.sum() > 20 and (~flight).sum() > 200
    for i in (1, 2, 3):
        assert np.all(ds[f"moment_state_e{i}"].values[flight] == 3)
        assert np.all(ds[f"moment_e{i}"].values[flight] == 0.0)
    stuck = ds["moment_state_e1"].values == 2
    assert s["time_sticking_e1_s"] > 0.05 and stuck.sum() > 50
    assert np.max(np.abs(ds["theta_dot"].values[stuck])) < 1e-13
    assert s["energy_balance_error_rel"] < 1e-10
    _assert_dissipative(ds)
    _assert_sticking_time(r)  # the sticking that starts at a landing (a contact transition) counts


def test_quasi_static_reduction_with_the_exact_law_while_sliding(pseudosteady):
    """The quasi-static reduction (rigid run, w1 from the balance at each sample) with the exact law
    through the sliding state: case A's disk on mu = 0.005 for 2 s, theta' sticking while it slides
    (480 samples). The stuck rate is 0 to 1e-13 rad/s and the moment within its bound; at the stuck
    sliding samples the quasi-static w1 (``quasi_static_free_w1``, which needs the sample's modes: with
    the pointwise sign the sticking moment would be 0 there) and the moment agree with the tanh run's,
    whose creep holds the same moment: w1 to 1e-3 of its maximum (measured 1.5e-4, the same as at the
    slipping samples: the two runs' theta differ by 2.3e-6 rad), m_1 to 1 % of d_1 (measured 0.2 %).
    The energy balance is the reduction's on this disk, outside its range (eps = 2.2e-2; 1.1e-4 with
    either law): the two must agree to 1e-6 of it."""
    base = pseudosteady.replace({**SLIDE, "solver.method": "quasistatic"})
    a = eulerdisk.simulate(_exact(base))
    b = eulerdisk.simulate(base.replace({"dissipation.sgn": "tanh"}))
    assert a.summary["method"] == b.summary["method"] == "quasistatic"
    da, db = a.dataset, b.dataset
    state = da["contact_state"].values
    stuck = da["moment_state_e1"].values == 2
    both = (state == 1) & stuck & (db["contact_state"].values == 1)
    assert both.sum() > 100
    assert np.max(np.abs(da["theta_dot"].values[stuck])) < 1e-13
    d1 = base.dissipation.d1
    assert np.max(np.abs(da["moment_e1"].values)) <= d1 * (1 + 1e-9)
    w1a, w1b = da["w1"].values, db["w1"].values
    assert np.max(np.abs(w1a[both] - w1b[both])) < 1e-3 * np.max(np.abs(w1b))
    assert np.max(np.abs(da["moment_e1"].values[both] - db["moment_e1"].values[both])) < 0.01 * d1
    ea, eb = a.summary["energy_balance_error_rel"], b.summary["energy_balance_error_rel"]
    assert abs(ea - eb) < 1e-6 * eb
