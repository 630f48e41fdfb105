"""Derived output quantities evaluated on stored states (compiled, plain arrays)."""

from __future__ import annotations

import math

import numba
import numpy as np

from eulerdisk.core._generated import (
    contact_jacobian,
    contact_offset,
    contact_residuals,
    energies,
    free_energies,
    free_system,
    reduced_system,
)
from eulerdisk.core.free import I_AP, I_DIR, I_MOMENT, I_MU, I_NORMAL, N_INFO, free_accelerations
from eulerdisk.core.integrate import _accelerations, force_of, rhs
from eulerdisk.core.layout import P_CONTACT_STATE, P_MOMENT_MODE, P_SGN_EXACT
from eulerdisk.core.modal import SHAPE_MASS, SHAPE_STIFFNESS, rim_coefficient
from eulerdisk.core.stick import exact_accelerations

#: columns of the array returned by :func:`evaluate_outputs`
OUTPUT_COLUMNS = (
    "z1", "x1_dot", "y1_dot", "z1_dot",
    "phi_ddot", "theta_ddot", "psi_ddot", "w1_ddot",
    "Fx", "Fy", "Fz",
    "contact_x", "contact_y",
    "kinetic_energy", "gravity_energy", "elastic_energy",
    "contact_height_residual", "contact_velocity_residual",
)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def sample_params(p, MODES, i, q):
    """``q``: the parameters of sample ``i``: ``p`` with, under the exact moment law, the sample's
    moment modes ``MODES[i]`` (``core.stick``; the run's modes change from segment to segment)."""
    if p[P_SGN_EXACT] > 0.5:
        for k in range(3):
            q[P_MOMENT_MODE + k] = MODES[i, k]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def evaluate_moments(Y, p, rigid, MODES, out):
    """The set-valued moments ``m_i`` [N m] about ``e_i`` (``out[i, 0:3]``) at each stored rolling
    state under the exact moment law (``core.stick.exact_accelerations``; sticking components:
    the constraint's multiplier)."""
    q = p.copy()
    yr = np.empty(Y.shape[1])
    ud = np.empty(4)
    info = np.empty(2)
    m = np.empty(3)
    for i in range(Y.shape[0]):
        sample_params(p, MODES, i, q)
        for k in range(Y.shape[1]):
            yr[k] = Y[i, k]
        if rigid:
            yr[5] = 0.0
            yr[9] = 0.0
        exact_accelerations(yr, q, rigid, ud, m, info)
        for k in range(3):
            out[i, k] = m[k]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def evaluate_outputs(Y, p, rigid, MODES, out):
    """Fill ``out[i, :]`` (columns ``OUTPUT_COLUMNS``) for each stored state ``Y[i]``
    (``MODES``: the moment modes of each sample under the exact moment law, :func:`sample_params`).

    The centre's rates are the integrator's (``rhs``); the constraint residuals evaluate
    the *symbolically derived* constraints (eqs. 8-10) on them, an independent check.
    """
    n = Y.shape[0]
    q = p.copy()
    dy = np.empty(Y.shape[1])
    v = np.empty(3)
    lam = np.empty(3)
    off = np.empty(3)
    e = np.empty(3)
    res = np.empty(4)
    R = p[1]
    yr = np.empty(Y.shape[1])
    for i in range(n):
        y = Y[i]
        sample_params(p, MODES, i, q)
        # a rigid solve (model.rigid, or the quasi-static reduction, whose w1 is an output
        # only) evaluates the motion and the force of the rigid disk, as integrated
        if rigid:
            for k in range(Y.shape[1]):
                yr[k] = y[k]
            yr[5] = 0.0
            yr[9] = 0.0
            rhs(yr, q, rigid, dy)
            force_of(yr, dy, q, lam)
        else:
            rhs(y, q, rigid, dy)
            force_of(y, dy, q, lam)
        v[0] = dy[0]
        v[1] = dy[1]
        v[2] = R * math.cos(y[3]) * y[7]
        contact_residuals(y, R * math.sin(y[3]), v, p, res)
        contact_offset(y, p, off)
        energies(y, p, e)
        out[i, 0] = R * math.sin(y[3])
        out[i, 1] = v[0]
        out[i, 2] = v[1]
        out[i, 3] = v[2]
        for k in range(4):
            out[i, 4 + k] = dy[6 + k]
        out[i, 8] = lam[0]
        out[i, 9] = lam[1]
        out[i, 10] = lam[2]
        out[i, 11] = y[0] + off[0]
        out[i, 12] = y[1] + off[1]
        out[i, 13] = e[0]
        out[i, 14] = e[1]
        out[i, 15] = e[2]
        out[i, 16] = abs(res[0])
        out[i, 17] = math.sqrt(res[1] * res[1] + res[2] * res[2] + res[3] * res[3])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _w1_residual(y, ud_r, p, w1, yy, Mr, fr):
    """Row 4 of the reduced equations with ``w1'' = w1' = 0``: ``fr[3] - Mr[3, :3] u'_r``
    (``yy``, ``Mr``, ``fr``: work arrays)."""
    for k in range(y.shape[0]):
        yy[k] = y[k]
    yy[5] = w1
    yy[9] = 0.0
    reduced_system(yy, p, Mr, fr)
    return fr[3] - (Mr[0, 3] * ud_r[0] + Mr[1, 3] * ud_r[1] + Mr[2, 3] * ud_r[2])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _quasi_static_solve(y, p, w_start, ud, yy, Mr, fr):
    """``w1`` of the quasi-static balance at the rigid state ``y`` (``y[5] = y[9] = 0``):
    secant iterations from ``w_start`` and ``w_start + 1e-6 c``; the residual is linear in
    ``w1`` up to O(w1 / R) terms, so the second step is converged to round-off.  Stops when
    a step changes ``w1`` by less than 1e-14 of it (or 1e-20 m)."""
    _accelerations(y, p, True, ud)
    w0 = w_start
    f0 = _w1_residual(y, ud, p, w0, yy, Mr, fr)
    w1 = w_start + 1e-6 * p[2]
    f1 = _w1_residual(y, ud, p, w1, yy, Mr, fr)
    for _k in range(6):
        if f1 == f0:
            break
        w2 = w1 - f1 * (w1 - w0) / (f1 - f0)
        if abs(w2 - w1) <= max(1e-14 * abs(w2), 1e-20):
            return w2
        w0, f0 = w1, f1
        w1 = w2
        f1 = _w1_residual(y, ud, p, w1, yy, Mr, fr)
    return w1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def quasi_static_w1(Y, p, MODES, out):
    """Quasi-static bending amplitude at each stored state of a rigid-disk run.

    The mode follows its forcing: ``w1`` solves the ``w1`` equation with the mode's own
    inertia and damping dropped (``w1'' = w1' = 0``), given the rigid accelerations
    (singular perturbation, leading order; error ~ (forcing frequency / bending frequency)^2).
    Secant iterations (:func:`_quasi_static_solve`), each sample starting from the previous
    sample's value. ``MODES``: as for :func:`evaluate_outputs`.
    """
    q = p.copy()
    n_y = Y.shape[1]
    ud = np.empty(4)
    y = np.empty(n_y)
    yy = np.empty(n_y)
    Mr = np.empty((4, 4))
    fr = np.empty(4)
    w = 0.0
    for i in range(Y.shape[0]):
        for k in range(n_y):
            y[k] = Y[i, k]
        y[5] = 0.0
        y[9] = 0.0
        sample_params(p, MODES, i, q)
        w = _quasi_static_solve(y, q, w, ud, yy, Mr, fr)
        out[i] = w


@numba.njit(cache=True, nogil=True, error_model="numpy")
def quasi_static_w1_rate(Y, W1, p, MODES, out):
    """Time derivative of the quasi-static ``w1`` along the rigid motion, at each stored state
    (``W1``: the quasi-static ``w1`` there, from :func:`quasi_static_w1`).

    ``w1_qs`` is a function of the state, so ``d w1_qs / dt = grad(w1_qs) . y'``: a central
    difference along the flow, ``(w1_qs(y + dt y') - w1_qs(y - dt y')) / (2 dt)``, with
    ``dt = 1e-5 / max(|phi'|, |theta'|, |psi'|, 1 rad/s)`` (the state moves by ~1e-5 rad, so the
    truncation error is ~1e-10 relative and round-off ~1e-11). Unlike differences between
    samples it does not depend on the output interval. ``MODES``: as for :func:`evaluate_outputs`.
    """
    q = p.copy()
    n_y = Y.shape[1]
    yr = np.empty(n_y)
    f = np.empty(n_y)
    ys = np.empty(n_y)
    ud = np.empty(4)
    yy = np.empty(n_y)
    Mr = np.empty((4, 4))
    fr = np.empty(4)
    for i in range(Y.shape[0]):
        for k in range(n_y):
            yr[k] = Y[i, k]
        yr[5] = 0.0
        yr[9] = 0.0
        sample_params(p, MODES, i, q)
        rhs(yr, q, True, f)
        rate = max(abs(yr[6]), abs(yr[7]), abs(yr[8]), 1.0)
        dt = 1e-5 / rate
        for k in range(n_y):
            ys[k] = yr[k] + dt * f[k]
        ys[5] = 0.0
        ys[9] = 0.0
        w_plus = _quasi_static_solve(ys, q, W1[i], ud, yy, Mr, fr)
        for k in range(n_y):
            ys[k] = yr[k] - dt * f[k]
        ys[5] = 0.0
        ys[9] = 0.0
        w_minus = _quasi_static_solve(ys, q, W1[i], ud, yy, Mr, fr)
        out[i] = (w_plus - w_minus) / (2.0 * dt)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def evaluate_free_outputs(Y, FREE, STATE, DIR, p, rigid, MODES, out, MOM):
    """:func:`evaluate_outputs` for the sliding and flight samples (``STATE[i] != 0``) of a run
    with contact states, from the unreduced equations (``core.free``): ``Y`` in the rolling
    layout, ``FREE[i] = (z1, x1', y1', z1')``, ``DIR[i, :2]`` the friction's slip direction at
    the sample (``core.free.slip_direction``), ``MODES`` the moment modes (:func:`sample_params`).
    ``MOM[i]`` receives the set-valued moments [N m] of the exact moment law (0 in flight, and
    for the regularised laws). Rows of rolling samples are left as they are."""
    yf = np.empty(14)
    qdd = np.empty(7)
    info = np.empty(N_INFO)
    off = np.empty(3)
    e = np.empty(4)
    yr = np.empty(Y.shape[1])
    q = p.copy()
    for i in range(Y.shape[0]):
        state = STATE[i]
        if state == 0:
            continue
        y = Y[i]
        yf[0] = y[0]
        yf[1] = y[1]
        yf[2] = FREE[i, 0]
        for k in range(4):
            yf[3 + k] = y[2 + k]
            yf[10 + k] = y[6 + k]
        yf[7] = FREE[i, 1]
        yf[8] = FREE[i, 2]
        yf[9] = FREE[i, 3]
        if rigid:
            yf[6] = 0.0
            yf[13] = 0.0
        q[P_CONTACT_STATE] = state
        sample_params(p, MODES, i, q)
        free_accelerations(yf, q, state, rigid, DIR[i, 0], DIR[i, 1], qdd, info)
        for k in range(3):
            MOM[i, k] = info[I_MOMENT + k]
        for k in range(Y.shape[1]):
            yr[k] = y[k]
        contact_offset(yr, p, off)
        free_energies(yf, p, e)
        normal = info[I_NORMAL]
        mu = info[I_MU]
        out[i, 0] = yf[2]
        out[i, 1] = yf[7]
        out[i, 2] = yf[8]
        out[i, 3] = yf[9]
        for k in range(4):
            out[i, 4 + k] = qdd[3 + k]
        out[i, 8] = -mu * normal * info[I_DIR]
        out[i, 9] = -mu * normal * info[I_DIR + 1]
        out[i, 10] = normal
        out[i, 11] = y[0] + off[0]
        out[i, 12] = y[1] + off[1]
        out[i, 13] = e[0]
        out[i, 14] = e[1]
        out[i, 15] = e[2]
        if state == 1:  # sliding: the gap and its rate are held at 0
            out[i, 16] = abs(e[3])
            out[i, 17] = abs(yf[9] - p[1] * math.cos(yf[4]) * yf[11])
        else:
            out[i, 16] = 0.0
            out[i, 17] = 0.0


@numba.njit(cache=True, nogil=True, error_model="numpy")
def contact_kinematics(YF, p, out):
    """``out[i] = (gap, v_Px, v_Py)`` [m, m/s, m/s] at each unreduced state ``YF[i]``: the height
    of the lowest rim point and the tangential velocity of the material point at P."""
    C = np.empty((3, 7))
    cdq = np.empty(3)
    e = np.empty(4)
    for i in range(YF.shape[0]):
        yf = YF[i]
        contact_jacobian(yf, p, C, cdq)
        free_energies(yf, p, e)
        out[i, 0] = e[3]
        for r in range(2):
            v = 0.0
            for k in range(7):
                v += C[r, k] * yf[7 + k]
            out[i, 1 + r] = v


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _free_w1_residual(yf, qdd_r, p, w1, yy, M, h):
    """The ``w1`` row of the unreduced equations with ``w1'' = w1' = 0`` at ``w1``, given the
    rigid accelerations ``qdd_r``: ``sum_j M[6, j] q''_j + h[6]`` (no contact force, moment or
    damping acts on ``w1`` there: the rim is undeformed and ``w1' = 0``)."""
    for k in range(14):
        yy[k] = yf[k]
    yy[6] = w1
    yy[13] = 0.0
    free_system(yy, p, M, h)
    r = h[6]
    for j in range(6):
        r += M[j, 6] * qdd_r[j]
    return r


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _free_quasi_static_solve(yf, q, state, sx, sy, w_start, qdd, info, yy, M, h):
    """``w1`` of the quasi-static balance at the rigid unreduced state ``yf`` in ``state``
    (sliding or flight; the slip direction ``(sx, sy)``): secant iterations as
    :func:`_quasi_static_solve`."""
    free_accelerations(yf, q, state, True, sx, sy, qdd, info)
    w0 = w_start
    f0 = _free_w1_residual(yf, qdd, q, w0, yy, M, h)
    w1 = w_start + 1e-6 * q[2]
    f1 = _free_w1_residual(yf, qdd, q, w1, yy, M, h)
    for _k in range(6):
        if f1 == f0:
            break
        w2 = w1 - f1 * (w1 - w0) / (f1 - f0)
        if abs(w2 - w1) <= max(1e-14 * abs(w2), 1e-20):
            return w2
        w0, f0 = w1, f1
        w1 = w2
        f1 = _free_w1_residual(yf, qdd, q, w1, yy, M, h)
    return w1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _free_sample(YF, i, state, p, MODES, yf, q):
    """``yf``: sample ``i`` of the unreduced rigid states ``YF`` with ``w1 = w1' = 0``; ``q``: its
    parameters in contact ``state`` (:func:`sample_params`)."""
    for c in range(14):
        yf[c] = YF[i, c]
    yf[6] = 0.0
    yf[13] = 0.0
    q[P_CONTACT_STATE] = state
    sample_params(p, MODES, i, q)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _free_flow_step(yf, qdd0, step, state, radius, ys):
    """``ys``: the unreduced rigid state ``yf`` moved by ``step`` [s] along its flow (accelerations
    ``qdd0``), ``w1`` frozen at 0, and kept on the contact while sliding (``z1 = R sin(theta)``, ``z1' =
    R cos(theta) theta'``): the shifted states of the central differences along a sliding or flight
    motion."""
    for k in range(7):
        ys[k] = yf[k] + step * yf[7 + k]
        ys[7 + k] = yf[7 + k] + step * qdd0[k]
    ys[6] = 0.0
    ys[13] = 0.0
    if state == 1:
        ys[2] = radius * math.sin(ys[4])
        ys[9] = radius * math.cos(ys[4]) * ys[11]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def quasi_static_free_w1(YF, STATE, DIR, p, MODES, w1_out, w1_dot_out):
    """Quasi-static ``w1`` and its rate along the rigid motion (as :func:`quasi_static_w1` and
    :func:`quasi_static_w1_rate`) at the sliding and flight samples (``STATE[i] != 0``) of a
    rigid run with contact states; ``YF[i]`` the unreduced rigid state, ``DIR[i]`` the slip
    direction and the speed ``d`` that turns it (``core.free.slip_direction``: along the rigid
    motion the direction turns at ``(s_perp . a_P) / d``); ``MODES`` the moment modes
    (:func:`sample_params`). Other rows untouched."""
    yf = np.empty(14)
    ys = np.empty(14)
    yy = np.empty(14)
    qdd = np.empty(7)
    qdd0 = np.empty(7)  # the rigid accelerations at the sample, for the two shifted states
    info = np.empty(N_INFO)
    M = np.empty((7, 7))
    h = np.empty(7)
    q = p.copy()
    w = 0.0
    for i in range(YF.shape[0]):
        state = STATE[i]
        if state == 0:
            continue
        _free_sample(YF, i, state, p, MODES, yf, q)
        sx = DIR[i, 0]
        sy = DIR[i, 1]
        w = _free_quasi_static_solve(yf, q, state, sx, sy, w, qdd, info, yy, M, h)
        w1_out[i] = w
        # the slip direction turns too (core.free.rhs_sliding): alpha' from the same solve
        d = DIR[i, 2]
        alpha_rate = (sx * info[I_AP + 1] - sy * info[I_AP]) / d if state == 1 and d > 0 else 0.0
        for k in range(7):
            qdd0[k] = qdd[k]
        rate = max(abs(yf[10]), abs(yf[11]), abs(yf[12]), 1.0)
        dt = 1e-5 / rate
        w_plus = 0.0
        w_minus = 0.0
        for sign in (1.0, -1.0):
            _free_flow_step(yf, qdd0, sign * dt, state, p[1], ys)
            da = sign * dt * alpha_rate
            ws = _free_quasi_static_solve(ys, q, state, sx * math.cos(da) - sy * math.sin(da),
                                          sy * math.cos(da) + sx * math.sin(da), w, qdd, info, yy, M, h)
            if sign > 0:
                w_plus = ws
            else:
                w_minus = ws
        w1_dot_out[i] = (w_plus - w_minus) / (2.0 * dt)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _modal_balance(fx, fy, fz, phi, theta, psi, phi_dot, theta_dot, shapes, out):
    """``out[j]``: the quasi-static coordinate of basis row ``j`` (``core.modal``'s rows, free-plate
    modes) under the contact force ``F = (fx, fy, fz)`` at the rim point P.

    A free mode is orthogonal to the rigid motions (zero mean, zero tilt integrals), so neither
    gravity nor the rigid motion's d'Alembert forces load it: its only load is ``F`` at P, whose
    generalised force is ``(F . a3) phi_j(P)``. With the mode's inertia and damping dropped (``q'' =
    q' = 0``) its equation ``(K_j - m_j omega_t^2) q_j = (F . a3) phi_j(P)`` keeps the stiffness the
    transverse rotation softens (``omega_t^2 = theta'^2 + phi'^2 sin^2 theta``, from the kinetic
    energy's ``mu = sum m_k q_k^2``); ``F`` is the rigid disk's (leading order in the deflection)."""
    st = math.sin(theta)
    load = fx * math.sin(phi) * st - fy * math.cos(phi) * st + fz * math.cos(theta)
    wt2 = theta_dot * theta_dot + (phi_dot * st) ** 2
    for j in range(shapes.shape[0]):
        out[j] = load * rim_coefficient(psi, shapes[j]) / (shapes[j, SHAPE_STIFFNESS] - shapes[j, SHAPE_MASS] * wt2)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _modal_load_response(y, p, shapes, f, lam, out):
    """:func:`_modal_balance` at the rolling rigid state ``y`` (``w1 = w1' = 0``); ``f`` receives
    its rates."""
    rhs(y, p, True, f)
    force_of(y, f, p, lam)
    _modal_balance(lam[0], lam[1], lam[2], y[2], y[3], y[4], y[6], y[7], shapes, out)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def quasi_static_modal(Y, p, MODES, shapes, Q, QD):
    """Quasi-static reduction of every mode of a free-plate basis at each stored rolling state of a
    rigid-disk run: ``Q[i, j]`` the coordinate of row ``j`` (:func:`_modal_balance`), ``QD[i, j]`` its
    time derivative along the rigid motion by the central difference along the flow of
    :func:`quasi_static_w1_rate` (``dt = 1e-5 / max(|phi'|, |theta'|, |psi'|, 1 rad/s)``: truncation
    ~1e-10 relative, independent of the output interval). The reduction errs by order ``(n |psi'| /
    omega_j)^2`` from the dropped inertia and ``2 zeta n |psi'| / omega_j`` from the dropped damping
    (the load travels round the body frame at ``-psi'``). ``MODES``: as for :func:`evaluate_outputs`.
    The sliding and flight samples: :func:`quasi_static_free_modal`."""
    q = p.copy()
    n_y = Y.shape[1]
    k = shapes.shape[0]
    yr = np.empty(n_y)
    ys = np.empty(n_y)
    f = np.empty(n_y)
    g = np.empty(n_y)
    lam = np.empty(3)
    plus = np.empty(k)
    minus = np.empty(k)
    here = np.empty(k)
    for i in range(Y.shape[0]):
        for c in range(n_y):
            yr[c] = Y[i, c]
        yr[5] = 0.0
        yr[9] = 0.0
        sample_params(p, MODES, i, q)
        _modal_load_response(yr, q, shapes, f, lam, here)
        rate = max(abs(yr[6]), abs(yr[7]), abs(yr[8]), 1.0)
        dt = 1e-5 / rate
        for c in range(n_y):
            ys[c] = yr[c] + dt * f[c]
        ys[5] = 0.0
        ys[9] = 0.0
        _modal_load_response(ys, q, shapes, g, lam, plus)
        for c in range(n_y):
            ys[c] = yr[c] - dt * f[c]
        ys[5] = 0.0
        ys[9] = 0.0
        _modal_load_response(ys, q, shapes, g, lam, minus)
        for j in range(k):
            Q[i, j] = here[j]
            QD[i, j] = 0.5 * (plus[j] - minus[j]) / dt


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _free_modal_load(yf, q, state, sx, sy, shapes, qdd, info, out):
    """:func:`_modal_balance` at the unreduced rigid state ``yf`` sliding (friction against ``(sx,
    sy)``) or in flight (no force: every coordinate 0)."""
    free_accelerations(yf, q, state, True, sx, sy, qdd, info)
    normal = info[I_NORMAL]
    mu = info[I_MU]
    _modal_balance(-mu * normal * info[I_DIR], -mu * normal * info[I_DIR + 1], normal, yf[3], yf[4], yf[5],
                   yf[10], yf[11], shapes, out)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def quasi_static_free_modal(YF, STATE, DIR, p, MODES, shapes, Q, QD):
    """:func:`quasi_static_modal` at the sliding and flight samples (``STATE[i] != 0``) of a rigid run
    with contact states, the flow step and the slip direction's turning as in
    :func:`quasi_static_free_w1`; other rows untouched."""
    k = shapes.shape[0]
    ys = np.empty(14)
    yf = np.empty(14)
    qdd = np.empty(7)
    qdd0 = np.empty(7)
    info = np.empty(N_INFO)
    here = np.empty(k)
    plus = np.empty(k)
    minus = np.empty(k)
    q = p.copy()
    for i in range(YF.shape[0]):
        state = STATE[i]
        if state == 0:
            continue
        _free_sample(YF, i, state, p, MODES, yf, q)
        sx = DIR[i, 0]
        sy = DIR[i, 1]
        _free_modal_load(yf, q, state, sx, sy, shapes, qdd, info, here)
        d = DIR[i, 2]
        alpha_rate = (sx * info[I_AP + 1] - sy * info[I_AP]) / d if state == 1 and d > 0 else 0.0
        for c in range(7):
            qdd0[c] = qdd[c]
        rate = max(abs(yf[10]), abs(yf[11]), abs(yf[12]), 1.0)
        dt = 1e-5 / rate
        for sign in (1.0, -1.0):
            _free_flow_step(yf, qdd0, sign * dt, state, p[1], ys)
            da = sign * dt * alpha_rate
            _free_modal_load(ys, q, state, sx * math.cos(da) - sy * math.sin(da), sy * math.cos(da) + sx * math.sin(da),
                             shapes, qdd, info, plus if sign > 0 else minus)
        for j in range(k):
            Q[i, j] = here[j]
            QD[i, j] = (plus[j] - minus[j]) / (2.0 * dt)
