"""The floating frame's contact states and the compiled loop that integrates them (docs/modes.md).

``core.modal`` holds the reduced equations of the rolling disk with several modes; here are the
unreduced equations of the same floating frame, which the unilateral contact needs (sliding: the gap's
acceleration held at 0 by the normal force, Coulomb's friction against the slip of the material point at
the contact point; flight: no contact force), the contact states' events, and the DOP853 loop that
integrates any of them (the rolling one too: ``eulerdisk.modal``'s runs). The unreduced state is ``yf =
[x1, y1, z1, phi, theta, psi, q (k), x1', y1', z1', phi', theta', psi', q' (k)]`` (:func:`n_free`); a
sliding or flying segment integrates ``dissipated, friction_work`` after it (:func:`n_contact`). The
velocities ``v = (r1', phi', theta', psi', q')`` obey ``M v' = f + J^T F``: ``M`` the mass matrix of the
kinetic energy ``T`` of ``core.modal``'s docstring with ``r1'`` free, ``J`` the map of ``v`` to the
velocity ``v_P = r1' + omega x rho + W' a3`` of the material point at the deformed rim's lowest point,
``F`` the table's force there (its virtual power ``F . v_P``). With the three no-slip multipliers they
are ``core.modal``'s reduced equations (tests/test_modal_contact.py).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from eulerdisk.core.integrate import (
    DENSE_DOP853,
    DOP_A,
    DOP_A_EXTRA,
    DOP_B,
    DOP_D,
    DOP_E3,
    DOP_E5,
    _dense_eval,
    dense_eval,
)
from eulerdisk.core.linalg import _solve_general, lu_factor, lu_solve
from eulerdisk.core.modal import (
    COMPLETED,
    CONTACT_LOST,
    FAILED,
    I_FORCE,
    I_POWER,
    I_SECOND,
    I_SHIFT,
    I_V1,
    I_W,
    I_WA,
    N_INFO,
    PM_G,
    PM_I1,
    PM_I3,
    PM_M,
    PM_R,
    RUNNING,
    SHAPE_DAMPING,
    SHAPE_MASS,
    SHAPE_MEAN,
    SHAPE_STIFFNESS,
    THETA_MIN,
    _moments,
    _rim_kinematics,
    accelerations,
    centre_velocity,
    floating_energy,
    rhs,
    rim_sums,
)

ROLLING, SLIDING, FLIGHT = 0, 1, 2
#: the contact parameters ``cp``: the state, mu_static, mu_kinetic, the slip onset direction s0 (2),
#: the stick speed, the blend speed of the direction, the impact event's arming depth
CP_MODE, CP_MU_S, CP_MU_K, CP_SX, CP_SY, CP_V_STICK, CP_V_BLEND, CP_GAP_ARM = range(8)
N_CP = 8
#: the events of the contact states (``info`` entries beyond the rolling ones)
I_VP = 11  # velocity of the material point at the contact point, v_P (3 entries) [m/s]
I_FRICTION_POWER = 14  # F_t . v_P [W] (<= 0)
I_GAP = 15  # z1 - R sin(theta) + W cos(theta) [m]
I_COMPLIANCE = 16  # sliding: Z . C M^-1 C^T d, the normal compliance (> 0 for a consistent slide) [1/kg]
#: the run status of the contact's events (beyond RUNNING .. FAILED)
SLIP, STICK, IMPACT = 6, 7, 8
N_EVENTS = 4


def n_free(k: int) -> int:
    """Length of the unreduced state ``yf`` for ``k`` shapes."""
    return 12 + 2 * k


def n_contact(k: int) -> int:
    """Length of the integrator state of a sliding or flying segment: ``yf``, dissipated, friction work."""
    return 14 + 2 * k


@numba.njit(cache=True, nogil=True, error_model="numpy")
def rolling_contact():
    """The contact parameters of the bilateral rolling contact (no slip event: mu infinite)."""
    cp = np.zeros(N_CP)
    cp[CP_MODE] = ROLLING
    cp[CP_MU_S] = np.inf
    cp[CP_MU_K] = np.inf
    cp[CP_SX] = 1.0
    return cp


@numba.njit(cache=True, nogil=True, error_model="numpy")
def free_system(yf, pm, shapes, moments, M, f, J, a10, info):
    """The unreduced equations ``M v' = f + J^T F`` at ``yf`` (``v = (r1', phi', theta', psi', q')``, ``6 + k``):
    ``M`` the full mass matrix of ``T`` (module docstring), ``f`` everything but the contact force, ``J``
    (``3 x (6 + k)``) the map of ``v`` to the velocity ``v_P = r1' + omega x rho + W' a3`` of the material
    point at the deformed rim's lowest point (``J = [I, -Bv]``, the contact force's virtual power ``F . v_P``),
    ``a10`` its rate's velocity part (``v_P' = J v' - a10``). ``moments``: whether the dissipative moments
    act (they model the contact's losses: none in flight, as the rigid disk's ``core.free``; the structural
    damping always). ``info``: the dissipated power (moments and damping), W, W_a, the shift, the
    neglected term, v_P and the gap."""
    k = shapes.shape[0]
    nu = 3 + k
    nv = 6 + k
    m = pm[PM_M]
    R = pm[PM_R]
    g = pm[PM_G]
    I3 = pm[PM_I3]
    th = yf[4]
    psi = yf[5]
    q = yf[6:6 + k]
    v1 = yf[6 + k:9 + k]
    fd = yf[9 + k]
    td = yf[10 + k]
    pd = yf[11 + k]
    qd = yf[12 + k:12 + 2 * k]
    Z, e1, e2, a3, eP, rho, om, a3d, Bv, a10_, W, Wa, Wd, Wad = _rim_kinematics(yf[3], th, psi, q, qd, fd, td, pd,
                                                                            R, shapes)
    cth = math.cos(th)
    sth = math.sin(th)
    s = 0.0
    sd = 0.0
    mu = 0.0
    mud = 0.0
    for j in range(k):
        s += shapes[j, SHAPE_MEAN] * q[j]
        sd += shapes[j, SHAPE_MEAN] * qd[j]
        mu += shapes[j, SHAPE_MASS] * q[j] * q[j]
        mud += 2.0 * shapes[j, SHAPE_MASS] * q[j] * qd[j]
    It = pm[PM_I1] + mu
    Om3 = pd + fd * cth
    for r in range(nv):
        for c in range(nv):
            M[r, c] = 0.0
    for i in range(3):
        M[i, i] = m
        a10[i] = a10_[i]
        # r1' . (s a3)': s a3_phi = s sin(theta) e1, s a3_theta = s e_P, S_j a3
        M[i, 3] = s * sth * e1[i]
        M[i, 4] = s * eP[i]
        for j in range(k):
            M[i, 6 + j] = shapes[j, SHAPE_MEAN] * a3[i]
        for c in range(3, nv):
            M[c, i] = M[i, c]
        f[i] = -(2.0 * sd * a3d[i] + s * (2.0 * fd * td * cth * e1[i] + fd * fd * sth * e2[i] - td * td * a3[i])
                 + m * g * Z[i])
    M[3, 3] = It * sth * sth + I3 * cth * cth
    M[3, 5] = I3 * cth
    M[5, 3] = I3 * cth
    M[4, 4] = It
    M[5, 5] = I3
    Q_phi, Q_theta, Q_psi = 0.0, 0.0, 0.0
    if moments:
        Q_phi, Q_theta, Q_psi, _, _, _ = _moments(th, fd, td, pd, pm)
    f[3] = -(mud * fd * sth * sth + 2.0 * It * fd * td * sth * cth + I3 * (-fd * td * sth * cth - Om3 * td * sth)
             - Q_phi)
    f[4] = -(mud * td - It * fd * fd * sth * cth + I3 * Om3 * fd * sth - s * g * sth - Q_theta)
    f[5] = -(-I3 * fd * td * sth - Q_psi)
    wperp2 = td * td + fd * fd * sth * sth
    power = Q_phi * fd + Q_theta * td + Q_psi * pd
    for j in range(k):
        mj = shapes[j, SHAPE_MASS]
        M[6 + j, 6 + j] = mj
        cj = shapes[j, SHAPE_DAMPING]
        f[6 + j] = -(-mj * q[j] * wperp2 + shapes[j, SHAPE_STIFFNESS] * q[j] + g * shapes[j, SHAPE_MEAN] * cth
                     + cj * qd[j])
        power -= cj * qd[j] * qd[j]
    for i in range(3):
        for c in range(3):
            J[i, c] = 1.0 if i == c else 0.0
        for c in range(nu):
            J[i, 3 + c] = -Bv[i, c]
    for i in range(3):
        acc = v1[i]
        for c in range(nu):
            acc -= Bv[i, c] * yf[9 + k + c]
        info[I_VP + i] = acc
    info[I_POWER] = power
    info[I_W] = W
    info[I_WA] = Wa
    info[I_SHIFT] = -Wa * cth / sth
    info[I_SECOND] = Wa * Wa * cth * cth / (2.0 * R * sth)
    info[I_GAP] = yf[2] - R * sth + W * cth
    for i in range(3):
        info[I_V1 + i] = v1[i]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def slip_direction(vx, vy, cp):
    """The unit direction the friction of a sliding segment acts against: ``(v_P + v_blend s0) / |...|``
    (``s0`` the onset direction, ``cp[CP_SX:CP_SY + 1]``; the blend keeps it defined where the slip starts
    from rest, as the rigid disk's Cartesian sliding state does, ``core.free.slip_direction``)."""
    bx = vx + cp[CP_V_BLEND] * cp[CP_SX]
    by = vy + cp[CP_V_BLEND] * cp[CP_SY]
    b = math.sqrt(bx * bx + by * by)
    return bx / b, by / b


@numba.njit(cache=True, nogil=True, error_model="numpy")
def free_accelerations(yf, pm, shapes, cp, acc, info):
    """``acc = v'`` of the unreduced equations in the contact state ``cp[CP_MODE]``, the contact force
    in ``info[I_FORCE:I_FORCE + 3]`` and the friction's power in ``info[I_FRICTION_POWER]``:

    - ``ROLLING``: the three multipliers that keep ``v_P' = 0`` (``J M^-1 J^T F = a10 - J M^-1 f``);
    - ``SLIDING``: ``F = N (Z - mu_k s)`` with the slip direction ``s`` (:func:`slip_direction`) and
      ``N`` keeping the gap's acceleration ``Z . v_P'`` at 0;
    - ``FLIGHT``: ``F = 0``."""
    k = shapes.shape[0]
    nv = 6 + k
    M = np.empty((nv, nv))
    f = np.empty(nv)
    J = np.empty((3, nv))
    a10 = np.empty(3)
    mode = int(cp[CP_MODE])
    free_system(yf, pm, shapes, mode != FLIGHT, M, f, J, a10, info)
    piv = np.empty(nv, dtype=np.int64)
    lu_factor(M, piv, nv)
    for c in range(nv):
        acc[c] = f[c]
    lu_solve(M, piv, acc, nv)
    F = np.zeros(3)
    info[I_COMPLIANCE] = 0.0
    if mode == ROLLING or mode == SLIDING:
        X = np.empty((3, nv))  # M^-1 J^T
        for i in range(3):
            for c in range(nv):
                X[i, c] = J[i, c]
            lu_solve(M, piv, X[i], nv)
        b = np.empty(3)  # a10 - J M^-1 f
        for i in range(3):
            s_ = a10[i]
            for c in range(nv):
                s_ -= J[i, c] * acc[c]
            b[i] = s_
        A = np.empty((3, 3))  # J M^-1 J^T
        for i in range(3):
            for j in range(3):
                s_ = 0.0
                for c in range(nv):
                    s_ += J[i, c] * X[j, c]
                A[i, j] = s_
        if mode == ROLLING:
            _solve_general(A, b, 3, F, np.empty(3, dtype=np.int64))
        else:
            sx, sy = slip_direction(info[I_VP], info[I_VP + 1], cp)
            d0 = -cp[CP_MU_K] * sx
            d1 = -cp[CP_MU_K] * sy
            compliance = A[2, 0] * d0 + A[2, 1] * d1 + A[2, 2]
            info[I_COMPLIANCE] = compliance
            normal = b[2] / compliance
            F[0] = normal * d0
            F[1] = normal * d1
            F[2] = normal
        for c in range(nv):
            acc[c] += X[0, c] * F[0] + X[1, c] * F[1] + X[2, c] * F[2]
    for i in range(3):
        info[I_FORCE + i] = F[i]
    info[I_FRICTION_POWER] = F[0] * info[I_VP] + F[1] * info[I_VP + 1]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def free_energy(yf, pm, shapes):
    """``(T, V)`` [J] at the unreduced state ``yf`` (``V`` with gravity from ``z1 = 0`` at the table)."""
    k = shapes.shape[0]
    return floating_energy(yf[2], yf[3], yf[4], yf[6:6 + k], yf[6 + k:9 + k], yf[9 + k], yf[10 + k], yf[11 + k],
                           yf[12 + k:12 + 2 * k], pm, shapes)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def rhs_contact(y, pm, shapes, cp, dy, info):
    """``dy = y'`` in the contact state ``cp[CP_MODE]``: :func:`rhs` of the reduced rolling state, or the
    unreduced equations (:func:`free_accelerations`) of a sliding or flying segment, whose state
    (:func:`n_contact`) integrates the dissipated energy and the friction's work after ``yf``."""
    if int(cp[CP_MODE]) == ROLLING:
        rhs(y, pm, shapes, dy, info)
        return
    k = shapes.shape[0]
    nv = 6 + k
    acc = np.empty(nv)
    free_accelerations(y[:12 + 2 * k], pm, shapes, cp, acc, info)
    for c in range(nv):
        dy[c] = y[nv + c]
        dy[nv + c] = acc[c]
    dy[12 + 2 * k] = -info[I_POWER]
    dy[13 + 2 * k] = -info[I_FRICTION_POWER]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _event_values(y, info, cp, theta_min, g):
    """The :data:`N_EVENTS` event functions of the contact state ``cp[CP_MODE]`` (each fires crossing from
    > 0 to <= 0; :func:`event_status` names them): ``g[0] = theta - theta_min``, and

    - rolling: ``g[1] = N``, ``g[2] = mu_s N - |F_t|`` (the slip; 1 with mu infinite), ``g[3] = 1``;
    - sliding: ``g[1] = N``, ``g[2] = |v_P| - v_stick`` (the slip slowed to a stop), ``g[3] = max(v_P .
      s0 + v_blend / 2, g[2])`` (a slip that reverses against its onset before it reached v_stick);
    - flight: ``g[1] = gap + gap_arm`` (the rim reached the table), ``g[2] = g[3] = 1``."""
    mode = int(cp[CP_MODE])
    g[2] = 1.0
    g[3] = 1.0
    if mode == FLIGHT:
        g[0] = y[4] - theta_min
        g[1] = info[I_GAP] + cp[CP_GAP_ARM]
        return
    g[0] = (y[3] if mode == ROLLING else y[4]) - theta_min
    g[1] = info[I_FORCE + 2]  # the normal force
    if mode == ROLLING:
        if math.isfinite(cp[CP_MU_S]):
            g[2] = cp[CP_MU_S] * info[I_FORCE + 2] - math.sqrt(info[I_FORCE] ** 2 + info[I_FORCE + 1] ** 2)
        return
    vx = info[I_VP]
    vy = info[I_VP + 1]
    g[2] = math.sqrt(vx * vx + vy * vy) - cp[CP_V_STICK]
    g[3] = max(vx * cp[CP_SX] + vy * cp[CP_SY] + 0.5 * cp[CP_V_BLEND], g[2])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def event_status(e, mode):
    """The run status of event ``e`` (:func:`_event_values`) in the contact state ``mode``."""
    if e == 0:
        return THETA_MIN
    if e == 1:
        return IMPACT if mode == FLIGHT else CONTACT_LOST
    if mode == ROLLING:
        return SLIP
    return STICK


@numba.njit(cache=True, nogil=True, error_model="numpy")
def integrate_chunk(t, y, f, h, t_end, t_stop, max_steps, pm, shapes, cp, rtol, atol, h_max, theta_min,
                    out_dt, out_t, out_y, n_out, counters, A, B, E3, E5, D, A_EXTRA):
    """DOP853 (the tables of ``core._dop853_tables``, the step-size control of ``core.integrate``)
    from ``(t, y, f)`` to ``t_stop``, an event of the contact state ``cp[CP_MODE]`` (:func:`_event_values`:
    theta reaches ``theta_min``, ``THETA_MIN``; the normal force reaches 0, ``CONTACT_LOST``; the slip,
    ``SLIP``; the stick, ``STICK``; the impact, ``IMPACT``; located on the dense output by bisection) or
    ``max_steps`` steps; samples on the grid ``k out_dt`` into ``out_t, out_y`` from ``n_out``.
    Returns ``(status, t, h, n_out)``; ``counters`` = [rhs evaluations, accepted, rejected]."""
    n = y.shape[0]
    n_st = 12
    Kst = np.zeros((16, n))
    y_new = np.empty(n)
    f_new = np.empty(n)
    ytmp = np.empty(n)
    scale = np.empty(n)
    F = np.empty((7, n))
    info = np.empty(N_INFO)
    ftmp = np.empty(n)
    g_old = np.empty(N_EVENTS)
    g_new = np.empty(N_EVENTS)
    rhs_contact(y, pm, shapes, cp, ftmp, info)
    _event_values(y, info, cp, theta_min, g_old)
    steps = 0
    while steps < max_steps:
        if t >= t_stop:
            return (RUNNING if t < t_end else COMPLETED), t, h, n_out
        h_min = 10.0 * (np.nextafter(t, np.inf) - t)
        if h > h_max:
            h = h_max
        accepted = False
        h_next = h
        t_new = t
        hh = h
        while not accepted:
            if h < h_min:
                return FAILED, t, h, n_out
            t_new = t + h
            if t_new >= t_stop:
                t_new = t_stop
            hh = t_new - t
            for c in range(n):
                Kst[0, c] = f[c]
            for s in range(1, n_st):
                for c in range(n):
                    acc = 0.0
                    for j in range(s):
                        acc += A[s, j] * Kst[j, c]
                    ytmp[c] = y[c] + hh * acc
                rhs_contact(ytmp, pm, shapes, cp, Kst[s], info)
            for c in range(n):
                acc = 0.0
                for j in range(n_st):
                    acc += B[j] * Kst[j, c]
                y_new[c] = y[c] + hh * acc
            rhs_contact(y_new, pm, shapes, cp, f_new, info)
            for c in range(n):
                Kst[n_st, c] = f_new[c]
            counters[0] += n_st
            finite = True
            for c in range(n):
                scale[c] = atol + max(abs(y[c]), abs(y_new[c])) * rtol
                if not math.isfinite(y_new[c]):
                    finite = False
            if finite:
                e5 = 0.0
                e3 = 0.0
                for c in range(n):
                    a5 = 0.0
                    a3 = 0.0
                    for j in range(n_st + 1):
                        a5 += E5[j] * Kst[j, c]
                        a3 += E3[j] * Kst[j, c]
                    e5 += (a5 / scale[c]) ** 2
                    e3 += (a3 / scale[c]) ** 2
                err = 0.0 if (e5 == 0.0 and e3 == 0.0) else hh * e5 / math.sqrt((e5 + 0.01 * e3) * n)
            else:
                err = np.inf
            if err < 1.0:
                factor = 10.0 if err == 0.0 else min(10.0, 0.9 * err ** (-0.125))
                accepted = True
                h_next = hh * factor
            else:
                h = hh * (max(0.2, 0.9 * err ** (-0.125)) if math.isfinite(err) else 0.1)
                counters[2] += 1
        steps += 1
        counters[1] += 1
        _event_values(y_new, info, cp, theta_min, g_new)
        crossed = False
        for e in range(N_EVENTS):
            if g_old[e] > 0.0 and g_new[e] <= 0.0:
                crossed = True
        samples = n_out < out_t.shape[0] and n_out * out_dt <= t_new
        if crossed or samples:
            for s in range(3):
                for c in range(n):
                    acc = 0.0
                    for j in range(n_st + 1 + s):
                        acc += A_EXTRA[s, j] * Kst[j, c]
                    ytmp[c] = y[c] + hh * acc
                rhs_contact(ytmp, pm, shapes, cp, Kst[n_st + 1 + s], info)
            counters[0] += 3
            for c in range(n):
                dlt = y_new[c] - y[c]
                F[0, c] = dlt
                F[1, c] = hh * f[c] - dlt
                F[2, c] = 2.0 * dlt - hh * (f_new[c] + f[c])
            for r in range(4):
                for c in range(n):
                    acc = 0.0
                    for j in range(16):
                        acc += D[r, j] * Kst[j, c]
                    F[3 + r, c] = hh * acc
        t_event = np.inf
        status = RUNNING
        if crossed:  # the earliest crossing, by bisection of each event function on the dense output
            t_event, status = locate_events(DENSE_DOP853, F, y, t, hh, g_old, g_new, pm, shapes, cp, theta_min,
                                            counters)
        t_lim = min(t_new, t_event)
        while n_out < out_t.shape[0] and n_out * out_dt <= t_lim:
            ts = n_out * out_dt
            _dense_eval(F, y, (ts - t) / hh, out_y[n_out])
            out_t[n_out] = ts
            n_out += 1
        if status != RUNNING:
            n_out = finish_at_event(DENSE_DOP853, F, y, t, hh, t_event, y, f, pm, shapes, cp, counters, out_t,
                                    out_y, n_out, ytmp)
            return status, t_event, h_next, n_out
        for c in range(n):
            y[c] = y_new[c]
            f[c] = f_new[c]
        for e in range(N_EVENTS):
            g_old[e] = g_new[e]
        t = t_new
        h = h_next
        if t >= t_end:
            return COMPLETED, t, h, n_out
    return RUNNING, t, h, n_out


#: the DOP853 tables as the loop takes them
TABLES = (DOP_A, DOP_B, DOP_E3, DOP_E5, DOP_D, DOP_A_EXTRA)


# ------------------------------------------------------------------ for core.radau's loop
@numba.njit(cache=True, nogil=True, error_model="numpy")
def event_functions(y, pm, shapes, cp, theta_min, g):
    """The event functions of the contact state ``cp[CP_MODE]`` at ``y`` (:func:`_event_values`)."""
    info = np.empty(N_INFO)
    if int(cp[CP_MODE]) == ROLLING:
        accelerations(y, pm, shapes, np.empty(3 + shapes.shape[0]), info)
    else:
        free_accelerations(y[:12 + 2 * shapes.shape[0]], pm, shapes, cp, np.empty(6 + shapes.shape[0]), info)
    _event_values(y, info, cp, theta_min, g)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def locate_events(kind, F, y_old, t, hh, g_old, g_new, pm, shapes, cp, theta_min, counters):
    """The earliest crossing of :func:`event_functions` in the step ``[t, t + hh]``, by bisection on
    the step's dense output (``kind``: ``core.integrate.dense_eval``'s), as :func:`integrate_chunk`
    does on DOP853's. Returns ``(t_event, status)``, ``(inf, RUNNING)`` if none crossed."""
    ymid = np.empty(y_old.shape[0])
    g_mid = np.empty(N_EVENTS)
    t_event = np.inf
    status = RUNNING
    for e in range(N_EVENTS):
        if not (g_old[e] > 0.0 and g_new[e] <= 0.0):
            continue
        lo = 0.0
        hi = 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            dense_eval(kind, F, y_old, mid, ymid)
            event_functions(ymid, pm, shapes, cp, theta_min, g_mid)
            counters[0] += 1
            if g_mid[e] > 0.0:
                lo = mid
            else:
                hi = mid
        te = t + hi * hh
        if te < t_event:
            t_event = te
            status = event_status(e, int(cp[CP_MODE]))
    return t_event, status


@numba.njit(cache=True, nogil=True, error_model="numpy")
def finish_at_event(kind, F, y_old, t, hh, t_event, y, f, pm, shapes, cp, counters, out_t, out_y, n_out, ytmp):
    """Move ``(y, f)`` to the event on the step's dense output and write it as the last sample;
    returns the sample count."""
    dense_eval(kind, F, y_old, (t_event - t) / hh, ytmp)
    for c in range(y.shape[0]):
        y[c] = ytmp[c]
    rhs_contact(y, pm, shapes, cp, f, np.empty(N_INFO))
    counters[0] += 1
    if n_out < out_t.shape[0]:
        out_t[n_out] = t_event
        for c in range(y.shape[0]):
            out_y[n_out, c] = y[c]
        n_out += 1
    return n_out


# ------------------------------------------------------------------ the unilateral contact's samples
@numba.njit(cache=True, nogil=True, error_model="numpy")
def rolling_to_free(y, pm, shapes, yf):
    """The unreduced state ``yf`` (:func:`n_free`) of the reduced rolling state ``y``: ``z1`` on the
    table (``R sin(theta) - W cos(theta)``) and the centre's velocity from the rolling condition."""
    k = shapes.shape[0]
    W, _, _, _, _ = rim_sums(y[4], y[5:5 + k], y[8 + k:8 + 2 * k], shapes)
    vx, vy, vz = centre_velocity(y, pm, shapes)
    yf[0] = y[0]
    yf[1] = y[1]
    yf[2] = pm[PM_R] * math.sin(y[3]) - W * math.cos(y[3])
    for c in range(3 + k):
        yf[3 + c] = y[2 + c]
        yf[9 + k + c] = y[5 + k + c]
    yf[6 + k] = vx
    yf[7 + k] = vy
    yf[8 + k] = vz


#: the columns of :func:`contact_outputs`
CO_FORCE, CO_W, CO_WA, CO_SHIFT, CO_SECOND, CO_V1, CO_T, CO_V, CO_VP, CO_GAP, CO_COMPLIANCE = (0, 3, 4, 5, 6, 7, 10,
                                                                                              11, 12, 15, 16)
N_CO = 17


@numba.njit(cache=True, nogil=True, error_model="numpy")
def contact_outputs(YF, state, S0, pm, shapes, cp, out):
    """Per sample (row of ``YF``, unreduced, in the contact state ``state[i]`` with the slip onset
    direction ``S0[i]``): ``out[i]`` = the contact force (3), W, W_a, R delta, the neglected term, r1'
    (3), T, V, v_P (3), the gap and the sliding compliance (:data:`N_CO` columns)."""
    k = shapes.shape[0]
    acc = np.empty(6 + k)
    info = np.empty(N_INFO)
    c = cp.copy()
    for i in range(YF.shape[0]):
        yf = YF[i, :12 + 2 * k]
        c[CP_MODE] = state[i]
        c[CP_SX] = S0[i, 0]
        c[CP_SY] = S0[i, 1]
        free_accelerations(yf, pm, shapes, c, acc, info)
        for j in range(3):
            out[i, CO_FORCE + j] = info[I_FORCE + j]
            out[i, CO_V1 + j] = info[I_V1 + j]
            out[i, CO_VP + j] = info[I_VP + j]
        out[i, CO_W] = info[I_W]
        out[i, CO_WA] = info[I_WA]
        out[i, CO_SHIFT] = info[I_SHIFT]
        out[i, CO_SECOND] = info[I_SECOND]
        T, V = free_energy(yf, pm, shapes)
        out[i, CO_T] = T
        out[i, CO_V] = V
        out[i, CO_GAP] = info[I_GAP]
        out[i, CO_COMPLIANCE] = info[I_COMPLIANCE]
