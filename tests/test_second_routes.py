"""Second routes to what has no closed form: the stored run checked by means that do not share
the package's derivation.

- Energies: T, Vg and Ve recomputed from the Dataset's positions and velocities by quadrature
  over the disk (``disk_quadrature``: the placement of docs/model.md sec. 2, no ``eulerdisk.model``),
  against the stored ``kinetic_energy``, ``gravity_energy``, ``elastic_energy``; and the energy
  balance closed with the dissipated power recomputed from the moment law (eq. 11) and the
  angular velocity of the quadrature's rotation matrices, not from the package's generalised
  forces, with ``d3 != 0``.
- Rolling: the velocity of the material point at P by finite differences of that point's
  stored positions (P found as the lowest rim point of the stored rotation, not from the
  package's gamma_P = -psi; no angular-velocity formula).

Each has a must-fail twin built from a model mistake.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import rotation_matrix
from disk_quadrature import dataset_state, energies, rotation_and_rate
from scipy.integrate import cumulative_simpson

import eulerdisk


# ---------------------------------------------------------------------------------- energies
@pytest.fixture(scope="module")
def runs(pseudosteady, nonsteady):
    """2 s of the paper's cases, the rotary-inertia variant and a run with d3 = 3 N m."""
    cases = {
        "pseudosteady": pseudosteady,
        "nonsteady": nonsteady,
        "rotary_inertia": pseudosteady.replace({"model.rotary_inertia": True}),
        "d3": pseudosteady.replace({"dissipation.d3": 3.0}),
    }
    return {k: (c.replace({"run.t_end": 2.0}), eulerdisk.simulate(c.replace({"run.t_end": 2.0})).dataset)
            for k, c in cases.items()}


@pytest.mark.parametrize("case", ["pseudosteady", "nonsteady", "rotary_inertia", "d3"])
def test_stored_energies_equal_their_quadrature(runs, case):
    """T = rho/2 integral |v|^2 dV, Vg = rho g integral z dV and the Kirchhoff bending energy,
    by quadrature over the disk at every stored sample (4000 of them), equal the stored
    energies.  The thin-disk model (model.rotary_inertia = false) drops the rotary inertia of the
    thickness, so its T is the quadrature over the midsurface with the thickness's weight; with
    rotary inertia, the quadrature over the thickness.  Tolerance 1e-12 of H(0): the quadrature is
    exact for these polynomial fields, so only round-off remains (measured <= 1.1e-13)."""
    cfg, ds = runs[case]
    H0 = float(ds["energy"].values[0])
    T, Vg, Ve = energies(dataset_state(ds), cfg, thickness=cfg.model.rotary_inertia)
    for quad, name in ((T, "kinetic_energy"), (Vg, "gravity_energy"), (Ve, "elastic_energy")):
        assert np.max(np.abs(quad - ds[name].values)) <= 1e-12 * H0, name
    assert np.ptp(ds["elastic_energy"].values) > 1e-6 * H0  # the bending term is exercised


@pytest.mark.parametrize("case, mistake", [("pseudosteady", "rotary_flag"), ("rotary_inertia", "rotary_flag"),
                                           ("pseudosteady", "shape"), ("nonsteady", "shape")])
def test_stored_energies_twin(runs, case, mistake):
    """Must-fail twins: the quadrature with the rotary-inertia flag mis-set (the rotary term
    m c^2/24 |a3'|^2 added or lost: 4.4e-5 of H(0)) or with the bending shape dropped from the
    placement (the w1 coupling of T and Vg lost: 4e-4 of H(0) and more) misses the stored energies
    by far more than 1e-12."""
    cfg, ds = runs[case]
    H0 = float(ds["energy"].values[0])
    if mistake == "rotary_flag":
        T, Vg, _ = energies(dataset_state(ds), cfg, thickness=not cfg.model.rotary_inertia)
    else:
        T, Vg, _ = energies(dataset_state(ds), cfg, thickness=cfg.model.rotary_inertia, shape=False)
    err = max(np.max(np.abs(T - ds["kinetic_energy"].values)), np.max(np.abs(Vg - ds["gravity_energy"].values)))
    assert err > 1e3 * 1e-12 * H0


def _dissipated_power(ds, cfg, d=None):
    """-M . omega + beta w1'^2 with M = -sum d_i sgn(omega . e_i) e_i (eq. 11, sgn as tanh(x / eps):
    for the exact law, the presets', the same where |omega . e_i| >> eps, and 0 where a component
    sticks with its rate 0), omega from omega~ = A' A^T of the stored angles, e_1, e_2, e_3 the
    frame after the first Euler rotation (docs/model.md sec. 5)."""
    s = dataset_state(ds)
    A, dA = rotation_and_rate(s["phi"], s["theta"], s["psi"], s["phi_dot"], s["theta_dot"], s["psi_dot"])
    W = dA @ np.swapaxes(A, -1, -2)
    om = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], -1)
    phi = s["phi"]
    zero = np.zeros_like(phi)
    e = (np.stack([np.cos(phi), np.sin(phi), zero], -1), np.stack([-np.sin(phi), np.cos(phi), zero], -1),
         np.stack([zero, zero, zero + 1.0], -1))
    dd = cfg.dissipation
    d = (dd.d1, dd.d2, dd.d3) if d is None else d
    P = 0.0
    for di, ei in zip(d, e):
        c = np.sum(om * ei, -1)
        P = P + di * np.tanh(c / dd.sgn_width) * c
    return P + dd.beta * s["w1_dot"] ** 2


@pytest.fixture(scope="module")
def d3_run(pseudosteady):
    """The paper's disk with d1 = 0, d2 = 3, d3 = 3 N m, beta = 100 kg/s, 2 s sampled at 0.1 ms.
    d1 = 0: the regularised sgn(theta') switches within 1e-5 rad/s where theta' crosses zero, a
    kink that no time quadrature of the samples resolves; d2 and d3 act on psi' sin(theta) and
    phi' + psi' cos(theta), which keep their sign."""
    cfg = pseudosteady.replace({"dissipation.d1": 0.0, "dissipation.d3": 3.0, "run.t_end": 2.0,
                                "run.output_dt": 1e-4})
    return cfg, eulerdisk.simulate(cfg).dataset


def _balance_error(cfg, ds, d=None):
    T, Vg, Ve = energies(dataset_state(ds), cfg, thickness=cfg.model.rotary_inertia)
    H = T + Vg + Ve
    D = cumulative_simpson(_dissipated_power(ds, cfg, d), x=ds["t"].values, initial=0.0)
    return float(np.max(np.abs(H + D - H[0])) / H[0]), D


def test_energy_balance_by_independent_routes_with_d3(d3_run):
    """H(t) by quadrature plus the work of the moment law, integrated in time by Simpson's rule,
    is constant: an energy balance that shares nothing with the package's (its kernel's energies
    and its generalised forces).  A wrong generalised force of d3 (or of any term) would move the
    trajectory away from what this balance allows.  Tolerance 1e-9 of H(0): Simpson's error on
    0.1 ms samples is (omega dt)^4/180 = 4e-8 of the 84 Hz ring's part of the dissipated work
    (about 1 J of 35 J), i.e. ~1e-10 of H(0); measured 5.9e-12.  The package's own `dissipated`
    agrees with this route's to the same tolerance."""
    cfg, ds = d3_run
    err, D = _balance_error(cfg, ds)
    assert err <= 1e-9
    H0 = float(ds["energy"].values[0])
    assert np.max(np.abs(D - ds["dissipated"].values)) <= 1e-9 * H0
    # d3's share is not negligible at this tolerance: its work is ~5% of H(0) in 2 s
    _, D_without = _balance_error(cfg, ds, d=(0.0, cfg.dissipation.d2, 0.0))
    assert D[-1] - D_without[-1] > 1e-2 * H0


def test_energy_balance_twin_d3_ignored(d3_run, pseudosteady):
    """Must-fail twins of the "d3 ignored" mistake: the run made without d3 (as a model that
    ignored it would make it) checked against the law with d3 = 3 N m, and the d3 run checked
    with a law that forgets d3: both miss the balance by ~5% of H(0)."""
    cfg, ds = d3_run
    assert _balance_error(cfg, ds, d=(0.0, cfg.dissipation.d2, 0.0))[0] > 1e-3
    wrong = eulerdisk.simulate(cfg.replace({"dissipation.d3": 0.0})).dataset
    assert _balance_error(cfg, wrong)[0] > 1e-3


# ----------------------------------------------------------------------------------- rolling
@pytest.fixture(scope="module")
def fine_runs(pseudosteady, nonsteady):
    """1 s of both paper cases at rtol 1e-13, sampled every 0.2 ms, with d1 = 0 (the
    regularised sgn(theta') makes theta'' nearly jump where theta' changes sign, which no finite
    difference resolves; the kinematics checked here do not depend on it)."""
    out = []
    for cfg in (pseudosteady, nonsteady):
        cfg = cfg.replace({"run.t_end": 1.0, "run.output_dt": 2e-4, "solver.rtol": 1e-13, "solver.atol": 1e-15,
                           "dissipation.d1": 0.0})
        out.append((cfg, eulerdisk.simulate(cfg).dataset))
    return out


def _material_point_velocity(ds, R, i, rim_point):
    """Velocity at sample ``i`` of the material point ``rim_point(A_i)`` (body coordinates), by a
    6th-order central difference of its stored positions r1_j + A_j X (j = i-3 .. i+3)."""
    t = ds["t"].values
    h = t[1] - t[0]
    X = rim_point(rotation_matrix(float(ds["phi"][i]), float(ds["theta"][i]), float(ds["psi"][i])), i)
    pos = []
    for j in range(i - 3, i + 4):
        A = rotation_matrix(float(ds["phi"][j]), float(ds["theta"][j]), float(ds["psi"][j]))
        pos.append(np.array([float(ds["x1"][j]), float(ds["y1"][j]), float(ds["z1"][j])]) + A @ X)
    p = np.array(pos)
    return (-p[0] + 9 * p[1] - 45 * p[2] + 45 * p[4] - 9 * p[5] + p[6]) / (60 * h)


def _lowest_rim_point(R):
    """The lowest rim point of the stored rotation A: on the rim (R sin g, -R cos g, 0) the height
    is z1 + R (A20 sin g - A21 cos g), least at (sin g, -cos g) = -(A20, A21)/|(A20, A21)|."""
    def point(A, i):
        n = np.hypot(A[2, 0], A[2, 1])
        return np.array([-R * A[2, 0] / n, -R * A[2, 1] / n, 0.0])
    return point


def test_material_point_at_P_is_at_rest(fine_runs):
    """The no-slip constraint from the stored trajectory alone: the material point that is
    lowest at sample i has zero velocity there.  Bound 1e-9 m/s (the issue's): the truncation of
    the 6th-order difference at h = 0.2 ms is (omega h)^6 |v| / 140 ~ 1e-14 m/s for the rolling
    and ~1e-10 m/s for the 84 Hz ring (the rim does not bend, but the ring moves the centre), and
    the samples' dense-output error at rtol 1e-13 gives ~1e-11 m/s; measured <= 8.5e-12 m/s."""
    for cfg, ds in fine_runs:
        R = cfg.disk.radius
        for i in np.linspace(10, ds.sizes["t"] - 11, 40).astype(int):
            v = _material_point_velocity(ds, R, i, _lowest_rim_point(R))
            assert np.max(np.abs(v)) <= 1e-9, (i, v)


def test_material_point_twin_wrong_contact_point(fine_runs):
    """Must-fail twin of a wrong contact-point offset: the material point at the rim parameter
    +psi (the sign of gamma_P = -psi flipped) moves at 1.7 m/s (median of the samples; at
    least 0.09 m/s), far above 1e-9 m/s."""
    cfg, ds = fine_runs[0]
    R = cfg.disk.radius

    def wrong(A, i):
        g = float(ds["psi"][i])
        return np.array([R * np.sin(g), -R * np.cos(g), 0.0])

    speeds = [np.max(np.abs(_material_point_velocity(ds, R, i, wrong)))
              for i in np.linspace(10, ds.sizes["t"] - 11, 40).astype(int)]
    assert np.median(speeds) > 1e-3
