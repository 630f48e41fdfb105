"""The set-valued dry-friction moments (``dissipation.sgn = "exact"``; docs/dissipation.md).

The dissipative moment ``M = -sum_i b_i sgn(omega . e_i) e_i`` (docs/model.md sec. 5, with the
rolling resistance ``b_i = d_i + mu_i N``; ``mu_i = 0`` unless ``dissipation.model =
"rolling_resistance"``) is dry friction: at ``omega . e_i = 0`` its component is any moment
``m_i`` in ``[-b_i, b_i]``. Each component is, over a segment of the run, in one mode:

- slipping with the sign ``s_i`` (``MODE = +1`` or ``-1``): ``m_i = -b_i s_i``, smooth while
  ``s_i omega_i > 0``;
- sticking (``MODE_STICK``): ``omega_i = 0`` is a constraint, ``d/dt omega_i = B_i . u' + r_i = 0``,
  and ``m_i`` is its multiplier, held while ``|m_i| <= b_i``;
- ``MODE_SIGN`` (0): ``m_i = -b_i sign(omega_i)`` pointwise (the parameter vector's default, for
  evaluations off a run; a run sets every component with a bound to one of the two above).

``omega_i = omega . e_i`` is linear in the rolling state's rates ``u = (phi', theta', psi', w1')``:
``omega_1 = theta'``, ``omega_2 = -psi' sin(theta)``, ``omega_3 = phi' + psi' cos(theta)``
(docs/model.md sec. 5), ``B[k, i] = d omega_i / d u_k`` and ``r_i = dB_i/dt . u``
(:func:`moment_axes`). The moment enters the reduced equations as ``sum_i m_i B_i`` (its generalised
forces ``Q_k = M . d omega / d q_k'``), so that with the sticking set ``S``

    [ A     -B_S ] [u' ]   [ b    ]
    [ B_S^T   0  ] [m_S] = [ -r_S ]

where ``A u' = b`` are the reduced equations with the slipping moments (with rolling resistance
``N = l0 + L . u'`` makes them affine in ``u'``, as for the regularised law). The transitions are
events of the integrator (``core.integrate._events``): a slipping component whose ``s_i omega_i``
falls to ``-w_stick`` (``P_W_STICK``, 1e-9 ``sqrt(g/R)``: its rate has passed through zero) is
tried for sticking (:func:`settle`), a sticking one whose ``|m_i|`` reaches ``b_i`` slips in the
direction its multiplier drives it, ``s_i = -sign(m_i)``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from eulerdisk.core._generated import contact_force, energies, reduced_system, reduced_unit_moments
from eulerdisk.core.layout import (
    P_D_EXACT,
    P_DISS_MODEL,
    P_MOMENT_MODE,
    P_MU1,
    P_W_STICK,
    air_coefficient_at,
)
from eulerdisk.core.linalg import _solve_spd, lu_factor, lu_solve

MODE_SIGN = 0
MODE_STICK = 2
#: the largest system: 4 rates and 3 sticking components
N_MAX = 7


@numba.njit(cache=True, nogil=True, error_model="numpy")
def moment_axes(y, B, r):
    """``B[k, i] = d omega_i / d u_k`` (``u = (phi', theta', psi', w1')``, ``omega_i = omega . e_i``)
    and ``r[i] = dB_i/dt . u``, so that ``d omega_i / dt = B_i . u' + r_i``, at the rolling state ``y``."""
    sth = math.sin(y[3])
    cth = math.cos(y[3])
    for k in range(4):
        for i in range(3):
            B[k, i] = 0.0
    B[1, 0] = 1.0  # omega_1 = theta'
    B[2, 1] = -sth  # omega_2 = -psi' sin(theta)
    B[0, 2] = 1.0  # omega_3 = phi' + psi' cos(theta)
    B[2, 2] = cth
    r[0] = 0.0
    r[1] = -cth * y[7] * y[8]
    r[2] = -sth * y[7] * y[8]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def omega_components(y, out):
    """``omega . e_i`` [rad/s], i = 1, 2, 3, at the rolling state ``y``."""
    out[0] = y[7]
    out[1] = -y[8] * math.sin(y[3])
    out[2] = y[6] + y[8] * math.cos(y[3])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def free_moment_axes(yf, B, r):
    """:func:`moment_axes` over the seven unreduced coordinates ``(x1, y1, z1, phi, theta, psi, w1)``
    at the unreduced state ``yf`` (14): ``B`` (7, 3), the same rows 3-6 (the centre's rates do
    not enter ``omega``), and the same ``r``."""
    sth = math.sin(yf[4])
    cth = math.cos(yf[4])
    for k in range(7):
        for i in range(3):
            B[k, i] = 0.0
    B[4, 0] = 1.0
    B[5, 1] = -sth
    B[3, 2] = 1.0
    B[5, 2] = cth
    r[0] = 0.0
    r[1] = -cth * yf[11] * yf[12]
    r[2] = -sth * yf[11] * yf[12]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def free_omega_components(yf, out):
    """``omega . e_i`` [rad/s] at the unreduced state ``yf``."""
    out[0] = yf[11]
    out[1] = -yf[12] * math.sin(yf[4])
    out[2] = yf[10] + yf[12] * math.cos(yf[4])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def sliding_omega_components(ys, out):
    """``omega . e_i`` [rad/s] at the sliding state ``ys`` (``layout.N_SLIDING``: theta ``ys[3]``,
    the rates ``phi', theta', psi'`` in ``ys[8:11]``)."""
    out[0] = ys[9]
    out[1] = -ys[10] * math.sin(ys[3])
    out[2] = ys[8] + ys[10] * math.cos(ys[3])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def bounds_constants(p, d, mu):
    """The bound ``b_i = d_i + mu_i N`` of each component: ``d`` [N m] and ``mu`` [m]."""
    rolling = int(p[P_DISS_MODEL]) == 1
    for i in range(3):
        d[i] = p[P_D_EXACT + i]
        mu[i] = p[P_MU1 + i] if rolling else 0.0


#: rows of the work array of :func:`exact_accelerations_into` (``(N_WORK_ROWS, N_MAX)``)
W_MR = 0  # rows 0-3: the reduced mass matrix
W_FR = 4
W_B = 5  # rows 5-8: B
W_R = 9
W_OM = 10
W_D = 11  # d (columns 0-2) and mu (3-5)
W_LAM = 12
W_E = 13
W_L = 14
W_SGN = 15
W_G = 16
W_RHS = 17
W_A = 18  # rows 18-24: the system's matrix
W_UNIT = 25  # rows 25-28: the unit moments (the air layer's column)
N_WORK_ROWS = 29


@numba.njit(cache=True, nogil=True, error_model="numpy")
def normal_force_affine(y, p, n, e, lam, L):
    """The normal force as an affine function of the accelerations, ``N = l0 + L . u'``, at the
    rolling state ``y`` (``contact_force`` at ``u' = 0`` and at the ``n`` unit vectors; ``e`` (4, zero
    on entry and on return) and ``lam`` (3): work arrays). Fills ``L[:n]``, returns ``l0``."""
    contact_force(y, e, p, lam)
    l0 = lam[2]
    for j in range(n):
        e[j] = 1.0
        contact_force(y, e, p, lam)
        L[j] = lam[2] - l0
        e[j] = 0.0
    return l0


@numba.njit(cache=True, nogil=True, error_model="numpy")
def exact_accelerations(y, p, rigid, ud, moment, info):
    """:func:`exact_accelerations_into` with its own work arrays."""
    return exact_accelerations_into(y, p, rigid, ud, moment, info, np.empty((N_WORK_ROWS, N_MAX)),
                                    np.empty(N_MAX, dtype=np.int64))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def exact_accelerations_into(y, p, rigid, ud, moment, info, work, piv):
    """Independent accelerations ``ud`` (4) of the rolling state ``y`` with the set-valued moments in
    the modes ``p[P_MOMENT_MODE:+3]``; ``moment`` (3): ``m_i`` [N m]; ``info`` (2): the normal force
    ``N`` [N] (with the rolling resistance, whose bounds need it; 0 without) and the power of the
    moments and the air layer [W] (<= 0). ``work``: a
    ``(N_WORK_ROWS, N_MAX)`` array, ``piv``: ``N_MAX`` integers. Returns False if the system is
    singular (a sticking set the equations cannot hold)."""
    n = 3 if rigid else 4
    Mr = work[W_MR:W_MR + 4, :4]
    fr = work[W_FR, :4]
    reduced_system(y, p, Mr, fr)  # the kernels' own d1..d3 are 0 under the exact law
    model = int(p[P_DISS_MODEL])
    power = 0.0
    if model == 2:  # the air layer: viscous, added as for the regularised law
        G = work[W_UNIT:W_UNIT + 4, :4]
        reduced_unit_moments(y, p, G)
        c = air_coefficient_at(y[3], y[6], p)
        for k in range(4):
            fr[k] += c * G[k, 3]
            power += c * G[k, 3] * y[6 + k]
    B = work[W_B:W_B + 4, :3]
    r = work[W_R, :3]
    moment_axes(y, B, r)
    om = work[W_OM, :3]
    omega_components(y, om)
    d = work[W_D, :3]
    mu = work[W_D, 3:6]
    bounds_constants(p, d, mu)
    rolling = model == 1 and (mu[0] > 0.0 or mu[1] > 0.0 or mu[2] > 0.0)
    # the normal force, affine in the accelerations: N = l0 + L . u'
    e = work[W_E, :4]
    L = work[W_L, :4]
    for k in range(4):
        e[k] = 0.0
        L[k] = 0.0
    l0 = 0.0
    if rolling:
        l0 = normal_force_affine(y, p, n, e, work[W_LAM, :3], L)
    # the slipping components' moments -(d_i + mu_i N) s_i B_i: constant part into b, N part into g
    sgn = work[W_SGN, :3]
    n_stick = 0
    for i in range(3):
        mode = int(p[P_MOMENT_MODE + i])
        sgn[i] = 0.0
        if mode == MODE_STICK:
            n_stick += 1
        elif mode == MODE_SIGN:
            sgn[i] = 1.0 if om[i] > 0.0 else (-1.0 if om[i] < 0.0 else 0.0)
        else:
            sgn[i] = float(mode)
    g = work[W_G, :4]
    for k in range(4):
        g[k] = 0.0
    for i in range(3):
        for k in range(4):
            fr[k] -= d[i] * sgn[i] * B[k, i]
            g[k] -= mu[i] * sgn[i] * B[k, i]
    size = n + n_stick
    b = work[W_RHS]
    if n_stick == 0 and not rolling:
        # every component slipping, no rolling resistance: the reduced equations alone, symmetric
        # positive definite (Cholesky, as the regularised law's solve)
        _solve_spd(Mr, fr, n, b)
        for k in range(4):
            ud[k] = b[k] if k < n else 0.0
        for i in range(3):
            moment[i] = -d[i] * sgn[i]
            power += moment[i] * om[i]
        info[0] = 0.0
        info[1] = power
        return True
    A = work[W_A:W_A + N_MAX]
    for k in range(size):
        for j in range(size):
            A[k, j] = 0.0
    for k in range(n):
        for j in range(n):
            mkj = Mr[k, j] if j >= k else Mr[j, k]  # the upper triangle holds the symmetric matrix
            A[k, j] = mkj - g[k] * L[j]
        b[k] = fr[k] + g[k] * l0
    a = 0
    for i in range(3):
        if int(p[P_MOMENT_MODE + i]) == MODE_STICK:
            for k in range(n):
                A[k, n + a] = -B[k, i]
                A[n + a, k] = B[k, i]
            b[n + a] = -r[i]
            a += 1
    ok = lu_factor(A, piv, size)
    lu_solve(A, piv, b, size)
    for k in range(4):
        ud[k] = b[k] if k < n else 0.0
    normal = l0  # only the rolling resistance needs it
    for j in range(n):
        normal += L[j] * ud[j]
    a = 0
    for i in range(3):
        if int(p[P_MOMENT_MODE + i]) == MODE_STICK:
            moment[i] = b[n + a]
            a += 1
        else:
            moment[i] = -(d[i] + mu[i] * normal) * sgn[i]
        power += moment[i] * om[i]
    info[0] = normal
    info[1] = power
    return ok


@numba.njit(cache=True, nogil=True, error_model="numpy")
def moment_event_values(p, om, moment, normal, g):
    """The moments' event functions ``g[0:3]`` given the rates ``om`` (``omega . e_i``), the moments
    ``moment`` and the normal force ``normal`` (the bounds' ``mu_i N``), each crossing zero from
    above: slipping with ``s_i``, ``s_i omega_i + w_stick``; sticking, ``b_i - |m_i|``; a component
    without a bound, 1. Shared by the rolling and the sliding states."""
    d = np.empty(3)
    mu = np.empty(3)
    bounds_constants(p, d, mu)
    for i in range(3):
        mode = int(p[P_MOMENT_MODE + i])
        if d[i] <= 0.0 and mu[i] <= 0.0:
            g[i] = 1.0
        elif mode == MODE_STICK:
            g[i] = d[i] + mu[i] * normal - abs(moment[i])
        elif mode == MODE_SIGN:
            g[i] = 1.0
        else:
            g[i] = mode * om[i] + p[P_W_STICK]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def stick_events(y, p, rigid, g):
    """The moments' event functions ``g[0:3]`` at the rolling state ``y``
    (:func:`moment_event_values`)."""
    om = np.empty(3)
    omega_components(y, om)
    need_solve = False
    for i in range(3):
        if int(p[P_MOMENT_MODE + i]) == MODE_STICK:
            need_solve = True
    moment = np.zeros(3)
    info = np.zeros(2)
    if need_solve:
        ud = np.empty(4)
        exact_accelerations(y, p, rigid, ud, moment, info)
    moment_event_values(p, om, moment, info[0], g)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def rolling_energy(y, p):
    """Kinetic + gravitational + elastic energy [J] of the rolling state ``y``."""
    e = np.empty(3)
    energies(y, p, e)
    return e[0] + e[1] + e[2]


def _project(y: np.ndarray, p: np.ndarray, rigid: bool, i: int) -> None:
    """Set ``omega_i = 0`` in the rolling state ``y`` by an impulsive moment about ``e_i``: the rates
    change by ``du = -omega_i Mr^-1 B_i / (B_i . Mr^-1 B_i)`` (``Mr`` the reduced mass matrix), the
    change the dry friction itself would make, so that the kinetic energy changes only at second
    order, by ``-omega_i^2 / (2 B_i . Mr^-1 B_i)`` (of order ``I w_stick^2``). Setting the rate
    alone would change it at first order through the mass matrix's cross terms."""
    n = 3 if rigid else 4
    Mr = np.empty((4, 4))
    fr = np.empty(4)
    reduced_system(y, p, Mr, fr)
    Mr = np.triu(Mr) + np.triu(Mr, 1).T
    B = np.empty((4, 3))
    r = np.empty(3)
    moment_axes(y, B, r)
    om = np.empty(3)
    omega_components(y, om)
    x = np.linalg.solve(Mr[:n, :n], B[:n, i])
    y[6:6 + n] -= om[i] * x / (B[:n, i] @ x)


def active(p: np.ndarray) -> np.ndarray:
    """Which components have a bound (``d_i > 0`` or a rolling-resistance ``mu_i > 0``)."""
    d = np.empty(3)
    mu = np.empty(3)
    bounds_constants(p, d, mu)
    return (d > 0) | (mu > 0)


class MomentOps:
    """What :func:`settle` needs of a contact state's integrator state ``y``: ``solve(y, p)`` ->
    ``(ok, moments (3), normal force)`` of the set-valued solve in the modes of ``p``;
    ``project(y, p, i)``: ``omega_i = 0`` by an impulsive moment about ``e_i``, in place;
    ``energy(y, p)`` [J]; ``omega(y)``: the three ``omega . e_i``. :data:`ROLLING_OPS` for the
    rolling state; the sliding state's are ``core.contact.sliding_moment_ops``."""

    __slots__ = ("solve", "project", "energy", "omega")

    def __init__(self, solve, project, energy, omega):
        self.solve = solve
        self.project = project
        self.energy = energy
        self.omega = omega


def _rolling_solve(y, p, rigid):
    ud = np.empty(4)
    moment = np.empty(3)
    info = np.empty(2)
    ok = exact_accelerations(y, p, rigid, ud, moment, info)
    return ok, moment, float(info[0])


def _rolling_omega(y):
    om = np.empty(3)
    omega_components(y, om)
    return om


ROLLING_OPS = MomentOps(_rolling_solve, lambda y, p, rigid, i: _project(y, p, rigid, i),
                        lambda y, p: rolling_energy(y, p), _rolling_omega)


def settle(y: np.ndarray, p: np.ndarray, rigid: bool, trial: list[int], release: list[int] = (),
           ops: MomentOps = ROLLING_OPS) -> float:
    """Choose the modes ``p[P_MOMENT_MODE:+3]`` at the integrator state ``y`` (the rolling state, or
    the state ``ops`` is for), in place: the components in ``trial`` (whose rate is, or has just
    passed, zero) are set to ``omega_i = 0`` and tried for sticking; those in ``release`` (a
    sticking multiplier that reached its bound) slip in the direction their multiplier drives
    them. Then, while a sticking multiplier lies outside its bound, the one furthest outside is
    released, ``s_i = -sign(m_i)``. Returns the energy [J] the projection ``omega_i = 0`` removed
    (of order ``I w_stick^2``), to be counted as dissipated.
    """
    e0 = ops.energy(y, p)
    act = active(p)
    for i in release:
        moment = ops.solve(y, p, rigid)[1]
        p[P_MOMENT_MODE + i] = -1.0 if moment[i] > 0 else 1.0
    for i in trial:
        if act[i]:
            ops.project(y, p, rigid, i)
            p[P_MOMENT_MODE + i] = MODE_STICK
    d = np.empty(3)
    mu = np.empty(3)
    bounds_constants(p, d, mu)
    for _ in range(4):
        ok, moment, normal = ops.solve(y, p, rigid)
        # a multiplier on its bound is released too: sticking there, the event b_i - |m_i| would
        # start at 0 and could not fire (it fires on a crossing from above)
        worst, excess = -1, -math.inf
        for i in range(3):
            if int(p[P_MOMENT_MODE + i]) == MODE_STICK:
                bound = d[i] + mu[i] * normal
                over = abs(moment[i]) - bound if ok else math.inf
                if over >= 0.0 and over > excess:
                    worst, excess = i, over
        if worst < 0:
            break
        p[P_MOMENT_MODE + worst] = -1.0 if moment[worst] > 0 else 1.0
    return e0 - ops.energy(y, p)


def initial_modes(y: np.ndarray, p: np.ndarray, rigid: bool, ops: MomentOps = ROLLING_OPS) -> float:
    """The modes at the start of a run or of a contact segment: a component with a bound slips with
    the sign of its rate, or, if the rate is within ``w_stick`` of zero, is tried for sticking
    (:func:`settle`)."""
    om = ops.omega(y)
    act = active(p)
    trial = []
    for i in range(3):
        p[P_MOMENT_MODE + i] = MODE_SIGN
        if act[i]:
            if abs(om[i]) <= p[P_W_STICK]:
                trial.append(i)
            else:
                p[P_MOMENT_MODE + i] = 1.0 if om[i] > 0 else -1.0
    return settle(y, p, rigid, trial, ops=ops)


def flight_modes(p: np.ndarray) -> None:
    """The modes in flight: no moment acts (it acts through the contact), every component is left
    in ``MODE_SIGN``; the landing's contact state sets them again (:func:`initial_modes`)."""
    p[P_MOMENT_MODE:P_MOMENT_MODE + 3] = MODE_SIGN
