"""Where things are in the kernels' plain arrays: the run-time parameter slots after the
generated kernels' own (``p[N_PARAMS:]``) and the integrator state of each contact state
(docs/contact.md).

Contact states and their integrator states (the last entries are integrated alongside):

- ``ROLLING`` (11): ``[x1, y1, phi, theta, psi, w1, phi', theta', psi', w1', dissipated]``,
  the reduced model of docs/model.md sec. 6 (``z1``, ``x1'``, ``y1'``, ``z1'`` eliminated);
- ``SLIDING`` (14): ``[x1, y1, phi, theta, psi, w1, v6, v7, phi', theta', psi', w1',
  dissipated, friction_work]`` (``z1 = R sin(theta)`` eliminated: the gap stays 0; the slip
  velocity of the material point at P in place of ``x1', y1'``: ``core.free.sliding_to_free``),
  ``(v6, v7) = (v_Px, v_Py)`` (Cartesian, where slip starts and ends) or, with
  ``p[P_SLIP_POLAR] = 1`` (Coulomb law, ``|v_P| >= v_polar``), ``(rho, alpha)``, ``v_P = rho
  (cos alpha, sin alpha)`` (polar);
- ``FLIGHT`` (16): the unreduced ``yf`` (``FREE_STATE``, 14) then ``dissipated, friction_work``.
"""

from __future__ import annotations

import math

import numba

from eulerdisk.core._generated import N_PARAMS

P_DISS_MODEL = N_PARAMS  # 0 constant_moment, 1 rolling_resistance, 2 air
P_MU1 = N_PARAMS + 1  # rolling-resistance lengths [m] (3 entries)
P_AIR_MU = N_PARAMS + 4  # dynamic viscosity of air [Pa s]
P_AIR_NU = N_PARAMS + 5  # kinematic viscosity of air [m^2/s]
P_AIR_BL = N_PARAMS + 6  # 1: Bildsten's boundary-layer correction
N_RUNTIME = N_PARAMS + 7
# the contact (docs/contact.md); the state and the slip direction are set per segment by the driver
P_CONTACT_STATE = N_RUNTIME  # ROLLING, SLIDING or FLIGHT
P_MU_STATIC = N_RUNTIME + 1
P_MU_KINETIC = N_RUNTIME + 2
P_SLIP_DIR = N_RUNTIME + 3  # 2 entries: the onset direction s0 of a Cartesian sliding segment
P_FRICTION_LAW = N_RUNTIME + 5  # 0 Coulomb (set-valued), 1 smooth: mu N tanh(|v_P|/v_smooth)
P_V_SMOOTH = N_RUNTIME + 6  # [m/s]
P_V_STICK = N_RUNTIME + 7  # [m/s] sliding -> rolling is tried when |v_P| falls to this
P_GAP_ARM = N_RUNTIME + 8  # [m] the impact event fires at gap = -P_GAP_ARM
P_RIGID = N_RUNTIME + 9  # 1: w1 frozen (model.rigid, quasi-static reduction)
P_V_BLEND = N_RUNTIME + 10  # [m/s] the Cartesian slip direction is (v_P + v_blend s0)/|...|
P_SLIP_POLAR = N_RUNTIME + 11  # 1: the sliding state carries (rho, alpha) (set per segment)
P_V_POLAR = N_RUNTIME + 12  # [m/s] a Cartesian sliding segment turns polar at |v_P| = v_polar
# the set-valued dry-friction moments (dissipation.sgn = "exact"; core.stick, docs/dissipation.md)
P_SGN_EXACT = N_RUNTIME + 13  # 1: the exact law (the kernels' own d1..d3, p[7:10], are then 0)
P_D_EXACT = N_RUNTIME + 14  # [N m] d1, d2, d3 of the exact law (3 entries)
P_MOMENT_MODE = N_RUNTIME + 17  # per component (3 entries; set per segment): core.stick.MODE_*
P_W_STICK = N_RUNTIME + 20  # [rad/s] a slipping component sticks when s omega_i falls to -w_stick
N_P = N_RUNTIME + 21

ROLLING = 0
SLIDING = 1
FLIGHT = 2
STATE_NAMES = ("rolling", "sliding", "flight")
N_ROLLING = 11
N_SLIDING = 14
N_FLIGHT = 16
FRICTION_COULOMB = 0
FRICTION_SMOOTH = 1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def air_coefficient_of(theta, phi_dot, R, viscosity, kinematic_viscosity, boundary_layer):
    """Viscous coefficient [N m s] of the air-layer moment ``-c (omega . e2) e2`` (model ``air``).

    ``c = 2 pi mu R^2 / sin^3(theta)`` makes the dissipated power ``c (omega . e2)^2 =
    2 pi mu R^2 psi'^2 / sin(theta)``, Moffatt's (2000) ``2 pi mu a^2 Omega^2 / alpha`` at small
    angles; with the boundary-layer option (``boundary_layer > 0.5``) it is multiplied by
    ``sqrt(1 + (h/delta)^2)``, ``h = R sin(theta)`` the gap, ``delta = sqrt(nu / |phi'|)`` the
    viscous layer (Bildsten 2002: the dissipation rises by ``h/delta`` when the layer is thinner
    than the gap). Shared by the rigid kernel's parameter vector (:func:`air_coefficient_at`) and
    the floating-frame kernel's (``core.modal``).
    """
    sth = abs(math.sin(theta))
    c = 2.0 * math.pi * viscosity * R * R / (sth * sth * sth)
    if boundary_layer > 0.5:
        om = abs(phi_dot)
        if om > 0.0:
            ratio = R * sth / math.sqrt(kinematic_viscosity / om)
            c *= math.sqrt(1.0 + ratio * ratio)
    return c


@numba.njit(cache=True, nogil=True, error_model="numpy")
def air_coefficient_at(theta, phi_dot, p):
    """:func:`air_coefficient_of` with the rigid kernel's parameter vector ``p``."""
    return air_coefficient_of(theta, phi_dot, p[1], p[P_AIR_MU], p[P_AIR_NU], p[P_AIR_BL])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def error_scale(y, y_new, p, rtol, atol, slip_floor, scale):
    """The integrators' error weights ``atol + rtol max(|y_k|, |y_new_k|)``, except in the
    sliding state: with ``slip_floor`` (Radau) the slip velocity (entries 6, 7, Cartesian; the
    speed ``rho``, 6, polar) is weighted as the centre's velocity would be, and the polar
    direction ``alpha`` (entry 7) is weighted ``atol / rho + rtol``, so that ``rho d alpha`` is
    the error ``atol + rtol rho`` the Cartesian components would be allowed by their own size
    (the angle's own size, where the slip happens to point, is no scale; the floor is not
    given to it: the direction of a fast slip sets the centre's velocity, and a frictionless
    run's horizontal momentum then drifted by 2.6e-10 R per second).

    ``v_P = (x1', y1') + R (...)`` (``core.free.sliding_to_free``) is the small difference of
    the centre's velocity and the rim's. Weighted by its own size it is asked for an absolute
    accuracy ``atol`` (in m/s) wherever it is small, i.e. all through a creeping slip
    (``|v_P|`` ~ 1e-4 m/s), where the rates are asked ``rtol`` times their size: the toy with
    mu = 0.5 to 40 s took 2.57 M rhs evaluations with that weight, 0.41 M with the floor.
    With the floor ``rtol R (|phi'| + |theta'| + |psi'|)``, the size of the rim-velocity terms
    ``v_P`` is the difference of, the slip velocity is kept as accurate as the rates (and
    ``x1'``, ``y1'``). Only for Radau: its L-stable steps keep ``v_P`` on the slow manifold of
    the stiff friction direction, and its theta stays within 1e-9 rad of an rtol-1e-12 run over
    the toy's first creeping slip (mu = 0.3, 24.1-25.4 s); DOP853's errors with the floor
    reached theta (1.2e-7 rad), so it keeps the plain weight (docs/contact.md). ``y_new`` may
    be ``y``."""
    n = y.shape[0]
    for k in range(n):
        scale[k] = atol + max(abs(y[k]), abs(y_new[k])) * rtol
    if n == N_SLIDING and int(p[P_CONTACT_STATE]) == SLIDING:
        polar = p[P_SLIP_POLAR] > 0.5
        if slip_floor:
            floor = atol + p[1] * (abs(y[8]) + abs(y[9]) + abs(y[10])) * rtol
            for k in range(6, 7 if polar else 8):
                if scale[k] < floor:
                    scale[k] = floor
        if polar:  # alpha as accurate as the Cartesian components' own weights make the direction
            scale[7] = atol / max(abs(y[6]), abs(y_new[6])) + rtol
