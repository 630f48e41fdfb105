"""Compiled Radau IIA (order 5) integrator loop: the stiff route for the full model.

This is scipy's ``Radau`` (Hairer & Wanner's RADAU5 as scipy implements it: simplified
Newton iterations on the transformed collocation system, one real and one complex LU,
the embedded error estimate filtered through the real LU, the predictive step-size
controller, and the cubic collocation polynomial as dense output) ported line by line to
numba, so that it runs compiled on the same right-hand side as the DOP853 loop instead
of being stepped from Python.  The coefficients below are scipy's
(``scipy/integrate/_ivp/radau.py``); the test suite checks them against scipy's module
and checks this loop against ``scipy.integrate.Radau`` on the same problem.

The Jacobian is taken by forward differences of the compiled right-hand side, and, as in
scipy, reused across steps until the Newton iteration converges slowly.  Events and the
output grid are handled exactly as in :func:`eulerdisk.core.integrate.integrate_chunk`
(shared :func:`~eulerdisk.core.integrate.locate_events`).

The state that must survive between chunks (Jacobian, LU factors, the last step's
collocation polynomial, the controller's memory) lives in the tuple of plain arrays that
:func:`new_work` allocates; the driver passes it to every chunk.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from eulerdisk.core import modal as KM
from eulerdisk.core import modal_contact as KC
from eulerdisk.core.integrate import (
    COMPLETED,
    DENSE_RADAU,
    FAILED,
    N_EVENTS,
    RUNNING,
    _events,
    _radau_dense_eval,
    _rms_norm,
    emit_samples,
    finish_at_event,
    locate_events,
    lu_factor,
    lu_solve,
    rhs,
    take_step,
)
from eulerdisk.core.layout import N_SLIDING, P_CONTACT_STATE, SLIDING, error_scale

S6 = 6.0**0.5
#: collocation nodes
RADAU_C = np.array([(4.0 - S6) / 10.0, (4.0 + S6) / 10.0, 1.0])
#: embedded error estimate
RADAU_E = np.array([-13.0 - 7.0 * S6, -13.0 + 7.0 * S6, -1.0]) / 3.0
#: eigenvalues of the inverse of the Runge-Kutta matrix
MU_REAL = 3.0 + 3.0 ** (2.0 / 3.0) - 3.0 ** (1.0 / 3.0)
MU_COMPLEX = 3.0 + 0.5 * (3.0 ** (1.0 / 3.0) - 3.0 ** (2.0 / 3.0)) - 0.5j * (3.0 ** (5.0 / 6.0) + 3.0 ** (7.0 / 6.0))
#: the transformation that block-diagonalises the collocation system, and its inverse
RADAU_T = np.array([
    [0.09443876248897524, -0.14125529502095421, 0.03002919410514742],
    [0.25021312296533332, 0.20412935229379994, -0.38294211275726192],
    [1.0, 1.0, 0.0],
])
RADAU_TI = np.array([
    [4.17871859155190428, 0.32768282076106237, 0.52337644549944951],
    [-4.17871859155190428, -0.32768282076106237, 0.47662355450055044],
    [0.50287263494578682, -2.57192694985560522, 0.59603920482822492],
])
#: stage increments -> coefficients of the cubic dense-output polynomial
RADAU_P = np.array([
    [13.0 / 3.0 + 7.0 * S6 / 3.0, -23.0 / 3.0 - 22.0 * S6 / 3.0, 10.0 / 3.0 + 5.0 * S6],
    [13.0 / 3.0 - 7.0 * S6 / 3.0, -23.0 / 3.0 + 22.0 * S6 / 3.0, 10.0 / 3.0 - 5.0 * S6],
    [1.0 / 3.0, -8.0 / 3.0, 10.0 / 3.0],
])
NEWTON_MAXITER = 6
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
EPS = float(np.finfo(float).eps)

# indices in the float "memory" array of the work set
M_H_ABS_OLD = 0  # the previous step's proposed size (< 0: none)
M_ERR_OLD = 1  # the previous accepted step's error norm (< 0: none)
M_CURRENT_JAC = 2  # 1: J was evaluated at the current (t, y)
M_LU_VALID = 3  # 1: the LU factors belong to the current h and J
M_HAVE_SOL = 4  # 1: Q, Y_OLD, T_OLD, H_OLD describe the last step (predictor)
M_T_OLD = 5
M_H_OLD = 6
M_HAVE_J = 7  # 1: J has been evaluated at least once
M_PARTIAL = 8  # refreshes of the slip-velocity columns only since the last full J
N_MEMORY = 9
#: refreshes of J's slip-velocity columns (sliding) before a full J is evaluated again
PARTIAL_MAX = 8
#: the modal kernel's parameter sizes (a rigid run passes empty placeholders of the right types)
N_SHAPE_COLUMNS = len(KM.SHAPE_COLUMNS)


def new_work(n: int) -> tuple:
    """Arrays that carry the integrator's memory from one chunk to the next."""
    return (
        np.zeros((n, n)),  # J
        np.zeros((n, n)),  # LU (real)
        np.zeros(n, dtype=np.int64),  # its pivots
        np.zeros((n, n), dtype=np.complex128),  # LU (complex)
        np.zeros(n, dtype=np.int64),  # its pivots
        np.zeros((3, n)),  # Q: the last step's dense-output coefficients
        np.zeros(n),  # y at the start of the last step
        np.array([-1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),  # memory (M_*)
    )


#: the models the loop runs: the rigid-body kernel (``core.integrate.rhs`` and its events, the
#: parameters ``p, rigid``) and the floating-frame kernel of several modes (``core.modal.rhs``, its two
#: events, the parameters ``pm, shapes``); a run passes placeholders for the other model's parameters
#: (numba specialises on the types, so both models share one compiled, cached loop)
MODEL_RIGID = 0
MODEL_MODAL = 1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def model_rhs(model, p, rigid, pm, shapes, y, dy):
    """``dy = y'`` of ``model`` (:data:`MODEL_RIGID` or :data:`MODEL_MODAL`)."""
    if model == MODEL_MODAL:
        KM.rhs(y, pm, shapes, dy, np.empty(KM.N_INFO))
    else:
        rhs(y, p, rigid, dy)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def jacobian(y, f, p, rigid, J, counters):
    """``J = d rhs / d y`` at ``(y, f = rhs(y))`` by forward differences, step
    ``sqrt(eps) max(|y_j|, 1e-6)`` (the kernels are smooth; J only feeds Newton's iteration
    and the error filter, so its O(sqrt(eps)) error does not reach the solution)."""
    jacobian_columns(MODEL_RIGID, p, rigid, np.zeros(KM.N_PM), np.zeros((0, N_SHAPE_COLUMNS)), y, f, J, counters, 0,
                     y.shape[0])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def jacobian_columns(model, p, rigid, pm, shapes, y, f, J, counters, j0, j1):
    """Columns ``j0 .. j1 - 1`` of ``J`` by forward differences (:func:`jacobian`) of ``model``'s
    right-hand side (:func:`model_rhs`)."""
    n = y.shape[0]
    yp = y.copy()
    fp = np.empty(n)
    for j in range(j0, j1):
        dj = math.sqrt(EPS) * max(abs(y[j]), 1e-6)
        yp[j] = y[j] + dj
        dj = yp[j] - y[j]  # the step actually taken, exactly representable
        model_rhs(model, p, rigid, pm, shapes, yp, fp)
        counters[0] += 1
        for i in range(n):
            J[i, j] = (fp[i] - f[i]) / dj
        yp[j] = y[j]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _factor(J, hh, LUr, pivr, LUc, pivc, mu_real, mu_complex):
    n = J.shape[0]
    for i in range(n):
        for k in range(n):
            LUr[i, k] = -J[i, k]
            LUc[i, k] = -J[i, k]
        LUr[i, i] += mu_real / hh
        LUc[i, i] += mu_complex / hh
    ok_r = lu_factor(LUr, pivr, n)
    ok_c = lu_factor(LUc, pivc, n)
    return ok_r and ok_c


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _newton(model, p, rigid, pm, shapes, y, hh, Z0, scale, tol, LUr, pivr, LUc, pivc, counters, Z, T, TI, mu_real,
            mu_complex, W, F, dW, ytmp, fr, fc):
    """scipy's ``solve_collocation_system``: simplified Newton iterations on the transformed
    stage increments ``W = TI Z`` of ``model``'s right-hand side (:func:`model_rhs`).  Writes ``Z``;
    returns ``(converged, n_iter, rate)``.
    ``W, F, dW`` (3 x n), ``ytmp, fr`` (n) and ``fc`` (n, complex) are work arrays."""
    n = y.shape[0]
    for i in range(3):
        for k in range(n):
            Z[i, k] = Z0[i, k]
    for i in range(3):
        for k in range(n):
            W[i, k] = TI[i, 0] * Z0[0, k] + TI[i, 1] * Z0[1, k] + TI[i, 2] * Z0[2, k]
    m_real = mu_real / hh
    m_complex = mu_complex / hh
    dW_norm_old = -1.0
    rate = -1.0
    converged = False
    k_iter = 0
    for it in range(NEWTON_MAXITER):
        k_iter = it
        finite = True
        for i in range(3):
            for k in range(n):
                ytmp[k] = y[k] + Z[i, k]
            model_rhs(model, p, rigid, pm, shapes, ytmp, F[i])
            counters[0] += 1
            for k in range(n):
                if not math.isfinite(F[i, k]):
                    finite = False
        if not finite:
            break
        for k in range(n):
            fr[k] = TI[0, 0] * F[0, k] + TI[0, 1] * F[1, k] + TI[0, 2] * F[2, k] - m_real * W[0, k]
            re = TI[1, 0] * F[0, k] + TI[1, 1] * F[1, k] + TI[1, 2] * F[2, k]
            im = TI[2, 0] * F[0, k] + TI[2, 1] * F[1, k] + TI[2, 2] * F[2, k]
            fc[k] = (re + 1j * im) - m_complex * (W[1, k] + 1j * W[2, k])
        lu_solve(LUr, pivr, fr, n)
        lu_solve(LUc, pivc, fc, n)
        s = 0.0
        for k in range(n):
            dW[0, k] = fr[k]
            dW[1, k] = fc[k].real
            dW[2, k] = fc[k].imag
            for i in range(3):
                r = dW[i, k] / scale[k]
                s += r * r
        dW_norm = math.sqrt(s / (3 * n))
        if dW_norm_old >= 0.0:
            rate = dW_norm / dW_norm_old
        if rate >= 0.0 and (rate >= 1.0 or rate ** (NEWTON_MAXITER - it) / (1.0 - rate) * dW_norm > tol):
            break
        for i in range(3):
            for k in range(n):
                W[i, k] += dW[i, k]
        for i in range(3):
            for k in range(n):
                Z[i, k] = T[i, 0] * W[0, k] + T[i, 1] * W[1, k] + T[i, 2] * W[2, k]
        if dW_norm == 0.0 or (rate >= 0.0 and rate / (1.0 - rate) * dW_norm < tol):
            converged = True
            break
        dW_norm_old = dW_norm
    return converged, k_iter + 1, rate


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _predict_factor(h_abs, h_abs_old, error_norm, error_norm_old):
    """scipy's ``predict_factor`` (Gustafsson's predictive controller); ``< 0`` means none."""
    if error_norm_old < 0.0 or h_abs_old < 0.0 or error_norm == 0.0:
        multiplier = 1.0
    else:
        multiplier = h_abs / h_abs_old * (error_norm_old / error_norm) ** 0.25
    if error_norm == 0.0:
        return np.inf
    return min(1.0, multiplier) * error_norm**-0.25


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _model_events(model, p, rigid, pm, shapes, y, f, theta_min, mu_max, g):
    """The event functions of ``model`` (the modal kernel's two; the others stay 1, never crossing)."""
    if model == MODEL_MODAL:
        for e in range(g.shape[0]):
            g[e] = 1.0
        KC.event_functions(y, pm, shapes, KC.rolling_contact(), theta_min, g)
    else:
        _events(y, f, p, theta_min, mu_max, g)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _model_scale(model, p, y, y_new, rtol, atol, scale):
    """The error weights: the rigid kernel's ``core.layout.error_scale`` (with the sliding slip
    floor), ``atol + rtol max(|y_k|, |y_new_k|)`` for the modal kernel (its DOP853 loop's)."""
    if model == MODEL_MODAL:
        for c in range(y.shape[0]):
            scale[c] = atol + max(abs(y[c]), abs(y_new[c])) * rtol
    else:
        error_scale(y, y_new, p, rtol, atol, True, scale)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def radau_chunk(
    t, y, f, h, t_end, t_stop, max_steps, p, rigid, rtol, atol, h_max,
    theta_min, mu_max, out_dt, out_t, out_y, n_out, counters,
    J, LUr, pivr, LUc, pivc, Q, y_old, memory,
    C, E, T, TI, P, mu_real, mu_complex,
):
    """Advance ``(t, y, f)`` with Radau IIA from step size ``h`` until ``t_stop``, an event
    or ``max_steps`` accepted steps, with the same contract as
    :func:`eulerdisk.core.integrate.integrate_chunk` (samples on the grid ``k * out_dt``,
    ``counters`` = [rhs evaluations, accepted steps, rejected steps], the event state as the
    last sample).  ``J ... memory`` is the work set of :func:`new_work`.

    Returns ``(status, t, h, n_out)``: :func:`radau_loop` on the rigid-body kernel.
    """
    # sliding: the slip velocity's columns (6, 7) are refreshed alone when J ages
    j0 = 0
    j1 = 0
    if y.shape[0] == N_SLIDING and int(p[P_CONTACT_STATE]) == SLIDING:
        j0 = 6
        j1 = 8
    return radau_loop(MODEL_RIGID, p, rigid, np.zeros(KM.N_PM), np.zeros((0, N_SHAPE_COLUMNS)), j0, j1,
                      t, y, f, h, t_end, t_stop, max_steps, rtol, atol, h_max, theta_min, mu_max, out_dt, out_t,
                      out_y, n_out, counters, J, LUr, pivr, LUc, pivc, Q, y_old, memory, C, E, T, TI, P, mu_real,
                      mu_complex)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def radau_loop(
    model, p, rigid, pm, shapes, partial_j0, partial_j1,
    t, y, f, h, t_end, t_stop, max_steps, rtol, atol, h_max,
    theta_min, mu_max, out_dt, out_t, out_y, n_out, counters,
    J, LUr, pivr, LUc, pivc, Q, y_old, memory,
    C, E, T, TI, P, mu_real, mu_complex,
):
    """The Radau IIA loop of :func:`radau_chunk` for ``model`` (:data:`MODEL_RIGID`: the parameters
    ``p, rigid``; :data:`MODEL_MODAL`: ``pm, shapes``, ``core.modal``'s floating frame, its events
    theta_min and the normal force); ``partial_j0 < partial_j1``: the Jacobian's columns refreshed
    alone when it ages (the sliding slip velocity's), none if equal. One loop for both models
    (a model switch in the right-hand side, the events and the error weights) rather than a
    function argument: numba caches no function that takes another as an argument."""
    n = y.shape[0]
    newton_tol = max(10.0 * EPS / rtol, min(0.03, math.sqrt(rtol)))
    partial = partial_j1 > partial_j0
    Z0 = np.zeros((3, n))
    Z = np.zeros((3, n))
    y_new = np.empty(n)
    f_new = np.empty(n)
    err_v = np.empty(n)
    ZE = np.empty(n)
    ytmp = np.empty(n)
    scale = np.empty(n)
    g_old = np.empty(N_EVENTS)
    cp_rolling = KC.rolling_contact()  # the modal kernel's events: its bilateral rolling contact
    g_new = np.empty(N_EVENTS)
    # Newton's work arrays, allocated once per chunk
    nw_W = np.empty((3, n))
    nw_F = np.empty((3, n))
    nw_dW = np.empty((3, n))
    nw_y = np.empty(n)
    nw_fr = np.empty(n)
    nw_fc = np.empty(n, dtype=np.complex128)
    if memory[M_HAVE_J] == 0.0:
        jacobian_columns(model, p, rigid, pm, shapes, y, f, J, counters, 0, n)
        memory[M_HAVE_J] = 1.0
        memory[M_PARTIAL] = 0.0
        memory[M_CURRENT_JAC] = 1.0
        memory[M_LU_VALID] = 0.0

    _model_events(model, p, rigid, pm, shapes, y, f, theta_min, mu_max, g_old)
    steps = 0
    h_abs = h
    while steps < max_steps:
        if t >= t_stop:
            return RUNNING if t < t_end else COMPLETED, t, h_abs, n_out
        min_step = 10.0 * (np.nextafter(t, np.inf) - t)
        h_abs_old = memory[M_H_ABS_OLD]
        error_norm_old = memory[M_ERR_OLD]
        h_proposed = h_abs
        if h_abs > h_max:
            h_abs = h_max
            h_abs_old = -1.0
            error_norm_old = -1.0
        elif h_abs < min_step:
            h_abs = min_step
            h_abs_old = -1.0
            error_norm_old = -1.0
        current_jac = memory[M_CURRENT_JAC] != 0.0
        lu_valid = memory[M_LU_VALID] != 0.0
        lu_h = memory[M_H_OLD]  # the h the factors were built for, when valid
        rejected = False
        accepted = False
        n_iter = 0
        rate = -1.0
        error_norm = 0.0
        safety = 0.9
        hh = h_abs
        t_new = t
        while not accepted:
            if h_abs < min_step:
                memory[M_CURRENT_JAC] = 1.0 if current_jac else 0.0
                memory[M_LU_VALID] = 0.0
                return FAILED, t, h_abs, n_out
            t_new = t + h_abs
            if t_new >= t_stop:
                t_new = t_stop
            hh = t_new - t
            if lu_valid and hh != lu_h:
                lu_valid = False
            h_abs = hh
            # predictor: the last step's collocation polynomial, extrapolated
            if memory[M_HAVE_SOL] != 0.0:
                for i in range(3):
                    x = (t + hh * C[i] - memory[M_T_OLD]) / memory[M_H_OLD]
                    _radau_dense_eval(Q, y_old, x, ytmp)
                    for k in range(n):
                        Z0[i, k] = ytmp[k] - y[k]
            else:
                for i in range(3):
                    for k in range(n):
                        Z0[i, k] = 0.0
            _model_scale(model, p, y, y, rtol, atol, scale)
            converged = False
            while not converged:
                if not lu_valid:
                    if not _factor(J, hh, LUr, pivr, LUc, pivc, mu_real, mu_complex):
                        break
                    lu_valid = True
                    lu_h = hh
                converged, n_iter, rate = _newton(model, p, rigid, pm, shapes, y, hh, Z0, scale, newton_tol, LUr,
                                                  pivr, LUc, pivc, counters, Z, T, TI, mu_real, mu_complex,
                                                  nw_W, nw_F, nw_dW, nw_y, nw_fr, nw_fc)
                if not converged:
                    if current_jac:
                        break
                    jacobian_columns(model, p, rigid, pm, shapes, y, f, J, counters, 0, n)
                    memory[M_PARTIAL] = 0.0
                    current_jac = True
                    lu_valid = False
            if not converged:
                h_abs *= 0.5
                lu_valid = False
                counters[2] += 1
                continue
            for k in range(n):
                y_new[k] = y[k] + Z[2, k]
                ZE[k] = (Z[0, k] * E[0] + Z[1, k] * E[1] + Z[2, k] * E[2]) / hh
                err_v[k] = f[k] + ZE[k]
            lu_solve(LUr, pivr, err_v, n)
            finite = True
            for k in range(n):
                if not math.isfinite(y_new[k]):
                    finite = False
            _model_scale(model, p, y, y_new, rtol, atol, scale)
            error_norm = _rms_norm(err_v, scale) if finite else np.inf
            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
            if rejected and error_norm > 1.0 and finite:
                for k in range(n):
                    ytmp[k] = y[k] + err_v[k]
                model_rhs(model, p, rigid, pm, shapes, ytmp, err_v)
                counters[0] += 1
                for k in range(n):
                    err_v[k] += ZE[k]
                lu_solve(LUr, pivr, err_v, n)
                error_norm = _rms_norm(err_v, scale)
            if not error_norm <= 1.0:  # also catches NaN
                if math.isfinite(error_norm):
                    factor = _predict_factor(h_abs, h_abs_old, error_norm, error_norm_old)
                    h_abs *= max(MIN_FACTOR, safety * factor)
                else:
                    h_abs *= 0.1
                lu_valid = False
                rejected = True
                counters[2] += 1
            else:
                accepted = True
        steps += 1
        counters[1] += 1
        recompute_jac = n_iter > 2 and rate > 1e-3
        factor = _predict_factor(h_abs, h_abs_old, error_norm, error_norm_old)
        factor = min(MAX_FACTOR, safety * factor)
        if not recompute_jac and factor < 1.2:
            factor = 1.0
        else:
            lu_valid = False
        model_rhs(model, p, rigid, pm, shapes, y_new, f_new)
        counters[0] += 1
        if recompute_jac and partial and memory[M_PARTIAL] < PARTIAL_MAX:
            # the stiffness of sliding is the friction's direction, d(v_P')/d(v_P) ~ mu N /
            # (m_eff |v_P|): refresh those two columns only; a Newton failure on this J brings
            # a full one (current_jac stays False). Measured: 1.5 % fewer rhs evaluations over
            # the toy's spin with mu = 0.5 (9.66 M against 9.81 M with full refreshes)
            jacobian_columns(model, p, rigid, pm, shapes, y_new, f_new, J, counters, partial_j0, partial_j1)
            memory[M_PARTIAL] += 1.0
            current_jac = False
        elif recompute_jac:
            jacobian_columns(model, p, rigid, pm, shapes, y_new, f_new, J, counters, 0, n)
            memory[M_PARTIAL] = 0.0
            current_jac = True
        else:
            current_jac = False
        memory[M_H_ABS_OLD] = h_proposed
        memory[M_ERR_OLD] = error_norm
        h_next = h_abs * factor
        # this step's dense output: Q = (Z^T P)^T, from y at its start
        for j in range(3):
            for k in range(n):
                Q[j, k] = Z[0, k] * P[0, j] + Z[1, k] * P[1, j] + Z[2, k] * P[2, j]
        for k in range(n):
            y_old[k] = y[k]
        memory[M_HAVE_SOL] = 1.0
        memory[M_T_OLD] = t
        memory[M_H_OLD] = hh
        memory[M_CURRENT_JAC] = 1.0 if current_jac else 0.0
        memory[M_LU_VALID] = 1.0 if lu_valid else 0.0

        _model_events(model, p, rigid, pm, shapes, y_new, f_new, theta_min, mu_max, g_new)
        if model == MODEL_MODAL:
            t_event, status = KC.locate_events(DENSE_RADAU, Q, y_old, t, hh, g_old, g_new, pm, shapes, cp_rolling,
                                               theta_min, counters)
        else:
            t_event, status = locate_events(DENSE_RADAU, Q, y_old, t, hh, g_old, g_new, p, rigid, theta_min,
                                            mu_max, counters)
        t_lim = min(t_new, t_event)
        n_out = emit_samples(DENSE_RADAU, Q, y_old, t, hh, t_lim, out_dt, out_t, out_y, n_out)
        if status != RUNNING:
            if model == MODEL_MODAL:
                n_out = KC.finish_at_event(DENSE_RADAU, Q, y_old, t, hh, t_event, y, f, pm, shapes, cp_rolling,
                                           counters, out_t, out_y, n_out, ytmp)
            else:
                n_out = finish_at_event(DENSE_RADAU, Q, y_old, t, hh, t_event, y, f, p, rigid, counters, out_t,
                                        out_y, n_out, ytmp)
            # the state moved inside the step: the controller starts afresh
            memory[M_HAVE_SOL] = 0.0
            memory[M_CURRENT_JAC] = 0.0
            return status, t_event, h_next, n_out
        take_step(y, f, g_old, y_new, f_new, g_new)
        t = t_new
        h_abs = h_next
        if t >= t_end:
            return COMPLETED, t, h_abs, n_out
    return RUNNING, t, h_abs, n_out
