"""Several bending modes in a floating frame, rolling on a deformed rim (docs/modes.md).

The compiled kernel of ``model.basis = "free-plate"`` (and of the paraboloid written the same way,
the check against the symbolic route). The midsurface point at body polar coordinates ``(r, a)`` is
at ``r1 + r (cos(a) a1 + sin(a) a2) + w a3``, ``w = sum_j q_j phi_j(r, a)``; each shape ``phi_j``
enters through the numbers of one row of ``shapes`` (:data:`SHAPE_COLUMNS`): its rim function
``rim * cos(n a)`` (``member = 0``) or ``rim * sin(n a)`` (``member = 1``), its mean ``S_j = rho h int
phi_j dA``, modal mass ``m_j = rho h int phi_j^2 dA``, stiffness ``K_j`` and damping coefficient
``c_j``. The basis is taken mass-orthogonal (``rho h int phi_i phi_j dA = m_j delta_ij``) with zero
tilt integrals (``rho h int phi_j x dA = 0``): the free plate's modes (``plate.shape_integrals``) and
the paraboloid alone are. The kinetic and potential energies are then, exactly for that placement,

    T = m/2 |r1'|^2 + 1/2 [I_t (theta'^2 + phi'^2 sin^2 theta) + I3 (psi' + phi' cos theta)^2]
        + 1/2 sum_j m_j q_j'^2 + r1' . (s a3)',       I_t = I1 + mu,  mu = sum_j m_j q_j^2,  s = sum_j S_j q_j
    V = m g z1 + g s cos(theta) + 1/2 sum_j K_j q_j^2

(``mu`` is the shapes' own contribution to the transverse inertia, ``s a3`` the shift of the centre of
mass), so that the equations are assembled from a handful of sums over the basis: ``O(k^2)`` for
``k`` shapes (the reduced mass matrix), no symbolic expansion per shape.

The contact (first order in the deflection, docs/modes.md): with ``alpha_P = -pi/2 - psi`` the body
angle of the undeformed rim's lowest point, ``W = sum_j q_j rim_j c_j(alpha_P)`` the rim deflection
there and ``W_a`` its derivative along the rim, the deformed rim's lowest point is shifted by
``delta = -W_a cos(theta) / (R sin(theta))`` along the rim tangent ``e1``; its offset from the centre
and the rolling condition (the velocity of the material point there is zero) are

    rho = R e_P + W a3 - W_a cot(theta) e1,        r1' = rho x omega - W' a3,   W' = sum_j rim_j c_j q_j'

whose vertical component is exactly the derivative of the gap ``z1 - R sin(theta) + W cos(theta)``: the
holonomic constraint is kept to round-off by ``z1 = R sin(theta) - W cos(theta)``. The reduced
equations (Kane's: the unreduced Lagrange equations projected on the independent rates ``u = (phi',
theta', psi', q')``) carry the contact force as a multiplier that does no work, so the energy is
conserved when nothing dissipates, whatever the order of the contact's approximation.

Integrator state ``y = [x1, y1, phi, theta, psi, q_0..q_{k-1}, phi', theta', psi', q_0'.., dissipated]``
(for the paraboloid, ``k = 1``, the rolling state of ``core.integrate``).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from eulerdisk.core._sgn import sgn_treated
from eulerdisk.core.layout import air_coefficient_of
from eulerdisk.core.linalg import _solve_general, _solve_spd

#: the parameter vector ``pm``
PM_M, PM_R, PM_G, PM_I1, PM_I3, PM_D1, PM_D2, PM_D3, PM_EPS, PM_SGN = range(10)
#: the dissipation model (0 constant_moment, 1 rolling_resistance, 2 air: ``config.DISSIPATION_MODELS``),
#: the rolling-resistance lengths mu_1..3 [m], the air's viscosities [Pa s], [m^2/s] and its
#: boundary-layer flag
PM_DISS_MODEL, PM_MU1, PM_MU2, PM_MU3, PM_AIR_MU, PM_AIR_NU, PM_AIR_BL = range(10, 17)
N_PM = 17
#: the columns of ``shapes`` (one row per shape)
SHAPE_N, SHAPE_MEMBER, SHAPE_RIM, SHAPE_MEAN, SHAPE_MASS, SHAPE_STIFFNESS, SHAPE_DAMPING = range(7)
SHAPE_COLUMNS = ("n", "member", "rim", "mean", "mass", "stiffness", "damping")
#: entries of ``info``
I_FORCE = 0  # contact force F (3 entries) [N]: the table's force on the disk
I_POWER = 3  # dissipated power of the moments and the damping [W] (<= 0)
I_W = 4  # rim deflection at P [m]
I_WA = 5  # its slope along the rim, d W / d alpha [m/rad]
I_SHIFT = 6  # the contact point's shift along the rim, R delta [m]
I_SECOND = 7  # the neglected second-order gap term, W_a^2 cos^2 / (2 R sin theta) [m]
I_V1 = 8  # the centre's velocity r1' = rho x omega - W' a3 (3 entries) [m/s]
N_INFO = 17  # (entries 11-16: the contact states of core.modal_contact, I_VP..I_COMPLIANCE)

# run status
RUNNING, COMPLETED, THETA_MIN, CONTACT_LOST, FAILED = 0, 1, 2, 3, 5


def n_state(k: int) -> int:
    """Length of the integrator state for ``k`` shapes."""
    return 9 + 2 * k


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def rim_sums(psi, q, qd, shapes):
    """``(W, W_a, W_aa, W', W_a')``: the rim deflection at ``alpha_P = -pi/2 - psi``, its first and
    second derivatives along the rim, and the material rates of the first two."""
    alpha = -0.5 * math.pi - psi
    W = 0.0
    Wa = 0.0
    Waa = 0.0
    Wd = 0.0
    Wad = 0.0
    for j in range(shapes.shape[0]):
        r = shapes[j, SHAPE_RIM]
        if r == 0.0:
            continue
        n = shapes[j, SHAPE_N]
        cn = math.cos(n * alpha)
        sn = math.sin(n * alpha)
        if shapes[j, SHAPE_MEMBER] < 0.5:
            c, c1 = cn, -n * sn
        else:
            c, c1 = sn, n * cn
        W += r * c * q[j]
        Wa += r * c1 * q[j]
        Waa += -n * n * r * c * q[j]
        Wd += r * c * qd[j]
        Wad += r * c1 * qd[j]
    return W, Wa, Waa, Wd, Wad


@numba.njit(cache=True, nogil=True, error_model="numpy")
def rim_coefficient(psi, shape_row):
    """``rim_j c_j(alpha_P)``: shape ``j``'s deflection at P per unit coordinate."""
    alpha = -0.5 * math.pi - psi
    n = shape_row[SHAPE_N]
    if shape_row[SHAPE_MEMBER] < 0.5:
        return shape_row[SHAPE_RIM] * math.cos(n * alpha)
    return shape_row[SHAPE_RIM] * math.sin(n * alpha)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _rim_kinematics(phi, th, psi, q, qd, fd, td, pd, R, shapes):
    """The contact's kinematics at a configuration and its rates (docs/modes.md): the frame ``(Z, e1,
    e2, a3, e_P)``, the offset ``rho`` of the deformed rim's lowest point from the centre, ``omega``,
    ``a3'``, the velocity map ``Bv`` (``rho x omega - W' a3 = Bv u``, ``u = (phi', theta', psi', q')``),
    ``a10 = Bv' u`` (the velocity-dependent part of its rate) and the rim sums ``W, W_a, W', W_a'``."""
    k = shapes.shape[0]
    nu = 3 + k
    cph = math.cos(phi)
    sph = math.sin(phi)
    cth = math.cos(th)
    sth = math.sin(th)
    cot = cth / sth
    Z = np.array((0.0, 0.0, 1.0))
    e1 = np.array((cph, sph, 0.0))
    e2 = np.array((-sph, cph, 0.0))
    a3 = np.array((sph * sth, -cph * sth, cth))
    eP = np.array((sph * cth, -cph * cth, -sth))
    W, Wa, Waa, Wd, Wad = rim_sums(psi, q, qd, shapes)
    dW = Wd - pd * Wa
    dWa = Wad - pd * Waa
    rho = np.empty(3)
    om = np.empty(3)
    a3d = np.empty(3)
    rhod = np.empty(3)
    omd0 = np.empty(3)
    for i in range(3):
        rho[i] = R * eP[i] + W * a3[i] - Wa * cot * e1[i]
        om[i] = fd * Z[i] + td * e1[i] + pd * a3[i]
        a3d[i] = fd * sth * e1[i] + td * eP[i]
    for i in range(3):
        ePd = fd * cth * e1[i] - td * a3[i]
        rhod[i] = (R * ePd + dW * a3[i] + W * a3d[i] - dWa * cot * e1[i] + Wa * td / (sth * sth) * e1[i]
                   - Wa * cot * fd * e2[i])
        omd0[i] = td * fd * e2[i] + pd * a3d[i]
    # velocity map v1 = Bv u and the velocity-dependent part of the centre's acceleration
    Bv = np.empty((3, nu))
    tmp = np.empty(3)
    _cross(rho, Z, tmp)
    Bv[:, 0] = tmp
    _cross(rho, e1, tmp)
    Bv[:, 1] = tmp
    _cross(rho, a3, tmp)
    Bv[:, 2] = tmp
    for j in range(k):
        cj = rim_coefficient(psi, shapes[j])
        for i in range(3):
            Bv[i, 3 + j] = -cj * a3[i]
    a10 = np.empty(3)
    _cross(rho, omd0, a10)
    _cross(om, rhod, tmp)
    for i in range(3):
        a10[i] += -tmp[i] + pd * Wad * a3[i] - Wd * a3d[i]
    return Z, e1, e2, a3, eP, rho, om, a3d, Bv, a10, W, Wa, Wd, Wad


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _moments(th, fd, td, pd, pm):
    """``(Q_phi, Q_theta, Q_psi, sg1, sg2, sg3)``: the generalised forces of the dissipative moments
    (the constant moments ``d_i`` with the treated sign, and the air's, model 2) and the treated signs
    of ``omega . e_i`` (the rolling resistance's directions)."""
    eps = pm[PM_EPS]
    sgn_mode = int(pm[PM_SGN])
    cth = math.cos(th)
    sth = math.sin(th)
    sg1 = sgn_treated(td, eps, sgn_mode)
    sg2 = sgn_treated(-pd * sth, eps, sgn_mode)
    sg3 = sgn_treated(fd + pd * cth, eps, sgn_mode)
    Q_phi = -pm[PM_D3] * sg3
    Q_theta = -pm[PM_D1] * sg1
    Q_psi = pm[PM_D2] * sth * sg2 - pm[PM_D3] * cth * sg3
    if int(pm[PM_DISS_MODEL]) == 2:  # air: M = -c (omega . e2) e2, omega . e2 = -psi' sin(theta)
        c_air = air_coefficient_of(th, fd, pm[PM_R], pm[PM_AIR_MU], pm[PM_AIR_NU], pm[PM_AIR_BL])
        Q_psi -= c_air * pd * sth * sth
    return Q_phi, Q_theta, Q_psi, sg1, sg2, sg3


@numba.njit(cache=True, nogil=True, error_model="numpy")
def accelerations(y, pm, shapes, ud, info):
    """The reduced equations at the state ``y``: ``ud`` = ``u' = (phi'', theta'', psi'', q'')``,
    ``info`` (:data:`N_INFO`): the contact force, the dissipated power, the rim deflection at P and
    the centre's velocity (so that :func:`rhs` does not build the rolling condition twice)."""
    k = shapes.shape[0]
    nu = 3 + k
    m = pm[PM_M]
    R = pm[PM_R]
    g = pm[PM_G]
    I1 = pm[PM_I1]
    I3 = pm[PM_I3]
    phi = y[2]
    th = y[3]
    psi = y[4]
    q = y[5:5 + k]
    fd = y[5 + k]
    td = y[6 + k]
    pd = y[7 + k]
    qd = y[8 + k:8 + 2 * k]
    Z, e1, e2, a3, eP, rho, om, a3d, Bv, a10, W, Wa, Wd, Wad = _rim_kinematics(phi, th, psi, q, qd, fd, td, pd,
                                                                           R, shapes)
    cth = math.cos(th)
    sth = math.sin(th)
    cot = cth / sth
    tmp = np.empty(3)
    # the shapes' sums
    s = 0.0
    sd = 0.0
    mu = 0.0
    mud = 0.0
    for j in range(k):
        s += shapes[j, SHAPE_MEAN] * q[j]
        sd += shapes[j, SHAPE_MEAN] * qd[j]
        mu += shapes[j, SHAPE_MASS] * q[j] * q[j]
        mud += 2.0 * shapes[j, SHAPE_MASS] * q[j] * qd[j]
    It = I1 + mu
    a3dd0 = np.empty(3)
    for i in range(3):
        a3dd0[i] = 2.0 * fd * td * cth * e1[i] + fd * fd * sth * e2[i] - td * td * a3[i]
    # translation: E_tr = m a1 + s'' a3 + 2 s' a3' + s a3'' + m g Z = F (linear part L_tr, constant c_tr)
    L_tr = np.zeros((3, nu))
    c_tr = np.empty(3)
    for i in range(3):
        for c in range(nu):
            L_tr[i, c] = m * Bv[i, c]
        for j in range(k):
            L_tr[i, 3 + j] += shapes[j, SHAPE_MEAN] * a3[i]
        L_tr[i, 0] += s * sth * e1[i]
        L_tr[i, 1] += s * eP[i]
        c_tr[i] = m * a10[i] + 2.0 * sd * a3d[i] + s * a3dd0[i] + m * g * Z[i]
    # dissipative moments
    Q_phi, Q_theta, Q_psi, sg1, sg2, sg3 = _moments(th, fd, td, pd, pm)
    diss_model = int(pm[PM_DISS_MODEL])
    # the reduced system K u' = f: Bv^T E_tr + the angles' and the shapes' own equations
    K = np.zeros((nu, nu))
    f = np.zeros(nu)
    for r in range(nu):
        for c in range(nu):
            acc = 0.0
            for i in range(3):
                acc += Bv[i, r] * L_tr[i, c]
            K[r, c] = acc
        acc = 0.0
        for i in range(3):
            acc += Bv[i, r] * c_tr[i]
        f[r] = -acc
    Om3 = pd + fd * cth
    # s (a1 + g Z) . a3_phi, a3_phi = sin(theta) e1; s (a1 + g Z) . a3_theta, a3_theta = e_P
    b_phi = 0.0
    b_theta = 0.0
    for i in range(3):
        b_phi += sth * e1[i] * a10[i]
        b_theta += eP[i] * (a10[i] + g * Z[i])
    for c in range(nu):
        lp = 0.0
        lt = 0.0
        for i in range(3):
            lp += sth * e1[i] * Bv[i, c]
            lt += eP[i] * Bv[i, c]
        K[0, c] += s * lp
        K[1, c] += s * lt
    # E_phi = mu' phi' s^2 + I_t (phi'' s^2 + 2 phi' theta' s c) + I3 (Om3' c - Om3 theta' s) + ...
    K[0, 0] += It * sth * sth + I3 * cth * cth
    K[0, 2] += I3 * cth
    f[0] -= (mud * fd * sth * sth + 2.0 * It * fd * td * sth * cth + I3 * (-fd * td * sth * cth - Om3 * td * sth)
             + s * b_phi - Q_phi)
    # E_theta = mu' theta' + I_t theta'' - I_t phi'^2 s c + I3 Om3 phi' s + s (a1 + g Z) . e_P - Q_theta
    K[1, 1] += It
    f[1] -= mud * td - It * fd * fd * sth * cth + I3 * Om3 * fd * sth + s * b_theta - Q_theta
    # E_psi = I3 Om3' - Q_psi
    K[2, 2] += I3
    K[2, 0] += I3 * cth
    f[2] -= -I3 * fd * td * sth - Q_psi
    # E_j = m_j q_j'' + S_j a1 . a3 - m_j q_j |omega_perp|^2 + K_j q_j + g S_j cos(theta) + c_j q_j'
    wperp2 = td * td + fd * fd * sth * sth
    power = Q_phi * fd + Q_theta * td + Q_psi * pd
    for j in range(k):
        S = shapes[j, SHAPE_MEAN]
        mj = shapes[j, SHAPE_MASS]
        r = 3 + j
        K[r, r] += mj
        acc = 0.0
        for i in range(3):
            acc += a3[i] * a10[i]
        for c in range(nu):
            lc = 0.0
            for i in range(3):
                lc += a3[i] * Bv[i, c]
            K[r, c] += S * lc
        cj = shapes[j, SHAPE_DAMPING]
        f[r] -= (S * acc - mj * q[j] * wperp2 + shapes[j, SHAPE_STIFFNESS] * q[j] + g * S * cth + cj * qd[j])
        power -= cj * qd[j] * qd[j]
    if diss_model == 1:
        # rolling resistance: M = -N sum_i mu_i sgn(omega . e_i) e_i, N = F . Z = L_tr[2] . u' + c_tr[2]
        # affine in the accelerations: (K - gm L^T) u' = f + gm c_tr[2], gm = sum_i mu_i Q(unit moment i)
        gm = np.zeros(nu)
        gm[0] = -pm[PM_MU3] * sg3
        gm[1] = -pm[PM_MU1] * sg1
        gm[2] = pm[PM_MU2] * sth * sg2 - pm[PM_MU3] * cth * sg3
        A = np.empty((nu, nu))
        for r in range(nu):
            for c in range(nu):
                A[r, c] = (K[r, c] if r <= c else K[c, r]) - gm[r] * L_tr[2, c]
            f[r] += gm[r] * c_tr[2]
        _solve_general(A, f, nu, ud, np.empty(nu, dtype=np.int64))
        normal = c_tr[2]
        for c in range(nu):
            normal += L_tr[2, c] * ud[c]
        power += normal * (gm[0] * fd + gm[1] * td + gm[2] * pd)
    else:
        # K is symmetric (B^T M B of the quadratic T): its upper triangle to the Cholesky solve
        _solve_spd(K, f, nu, ud)
    for i in range(3):
        acc = c_tr[i]
        for c in range(nu):
            acc += L_tr[i, c] * ud[c]
        info[I_FORCE + i] = acc
    info[I_POWER] = power
    info[I_W] = W
    info[I_WA] = Wa
    info[I_SHIFT] = -Wa * cot
    info[I_SECOND] = Wa * Wa * cth * cth / (2.0 * R * sth)
    _cross(rho, om, tmp)  # r1' = rho x omega - W' a3 (the rolling condition, as centre_velocity)
    for i in range(3):
        info[I_V1 + i] = tmp[i] - Wd * a3[i]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def centre_velocity(y, pm, shapes):
    """``(x1', y1', z1')`` from the rolling condition ``r1' = rho x omega - W' a3``."""
    k = shapes.shape[0]
    R = pm[PM_R]
    phi = y[2]
    th = y[3]
    psi = y[4]
    fd = y[5 + k]
    td = y[6 + k]
    pd = y[7 + k]
    cph = math.cos(phi)
    sph = math.sin(phi)
    cth = math.cos(th)
    sth = math.sin(th)
    W, Wa, _, Wd, _ = rim_sums(psi, y[5:5 + k], y[8 + k:8 + 2 * k], shapes)
    cot = cth / sth
    rho = np.empty(3)
    om = np.empty(3)
    for i, (e1i, a3i, ePi, Zi) in enumerate(((cph, sph * sth, sph * cth, 0.0), (sph, -cph * sth, -cph * cth, 0.0),
                                               (0.0, cth, -sth, 1.0))):
        rho[i] = R * ePi + W * a3i - Wa * cot * e1i
        om[i] = fd * Zi + td * e1i + pd * a3i
    v = np.empty(3)
    _cross(rho, om, v)
    v[0] -= Wd * sph * sth
    v[1] -= -Wd * cph * sth
    v[2] -= Wd * cth
    return v[0], v[1], v[2]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def rhs(y, pm, shapes, dy, info):
    """``dy = y'`` (``info`` as :func:`accelerations`)."""
    k = shapes.shape[0]
    nu = 3 + k
    ud = np.empty(nu)
    accelerations(y, pm, shapes, ud, info)
    dy[0] = info[I_V1]
    dy[1] = info[I_V1 + 1]
    for j in range(nu):
        dy[2 + j] = y[5 + k + j]
        dy[5 + k + j] = ud[j]
    dy[8 + 2 * k] = -info[I_POWER]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def floating_energy(z1, phi, th, q, v1, fd, td, pd, qd, pm, shapes):
    """``(T, V)`` [J] of the floating frame (module docstring) at the centre's height ``z1`` and velocity
    ``v1`` (3), the angles, the rates and the coordinates ``q``, ``qd`` (``V`` with gravity from ``z1 = 0``
    at the table): the rolling state's energy (:func:`energy`) and the unreduced one's
    (``core.modal_contact.free_energy``)."""
    k = shapes.shape[0]
    cth = math.cos(th)
    sth = math.sin(th)
    cph = math.cos(phi)
    sph = math.sin(phi)
    s = 0.0
    sd = 0.0
    mu = 0.0
    Tq = 0.0
    Vq = 0.0
    for j in range(k):
        s += shapes[j, SHAPE_MEAN] * q[j]
        sd += shapes[j, SHAPE_MEAN] * qd[j]
        mu += shapes[j, SHAPE_MASS] * q[j] * q[j]
        Tq += 0.5 * shapes[j, SHAPE_MASS] * qd[j] * qd[j]
        Vq += 0.5 * shapes[j, SHAPE_STIFFNESS] * q[j] * q[j]
    a3 = (sph * sth, -cph * sth, cth)
    a3d = (fd * sth * cph + td * sph * cth, fd * sth * sph - td * cph * cth, -td * sth)
    coupling = 0.0
    v2 = 0.0
    for i in range(3):
        coupling += v1[i] * (sd * a3[i] + s * a3d[i])
        v2 += v1[i] * v1[i]
    It = pm[PM_I1] + mu
    Om3 = pd + fd * cth
    T = 0.5 * pm[PM_M] * v2 + 0.5 * (It * (td * td + fd * fd * sth * sth) + pm[PM_I3] * Om3 * Om3) + Tq + coupling
    V = pm[PM_M] * pm[PM_G] * z1 + pm[PM_G] * s * cth + Vq
    return T, V


@numba.njit(cache=True, nogil=True, error_model="numpy")
def energy(y, pm, shapes):
    """``(T, V)`` [J] at the state ``y`` (``V`` with gravity from ``z1 = 0`` at the table)."""
    k = shapes.shape[0]
    th = y[3]
    q = y[5:5 + k]
    qd = y[8 + k:8 + 2 * k]
    W, _, _, _, _ = rim_sums(y[4], q, qd, shapes)
    vx, vy, vz = centre_velocity(y, pm, shapes)
    v1 = np.empty(3)
    v1[0] = vx
    v1[1] = vy
    v1[2] = vz
    z1 = pm[PM_R] * math.sin(th) - W * math.cos(th)
    return floating_energy(z1, y[2], th, q, v1, y[5 + k], y[6 + k], y[7 + k], qd, pm, shapes)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def sample_outputs(Y, pm, shapes, out):
    """Per sample (row of ``Y``): ``out[i] = [F (3), W, W_a, R delta, neglected term, r1' (3), T, V]``."""
    k = shapes.shape[0]
    ud = np.empty(3 + k)
    info = np.empty(N_INFO)
    for i in range(Y.shape[0]):
        y = Y[i]
        accelerations(y, pm, shapes, ud, info)
        for c in range(3):
            out[i, c] = info[I_FORCE + c]
        out[i, 3] = info[I_W]
        out[i, 4] = info[I_WA]
        out[i, 5] = info[I_SHIFT]
        out[i, 6] = info[I_SECOND]
        for c in range(3):
            out[i, 7 + c] = info[I_V1 + c]
        T, V = energy(y, pm, shapes)
        out[i, 10] = T
        out[i, 11] = V
