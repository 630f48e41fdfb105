"""Compiled right-hand side and integrator loop (numba + numpy only, SI floats).

The state passed to the integrator is ``y = [x1, y1, phi, theta, psi, w1, phi', theta',
psi', w1', dissipated]``: the 10 states of the reduced model (``z1 = R sin(theta)`` and
``x1', y1', z1'`` are eliminated exactly by the constraints, so their residuals are zero to
round-off) plus the work done by the dissipative forces, integrated alongside so that
``energy + dissipated`` is conserved to the integrator's accuracy.

The integrator is Dormand & Prince's DOP853 (8th order, embedded 5th/3rd order error
estimate, 7th order dense output), with scipy's coefficient tables (kept as numbers in
``core._dop853_tables``, checked against scipy's in the tests) so that the loop is the same
method as ``scipy.integrate.solve_ivp(method="DOP853")``, but runs compiled.  The equations
are autonomous, so the stage times (scipy's ``C`` table) are not needed.  It advances in
chunks so that the Python layer can show progress and react to Ctrl-C between chunks.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from eulerdisk.core import _dop853_tables as _dop
from eulerdisk.core._generated import (
    contact_force,
    dissipation_power,
    reduced_system,
    reduced_unit_moments,
)
from eulerdisk.core.free import (
    I_COMPLIANCE,
    I_MOMENT,
    I_NORMAL,
    N_INFO,
    rhs_flight,
    rhs_sliding,
    rim_velocity,
    sliding_info,
)
from eulerdisk.core.layout import (  # noqa: F401 (the slots re-exported)
    FLIGHT,
    FRICTION_COULOMB,
    N_P,
    N_RUNTIME,
    P_AIR_BL,
    P_AIR_MU,
    P_AIR_NU,
    P_CONTACT_STATE,
    P_DISS_MODEL,
    P_FRICTION_LAW,
    P_GAP_ARM,
    P_MOMENT_MODE,
    P_MU1,
    P_RIGID,
    P_SGN_EXACT,
    P_SLIP_DIR,
    P_SLIP_POLAR,
    P_V_BLEND,
    P_V_POLAR,
    P_V_STICK,
    ROLLING,
    SLIDING,
    air_coefficient_at,
    error_scale,
)
from eulerdisk.core.linalg import _solve_general, _solve_spd, lu_factor, lu_solve  # noqa: F401 (re-exported)
from eulerdisk.core.stick import (
    MODE_STICK,
    N_MAX,
    exact_accelerations,
    exact_accelerations_into,
    moment_event_values,
    normal_force_affine,
    sliding_omega_components,
    stick_events,
)
from eulerdisk.core.stick import N_WORK_ROWS as STICK_WORK_ROWS

N_Y = 11  # 10 states + dissipated energy

# status codes returned by the loop
RUNNING = 0
COMPLETED = 1
THETA_MIN = 2
CONTACT_LOST = 3
SLIP = 4
FAILED = 5
INCONSISTENT = 6  # the fourth event function (sliding: the normal compliance) crossed zero
POLAR = 7  # a Cartesian sliding segment's slip speed reached v_polar (the driver goes on in polar form)
MOMENT_1 = 8  # 8, 9, 10: the exact moment law's component 1, 2, 3 sticks or slips (core.stick)

# the tables (plain arrays, passed to the compiled loop)
DOP_A = np.ascontiguousarray(_dop.A[: _dop.N_STAGES, : _dop.N_STAGES])
DOP_B = np.ascontiguousarray(_dop.B)
DOP_E3 = np.ascontiguousarray(_dop.E3)
DOP_E5 = np.ascontiguousarray(_dop.E5)
DOP_D = np.ascontiguousarray(_dop.D)
DOP_A_EXTRA = np.ascontiguousarray(_dop.A_EXTRA)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def air_coefficient(y, p):
    """:func:`~eulerdisk.core.layout.air_coefficient_at` at the rolling state ``y``."""
    return air_coefficient_at(y[3], y[6], p)


#: rows of the work array of :func:`_accelerations_into` (one allocation per rhs call)
W_MR = 0  # rows 0-3: the reduced mass matrix (then its Cholesky factor)
W_FR = 4  # the reduced forcing
W_UD = 5  # the accelerations
W_G = 6  # rows 6-9: unit moments (models rolling_resistance, air)
W_E = 10  # rolling resistance: unit accelerations
W_L = 11  # d N / d u'
W_GM = 12  # sum_i mu_i G[:, i]
W_A = 13  # rows 13-16: the affine system's matrix
W_B = 17  # and its right-hand side
W_LAM = 18  # the contact force (3 entries)
N_WORK_ROWS = 19


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _accelerations_into(y, p, rigid, ud, work):
    """Independent accelerations ``u'`` from the reduced equations plus the run-time
    dissipation model (docs/model.md sec. 6; docs: dissipation models), using the
    ``(N_WORK_ROWS, 4)`` array ``work`` for every intermediate.

    Returns the power [W] (<= 0) of the model's extra moments (rolling resistance or air),
    computed from the same intermediate values.
    """
    if p[P_SGN_EXACT] > 0.5:  # the set-valued moments (core.stick)
        info = work[W_LAM, :2]
        exact_accelerations(y, p, rigid, ud, work[W_G, :3], info)
        return info[1]
    Mr = work[W_MR:W_MR + 4]
    fr = work[W_FR]
    reduced_system(y, p, Mr, fr)
    n = 3 if rigid else 4
    for k in range(4):
        ud[k] = 0.0
    model = int(p[P_DISS_MODEL])
    if model == 0:
        _solve_spd(Mr, fr, n, ud)
        return 0.0
    G = work[W_G:W_G + 4]
    reduced_unit_moments(y, p, G)
    if model == 2:
        c = air_coefficient(y, p)
        power = 0.0
        for i in range(4):
            fr[i] += c * G[i, 3]
            power += c * G[i, 3] * y[6 + i]
        _solve_spd(Mr, fr, n, ud)
        return power
    # rolling resistance: moment -N mu_i sgn(omega . e_i) e_i with N = lambda3 = L . u' + l0,
    # affine in the accelerations: (Mr - g L^T) u' = fr + g l0, g = sum_i mu_i G[:, i]
    for i in range(4):
        for j in range(i):
            Mr[i, j] = Mr[j, i]
    lam = work[W_LAM, :3]
    e = work[W_E]
    L = work[W_L]
    g = work[W_GM]
    for k in range(4):
        e[k] = 0.0
        L[k] = 0.0
        g[k] = 0.0
    l0 = normal_force_affine(y, p, n, e, lam, L)
    for i in range(4):
        for k in range(3):
            g[i] += p[P_MU1 + k] * G[i, k]
    A = work[W_A:W_A + 4]
    b = work[W_B]
    for i in range(4):
        for j in range(4):
            A[i, j] = Mr[i, j] - g[i] * L[j]
        b[i] = fr[i] + g[i] * l0
    _solve_general(A, b, n, ud, np.empty(4, dtype=np.int64))
    normal = l0
    power = 0.0
    for j in range(n):
        normal += L[j] * ud[j]
    for i in range(4):
        power += normal * g[i] * y[6 + i]
    return power


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _accelerations(y, p, rigid, ud):
    """:func:`_accelerations_into` with its own work array."""
    return _accelerations_into(y, p, rigid, ud, np.empty((N_WORK_ROWS, 4)))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def rhs(y, p, rigid, dy):
    """Time derivative of the integrator state in the contact state ``p[P_CONTACT_STATE]``
    (rolling: docs/model.md sec. 6, reduced form; sliding, flight: ``core.free``).

    ``rigid`` freezes ``w1`` (``w1 = w1' = 0`` must hold in ``y``): the first three
    reduced equations are then the rigid disk's, from the same derivation.
    """
    state = int(p[P_CONTACT_STATE])
    if state == SLIDING:
        rhs_sliding(y, p, rigid, dy)
        return
    if state == FLIGHT:
        rhs_flight(y, p, rigid, dy)
        return
    if p[P_SGN_EXACT] > 0.5:  # the set-valued moments (core.stick), on one work array
        work = np.empty((STICK_WORK_ROWS + 2, N_MAX))
        ud = work[STICK_WORK_ROWS, :4]
        info = work[STICK_WORK_ROWS + 1, :2]
        exact_accelerations_into(y, p, rigid, ud, work[STICK_WORK_ROWS, 4:7], info, work,
                                 np.empty(N_MAX, dtype=np.int64))
        model_power = info[1]
    else:
        work = np.empty((N_WORK_ROWS, 4))
        ud = work[W_UD]
        model_power = _accelerations_into(y, p, rigid, ud, work)
    R = p[1]
    phi = y[2]
    theta = y[3]
    phid = y[6]
    thetad = y[7]
    psid = y[8]
    # no-slip: x1' = -R (phi' cos phi cos theta + psi' cos phi - theta' sin phi sin theta), ...
    ux, uy = rim_velocity(R, phi, theta, phid, thetad, psid)
    dy[0] = -ux
    dy[1] = -uy
    dy[2] = phid
    dy[3] = thetad
    dy[4] = psid
    dy[5] = y[9]
    dy[6] = ud[0]
    dy[7] = ud[1]
    dy[8] = ud[2]
    dy[9] = ud[3]
    dy[10] = -dissipation_power(y, p) - model_power


@numba.njit(cache=True, nogil=True, error_model="numpy")
def force_of(y, dy, p, out):
    """Contact force on the disk (lambda1..3) [N] at state ``y`` with rates ``dy``."""
    ud = np.empty(4)
    for i in range(4):
        ud[i] = dy[6 + i]
    contact_force(y, ud, p, out)


N_EVENTS = 9


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _events(y, dy, p, theta_min, mu_max, g):
    """Event functions, each crossing zero from above (docs/contact.md), by contact state:

    - rolling: theta - theta_min, normal force, mu_max N - |F_t| (only when mu_max > 0);
    - sliding: theta - theta_min, normal force, |v_P| - v_stick (Coulomb law only), the
      normal compliance (a Painleve inconsistency where it vanishes); Cartesian segments
      (Coulomb law) also the failed slip ``max(s0 . v_P + v_blend / 2, |v_P| - v_stick)``: a
      slip that reverses against its onset direction ``s0`` before it reached ``v_stick``
      (the friction rolling needed only touched the cone and fell back inside it) is a stick
      too, and ``v_polar - |v_P|``: the slip is fast enough for the polar form (``POLAR``);
    - flight: theta - theta_min, gap + gap_arm (the impact);
    - rolling and sliding under the exact moment law (``dissipation.sgn = "exact"``): entries
      6-8, the moments' stick and slip (:func:`~eulerdisk.core.stick.moment_event_values`; none
      in flight, where no moment acts).

    Entries an event does not use are 1 (never crossing).
    """
    state = int(p[P_CONTACT_STATE])
    g[3] = 1.0
    g[4] = 1.0
    g[5] = 1.0
    g[6] = 1.0
    g[7] = 1.0
    g[8] = 1.0
    if state == SLIDING:
        info = np.empty(N_INFO)
        sliding_info(y, p, p[P_RIGID] > 0.5, info)
        g[0] = y[3] - theta_min
        g[1] = info[I_NORMAL]
        if int(p[P_FRICTION_LAW]) == FRICTION_COULOMB:
            if p[P_SLIP_POLAR] > 0.5:
                g[2] = y[6] - p[P_V_STICK]  # the slip speed rho is in the state
            else:
                speed = math.sqrt(y[6] * y[6] + y[7] * y[7])
                g[2] = speed - p[P_V_STICK]
                along = y[6] * p[P_SLIP_DIR] + y[7] * p[P_SLIP_DIR + 1]
                g[4] = max(along + 0.5 * p[P_V_BLEND], g[2])
                g[5] = p[P_V_POLAR] - speed
        else:
            g[2] = 1.0
        g[3] = info[I_COMPLIANCE]
        if p[P_SGN_EXACT] > 0.5:
            om = np.empty(3)
            sliding_omega_components(y, om)
            moment_event_values(p, om, info[I_MOMENT:I_MOMENT + 3], info[I_NORMAL], g[6:9])
        return
    if state == FLIGHT:
        g[0] = y[4] - theta_min
        g[1] = y[2] - p[1] * math.sin(y[4]) + p[P_GAP_ARM]
        g[2] = 1.0
        return
    lam = np.empty(3)
    force_of(y, dy, p, lam)
    g[0] = y[3] - theta_min
    g[1] = lam[2]
    if mu_max > 0.0:
        g[2] = mu_max * lam[2] - math.sqrt(lam[0] * lam[0] + lam[1] * lam[1])
    else:
        g[2] = 1.0
    if p[P_SGN_EXACT] > 0.5:
        stick_events(y, p, p[P_RIGID] > 0.5, g[6:9])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _dense_eval(F, y_old, x, out):
    """DOP853 dense output (scipy's Dop853DenseOutput), ``x`` in [0, 1]."""
    n = y_old.shape[0]
    for k in range(n):
        out[k] = 0.0
    nF = F.shape[0]
    for i in range(nF):
        row = nF - 1 - i
        for k in range(n):
            out[k] += F[row, k]
        if i % 2 == 0:
            for k in range(n):
                out[k] *= x
        else:
            for k in range(n):
                out[k] *= 1.0 - x
    for k in range(n):
        out[k] += y_old[k]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _radau_dense_eval(Q, y_old, x, out):
    """Radau IIA collocation polynomial (scipy's RadauDenseOutput): ``y_old + sum_j Q[j] x^(j+1)``,
    ``x`` in [0, 1]."""
    n = y_old.shape[0]
    for k in range(n):
        out[k] = y_old[k] + x * (Q[0, k] + x * (Q[1, k] + x * Q[2, k]))


DENSE_DOP853 = 0
DENSE_RADAU = 1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def dense_eval(kind, F, y_old, x, out):
    """The dense output of the last step at ``x = (t - t_old) / h``: ``kind`` says whose."""
    if kind == DENSE_DOP853:
        _dense_eval(F, y_old, x, out)
    else:
        _radau_dense_eval(F, y_old, x, out)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def probe_moment_events(y, p, rigid, g):
    """The moments' event functions ``g[0:3]`` at the rolling or sliding state ``y`` (the state of
    ``p``; :func:`~eulerdisk.core.stick.moment_event_values`)."""
    if int(p[P_CONTACT_STATE]) == SLIDING:
        om = np.empty(3)
        sliding_omega_components(y, om)
        info = np.zeros(N_INFO)
        for i in range(3):  # only a sticking component's function needs the solve (its multiplier)
            if int(p[P_MOMENT_MODE + i]) == MODE_STICK:
                sliding_info(y, p, rigid, info)
                break
        moment_event_values(p, om, info[I_MOMENT:I_MOMENT + 3], info[I_NORMAL], g)
    else:
        stick_events(y, p, rigid, g)


#: the interior points of a step where the exact moment law's event functions are probed
PROBES = (0.25, 0.5, 0.75)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def hermite_probe_crossed(F, y, f, y_new, f_new, hh, p, rigid, g_old, ymid):
    """Whether a moment's event function crosses zero at one of ``PROBES`` of the DOP853 step
    ``y -> y_new`` on its cubic Hermite interpolant (the dense output's first three terms, the
    higher ones zero: built from the states and rates at the step's ends, no evaluation of the
    right-hand side). ``F`` is overwritten (the full dense output, when needed, rebuilds it)."""
    n = y.shape[0]
    for k in range(n):
        dlt = y_new[k] - y[k]
        F[0, k] = dlt
        F[1, k] = hh * f[k] - dlt
        F[2, k] = 2.0 * dlt - hh * (f_new[k] + f[k])
        for r in range(3, 7):
            F[r, k] = 0.0
    gp = np.empty(3)
    for x in PROBES:
        _dense_eval(F, y, x, ymid)
        probe_moment_events(ymid, p, rigid, gp)
        for c in range(3):
            if g_old[6 + c] > 0.0 and gp[c] <= 0.0:
                return True
    return False


@numba.njit(cache=True, nogil=True, error_model="numpy")
def locate_events(kind, F, y_old, t, hh, g_old, g_new, p, rigid, theta_min, mu_max, counters):
    """The earliest event in the step ``[t, t + hh]`` whose event functions went from
    ``g_old`` to ``g_new``: bisection (to ~1e-13 relative) on the step's dense output.
    Returns ``(t_event, status)``, ``(inf, RUNNING)`` if no function crossed zero.

    Under the exact moment law the moments' event functions are also probed at ``PROBES``
    inside the step: a sticking multiplier driven by the bending vibration can leave its
    bound and come back within one step, which the step's ends do not show (seen on the
    paper's disk: ``|m_1|`` 0.3 % above ``d_1`` at one sample, inside its bound at the samples
    0.5 ms either side, with steps of 1.2 ms on average). A crossing
    found there is bracketed between the step's start and the first probe past it."""
    n = y_old.shape[0]
    ymid = np.empty(n)
    fmid = np.empty(n)
    g_mid = np.empty(N_EVENTS)
    his = np.ones(N_EVENTS)
    if p[P_SGN_EXACT] > 0.5 and int(p[P_CONTACT_STATE]) != FLIGHT:
        gp = np.empty(3)
        for x in PROBES:
            dense_eval(kind, F, y_old, x, ymid)
            probe_moment_events(ymid, p, rigid, gp)
            for c in range(3):
                e = 6 + c
                if g_old[e] > 0.0 and gp[c] <= 0.0 and his[e] == 1.0:
                    his[e] = x
    t_event = np.inf
    status = RUNNING
    for e in range(N_EVENTS):
        if g_old[e] > 0.0 and (g_new[e] <= 0.0 or his[e] < 1.0):
            lo = 0.0
            hi = his[e]
            for _it in range(60):
                mid = 0.5 * (lo + hi)
                dense_eval(kind, F, y_old, mid, ymid)
                rhs(ymid, p, rigid, fmid)
                counters[0] += 1
                _events(ymid, fmid, p, theta_min, mu_max, g_mid)
                if g_mid[e] > 0.0:
                    lo = mid
                else:
                    hi = mid
                if (hi - lo) * hh < 1e-13 * max(1.0, abs(t)):
                    break
            te = t + hi * hh
            if te < t_event:
                t_event = te
                status = THETA_MIN + e if e < 3 else (INCONSISTENT, SLIP, POLAR, MOMENT_1, MOMENT_1 + 1,
                                                      MOMENT_1 + 2)[e - 3]
    return t_event, status


@numba.njit(cache=True, nogil=True, error_model="numpy")
def emit_samples(kind, F, y_old, t, hh, t_lim, out_dt, out_t, out_y, n_out):
    """Write the samples of the grid ``k * out_dt`` that fall in ``[t, t_lim]`` (inside the
    step ``[t, t + hh]``) from the step's dense output; returns the new sample count."""
    n_samples_max = out_t.shape[0]
    while n_out < n_samples_max and n_out * out_dt <= t_lim:
        ts = n_out * out_dt
        dense_eval(kind, F, y_old, (ts - t) / hh, out_y[n_out])
        out_t[n_out] = ts
        n_out += 1
    return n_out


@numba.njit(cache=True, nogil=True, error_model="numpy")
def finish_at_event(kind, F, y_old, t, hh, t_event, y, f, p, rigid, counters, out_t, out_y, n_out, ytmp):
    """Put the state ``(y, f)`` at the event time ``t_event`` inside the step (dense output)
    and write it as the last sample; returns the new sample count.  ``y`` may be ``y_old``."""
    dense_eval(kind, F, y_old, (t_event - t) / hh, ytmp)
    n = y.shape[0]
    for k in range(n):
        y[k] = ytmp[k]
    rhs(y, p, rigid, f)
    counters[0] += 1
    if n_out < out_t.shape[0]:
        out_t[n_out] = t_event
        for k in range(n):
            out_y[n_out, k] = y[k]
        n_out += 1
    return n_out


@numba.njit(cache=True, nogil=True, error_model="numpy")
def take_step(y, f, g_old, y_new, f_new, g_new):
    """Accept a step: the state, its rate and the event functions become the new ones."""
    for k in range(y.shape[0]):
        y[k] = y_new[k]
        f[k] = f_new[k]
    for e in range(g_old.shape[0]):
        g_old[e] = g_new[e]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _rms_norm(v, scale):
    s = 0.0
    for k in range(v.shape[0]):
        r = v[k] / scale[k]
        s += r * r
    return math.sqrt(s / v.shape[0])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def initial_step(y, f, p, rigid, rtol, atol, error_order=7):
    """Initial step size (Hairer, Norsett & Wanner, as in scipy's ``select_initial_step``)
    for a method whose error estimator has order ``error_order`` (DOP853: 7, Radau: 3)."""
    n = y.shape[0]
    scale = np.empty(n)
    error_scale(y, y, p, rtol, atol, False, scale)
    d0 = _rms_norm(y, scale)
    d1 = _rms_norm(f, scale)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    y1 = np.empty(n)
    for k in range(n):
        y1[k] = y[k] + h0 * f[k]
    f1 = np.empty(n)
    rhs(y1, p, rigid, f1)
    diff = np.empty(n)
    for k in range(n):
        diff[k] = f1[k] - f[k]
    d2 = _rms_norm(diff, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (error_order + 1.0))
    return min(100 * h0, h1)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def integrate_chunk(
    t, y, f, h, t_end, t_stop, max_steps, p, rigid, rtol, atol, h_max,
    theta_min, mu_max, out_dt, out_t, out_y, n_out, counters,
    A, B, E3, E5, D, A_EXTRA,
):
    """Advance ``(t, y, f)`` with step ``h`` until ``t_stop`` (<= ``t_end``), an event, or
    ``max_steps`` accepted steps; write samples on the grid ``k * out_dt`` into
    ``out_t, out_y`` starting at index ``n_out``.

    Returns ``(status, t, h, n_out)``; ``y`` and ``f`` are updated in place.
    ``counters`` = [rhs evaluations, accepted steps, rejected steps].
    On an event the final (event) state is written as the last sample.
    """
    n = y.shape[0]
    n_st = 12
    K = np.zeros((16, n))
    y_new = np.empty(n)
    f_new = np.empty(n)
    ytmp = np.empty(n)
    scale = np.empty(n)
    F = np.empty((7, n))
    g_old = np.empty(N_EVENTS)
    g_new = np.empty(N_EVENTS)
    ymid = np.empty(n)
    safety = 0.9
    min_factor = 0.2
    max_factor = 10.0
    err_exp = -1.0 / 8.0
    n_samples_max = out_t.shape[0]

    _events(y, f, p, theta_min, mu_max, g_old)
    steps = 0
    while steps < max_steps:
        if t >= t_stop:
            return RUNNING if t < t_end else COMPLETED, t, h, n_out
        h_min = 10.0 * (np.nextafter(t, np.inf) - t)
        if h > h_max:
            h = h_max
        accepted = False
        while not accepted:
            if h < h_min:
                return FAILED, t, h, n_out
            t_new = t + h
            if t_new >= t_stop:
                t_new = t_stop
            hh = t_new - t
            # stages
            for k in range(n):
                K[0, k] = f[k]
            for s in range(1, n_st):
                for k in range(n):
                    acc = 0.0
                    for j in range(s):
                        acc += A[s, j] * K[j, k]
                    ytmp[k] = y[k] + hh * acc
                rhs(ytmp, p, rigid, K[s])
            for k in range(n):
                acc = 0.0
                for j in range(n_st):
                    acc += B[j] * K[j, k]
                y_new[k] = y[k] + hh * acc
            rhs(y_new, p, rigid, f_new)
            for k in range(n):
                K[n_st, k] = f_new[k]
            counters[0] += n_st
            finite = True
            for k in range(n):
                if not math.isfinite(y_new[k]):
                    finite = False
            error_scale(y, y_new, p, rtol, atol, False, scale)
            if finite:
                e5 = 0.0
                e3 = 0.0
                for k in range(n):
                    a5 = 0.0
                    a3 = 0.0
                    for j in range(n_st + 1):
                        a5 += E5[j] * K[j, k]
                        a3 += E3[j] * K[j, k]
                    e5 += (a5 / scale[k]) ** 2
                    e3 += (a3 / scale[k]) ** 2
                if e5 == 0.0 and e3 == 0.0:
                    err = 0.0
                else:
                    err = hh * e5 / math.sqrt((e5 + 0.01 * e3) * n)
            else:
                err = np.inf
            if err < 1.0:
                if err == 0.0:
                    factor = max_factor
                else:
                    factor = min(max_factor, safety * err**err_exp)
                accepted = True
                h_next = hh * factor
            else:
                if math.isfinite(err):
                    h = hh * max(min_factor, safety * err**err_exp)
                else:
                    h = hh * 0.1
                counters[2] += 1
        steps += 1
        counters[1] += 1

        # dense output polynomial (3 extra stages), built lazily
        have_dense = False
        _events(y_new, f_new, p, theta_min, mu_max, g_new)
        t_event = np.inf
        status = RUNNING
        crossed = False
        for e in range(N_EVENTS):
            if g_old[e] > 0.0 and g_new[e] <= 0.0:
                crossed = True
        samples = n_out < n_samples_max and (n_out * out_dt) <= t_new
        if not crossed and p[P_SGN_EXACT] > 0.5 and int(p[P_CONTACT_STATE]) != FLIGHT:
            # the moments' events are probed inside every step (locate_events), on the dense
            # output; a step without samples is probed first on its cubic Hermite interpolant
            # (no evaluation), and only a crossing there brings the dense output
            crossed = samples or hermite_probe_crossed(F, y, f, y_new, f_new, hh, p, rigid, g_old, ymid)
        need_dense = crossed or samples
        if need_dense:
            for s in range(3):
                for k in range(n):
                    acc = 0.0
                    for j in range(n_st + 1 + s):
                        acc += A_EXTRA[s, j] * K[j, k]
                    ytmp[k] = y[k] + hh * acc
                rhs(ytmp, p, rigid, K[n_st + 1 + s])
            counters[0] += 3
            for k in range(n):
                dlt = y_new[k] - y[k]
                F[0, k] = dlt
                F[1, k] = hh * f[k] - dlt
                F[2, k] = 2.0 * dlt - hh * (f_new[k] + f[k])
            for r in range(4):
                for k in range(n):
                    acc = 0.0
                    for j in range(16):
                        acc += D[r, j] * K[j, k]
                    F[3 + r, k] = hh * acc
            have_dense = True
        if crossed:
            t_event, status = locate_events(DENSE_DOP853, F, y, t, hh, g_old, g_new, p, rigid, theta_min,
                                            mu_max, counters)
        t_lim = min(t_new, t_event)
        if have_dense:
            n_out = emit_samples(DENSE_DOP853, F, y, t, hh, t_lim, out_dt, out_t, out_y, n_out)
        if status != RUNNING:
            n_out = finish_at_event(DENSE_DOP853, F, y, t, hh, t_event, y, f, p, rigid, counters, out_t, out_y,
                                    n_out, ymid)
            return status, t_event, h_next, n_out
        take_step(y, f, g_old, y_new, f_new, g_new)
        t = t_new
        h = h_next
        if t >= t_end:
            return COMPLETED, t, h, n_out
    return RUNNING, t, h, n_out
