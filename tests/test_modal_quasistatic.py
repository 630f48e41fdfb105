"""The quasi-static reduction of the free plate's modes (``model.basis = "free-plate"`` with
``solver.method = "quasistatic"``, ``auto``'s choice for a stiff disk): ``core.outputs.quasi_static_modal``
and ``quasi_static_free_modal``, ``eulerdisk.modal.quasi_static_result``.

Independent routes:

- the balance written here in numpy at single rigid states, with the rigid kernel's contact force;
- the modes integrated (DOP853, the floating-frame kernel ``core.modal``) on a stiff disk where both
  are affordable (the toy, 20 ms): once the start's free vibration has decayed the two agree to the
  reduction's own order, the dropped damping's ``2 zeta sqrt(eps)``, and the difference doubles when
  ``zeta`` doubles (it is that term, not a mistake of the load);
- the load written here in numpy from the Result's contact force (``Fx, Fy, Fz``, evaluated by the
  rigid kernels' output routines, rolling and sliding): ``q_j = (F . a3) phi_j(P) / (K_j - m_j
  omega_t^2)``;
- the rates against the time derivative of the sampled coordinates (``numpy.gradient``).

Each is shown to fail on a deliberate mistake (``tools/mutants.py``: ``quasi_static_modal_load_normal_only``,
``quasi_static_modal_rate_reversed``).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from eulerdisk import simulate
from eulerdisk._presets import load_preset
from eulerdisk.basis import build_basis
from eulerdisk.config import ConfigError
from eulerdisk.core import modal as KM
from eulerdisk.modal import EXPLICIT_STEP_BUDGET, check_explicit_cost, choose_method

#: the toy (a thick steel disk, modes at 11.8-44.8 kHz) rolling, without its rolling resistance: what
#: the integrated modes take, so that both routes run the same disk
TOY_ROLLING = {"model.basis": "free-plate", "contact.model": "rolling", "dissipation.model": "constant_moment",
               "dissipation.rolling_mu1": 0.0, "dissipation.rolling_mu2": 0.0, "dissipation.rolling_mu3": 0.0,
               "dissipation.sgn": "tanh", "run.t_end": 0.02, "run.output_dt": 1e-4}


def _toy(**changes):
    c = dict(TOY_ROLLING)
    c.update(changes)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the toy's ThinPlateWarning (c/R = 0.34)
        return load_preset("toy").replace(c)


def _run(cfg):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return simulate(cfg)


def _coords(result):
    return [v for v in result.columns.data_vars if v.startswith("q_") and not v.endswith("_dot")]


def test_the_kernel_loads_each_mode_with_the_contact_force_at_the_rim_point_and_its_rate():
    """``core.outputs.quasi_static_modal`` at rigid rolling states (the paper's disk, its start with
    the rates and angles perturbed) against the balance written here in numpy, with the contact force
    of the rigid kernel at each state: 1e-13 of the largest coordinate; the rates against a central
    difference of that balance along the rigid flow (1e-6 of the largest). First in the module: cheap to
    compile, so that a mistake of the load or its rate dies before the integrating tests
    (tools/mutants.py)."""
    from eulerdisk.config import parameter_vector
    from eulerdisk.core import integrate as CI
    from eulerdisk.core.outputs import quasi_static_modal
    from eulerdisk.simulation import initial_state

    cfg = load_preset("pseudosteady").replace({"model.basis": "free-plate", "solver.method": "quasistatic"})
    b = build_basis(cfg)
    p = parameter_vector(cfg)
    y0 = initial_state(cfg.replace({"model.rigid": True}))
    rng = np.random.default_rng(7)
    Y = np.repeat(y0[None, :], 6, axis=0)
    Y[:, 2:5] += rng.uniform(-3, 3, (6, 3))  # phi, theta within (0, pi/2), psi
    Y[:, 3] = rng.uniform(0.1, 1.2, 6)
    Y[:, 6:9] *= rng.uniform(0.5, 1.5, (6, 3))
    Y[:, 7] = rng.uniform(-2, 2, 6)  # theta' (the steady start has none)
    Q = np.zeros((6, b.k))
    QD = np.zeros((6, b.k))
    quasi_static_modal(np.ascontiguousarray(Y), p, np.zeros((6, 3)), np.ascontiguousarray(b.shapes), Q, QD)
    def balance(y):
        dy = np.empty(y.size)
        lam = np.empty(3)
        CI.rhs(y, p, True, dy)
        CI.force_of(y, dy, p, lam)
        phi, theta, psi = y[2:5]
        a3 = np.array([np.sin(phi) * np.sin(theta), -np.cos(phi) * np.sin(theta), np.cos(theta)])
        wt2 = y[7] ** 2 + (y[6] * np.sin(theta)) ** 2
        alpha = -0.5 * np.pi - psi
        out = np.empty(b.k)
        for j in range(b.k):
            row = b.shapes[j]
            n = row[KM.SHAPE_N]
            shape = row[KM.SHAPE_RIM] * (np.cos(n * alpha) if row[KM.SHAPE_MEMBER] < 0.5 else np.sin(n * alpha))
            out[j] = (lam @ a3) * shape / (row[KM.SHAPE_STIFFNESS] - row[KM.SHAPE_MASS] * wt2)
        return out, dy

    for i in range(6):
        expected, dy = balance(Y[i])
        np.testing.assert_allclose(Q[i], expected, rtol=0, atol=1e-13 * np.max(np.abs(Q)))
        # the rate: a central difference along the rigid flow with a step 10x the kernel's (truncation
        # ~1e-8 of the rate), so a different difference of the same derivative
        h = 1e-4 / max(abs(Y[i, 6]), abs(Y[i, 7]), abs(Y[i, 8]), 1.0)
        rate = (balance(Y[i] + h * dy)[0] - balance(Y[i] - h * dy)[0]) / (2 * h)
        np.testing.assert_allclose(QD[i], rate, rtol=0, atol=1e-6 * np.max(np.abs(rate)))


def test_auto_reduces_the_modes_of_a_stiff_disk_and_integrates_a_soft_one():
    """auto: the toy's lowest mode is 1620 times faster than its rolling (the paper's disks: 15-73), so
    its modes are reduced whatever the run's length; a stiff disk forced to dop853 is refused with the
    span that fits."""
    from eulerdisk.simulation import initial_state

    def method(cfg):
        return choose_method(cfg, build_basis(cfg), initial_state(cfg.replace({"model.rigid": True})))

    toy = _toy(**{"run.t_end": 300.0})
    assert method(toy) == "quasistatic"
    assert method(toy.replace({"run.t_end": 0.01})) == "quasistatic"  # stiff, though 0.01 s is cheap
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        quarter = load_preset("quarter").replace({"model.basis": "free-plate", "run.t_end": 0.05})
    assert method(quarter) == "quasistatic"
    assert _run(quarter).summary["method"] == "quasistatic"  # its Coulomb contact: the reduction takes it
    for preset in ("pseudosteady", "pseudosteady-soft", "nonsteady"):
        paper = load_preset(preset).replace({"model.basis": "free-plate", "dissipation.sgn": "tanh"})
        assert method(paper) == "dop853", preset
    forced = toy.replace({"solver.method": "dop853"})
    with pytest.raises(ConfigError) as err:
        check_explicit_cost(forced, build_basis(forced))
    assert err.value.field == "run.t_end" and "quasistatic" in str(err.value)
    t_max = EXPLICIT_STEP_BUDGET * 3.3 / (2 * math.pi * max(build_basis(toy).frequencies_hz))
    assert f"{t_max:.3g} s" in str(err.value)


def _agreement(zeta, method="dop853", **changes):
    """Largest differences between the reduced and the integrated modes (``method``) over the run's
    second half (the start's free vibration has decayed there: at zeta = 0.025 it was measured to fall
    from 0.47 to 1e-2 of the coordinates over the first 10 ms, below the reduction's order after 15 ms),
    relative to the largest coordinate and the largest rate (the modes n >= 1, which the travelling load
    drives). ``zeta = None``: the toy's own modal damping."""
    cfg = _toy(**({} if zeta is None else {"dissipation.modal_damping": zeta}), **changes)
    full = _run(cfg.replace({"solver.method": method}))
    reduced = _run(cfg.replace({"solver.method": "quasistatic"}))
    assert full.summary["method"] == method and reduced.summary["method"] == "quasistatic"
    t = full.columns["t"].values
    late = t > 0.5 * t[-1]
    names = _coords(full)
    q_scale = max(np.max(np.abs(full.columns[n].values[late])) for n in names)
    q_err = max(np.max(np.abs(full.columns[n].values[late] - reduced.columns[n].values[late])) for n in names)
    moving = [n for n in names if not n.startswith("q_0_")]
    r_scale = max(np.max(np.abs(full.columns[n + "_dot"].values[late])) for n in moving)
    r_err = max(np.max(np.abs(full.columns[n + "_dot"].values[late] - reduced.columns[n + "_dot"].values[late]))
                for n in moving)
    N = full.columns["normal_force"].values[late]
    n_err = np.max(np.abs(N - reduced.columns["normal_force"].values[late])) / np.mean(N)
    w_over_r = reduced.summary["max_rim_deflection_m"] / cfg.disk.radius
    return q_err / q_scale, r_err / r_scale, n_err, reduced.summary["quasistatic_eps_max"], w_over_r


def test_the_reduced_modes_agree_with_the_integrated_modes_to_the_reductions_order():
    """The toy: eps = ((n |psi'| + |phi'|) / omega)^2 = 2.8e-6, so the dropped inertia errs by ~3e-6 and
    the dropped damping (a phase lag of the travelling wave) by 2 zeta sqrt(eps) = 1.7e-4 at zeta =
    0.05. Measured: coordinates 1.08e-4 (0.64 of that order), rates 2.6e-4 (1.5 of it); tolerance 2x
    the order. The difference is the damping's: doubling zeta doubles it (measured 1.99). The rigid
    motion under them differs by the modes' feedback, order W/R = 3.2e-7 (N: 9.1e-7 of m g)."""
    q05, r05, n05, eps, w_over_r = _agreement(0.05)
    order = 2 * 0.05 * math.sqrt(eps)
    assert 1e-6 < eps < 1e-5
    assert q05 < 2 * order
    assert r05 < 2 * order
    assert n05 < 10 * w_over_r
    q10, r10, _n10, _eps, _w = _agreement(0.1)
    assert q10 / q05 == pytest.approx(2.0, rel=0.1)


def test_radau_integrates_a_stiff_disks_modes_to_the_reductions_order():
    """The toy's modes integrated by Radau (implicit: once the start's free vibration has decayed its
    steps follow the rolling, not the 45 kHz mode's stability bound, h omega < 3.3, i.e. 12 us; DOP853
    averaged 17 us over 2 s in benchmarks/bench_modes_integrators.py) over
    2 s, 100x the span above, at the toy's own modal damping zeta = 0.0063: the coordinates agree with
    the reduction to 2x its order 2 zeta sqrt(eps) = 2.1e-5 (measured 2.7e-5), the rates to 2x too, the
    normal force to 10x W/R (the modes' feedback; measured 8.1e-7)."""
    q, r, n, eps, w_over_r = _agreement(None, "radau", **{"run.t_end": 2.0, "run.output_dt": 1e-3})
    zeta = build_basis(_toy()).damping_ratio  # the paraboloid's beta as a ratio (modal_damping absent)
    order = 2 * zeta * math.sqrt(eps)
    assert 1e-6 < eps < 1e-5
    assert q < 2 * order
    assert r < 2 * order
    assert n < 10 * w_over_r


def _numpy_load(result, cfg):
    """``q_j = (F . a3) phi_j(P) / (K_j - m_j omega_t^2)`` from the Result's variables (docs/modes.md)."""
    b = build_basis(cfg)
    c = result.columns
    phi, theta, psi = c["phi"].values, c["theta"].values, c["psi"].values
    F = np.column_stack([c["Fx"].values, c["Fy"].values, c["Fz"].values])
    a3 = np.column_stack([np.sin(phi) * np.sin(theta), -np.cos(phi) * np.sin(theta), np.cos(theta)])
    load = np.sum(F * a3, axis=1)
    wt2 = c["theta_dot"].values ** 2 + (c["phi_dot"].values * np.sin(theta)) ** 2
    alpha = -0.5 * np.pi - psi
    out = {}
    rim = np.zeros(psi.size)  # W = sum_j phi_j(P) q_j, of the Result's coordinates
    for j, name in enumerate(b.names):
        row = b.shapes[j]
        n = row[KM.SHAPE_N]
        shape = row[KM.SHAPE_RIM] * (np.cos(n * alpha) if row[KM.SHAPE_MEMBER] < 0.5 else np.sin(n * alpha))
        out[name] = load * shape / (row[KM.SHAPE_STIFFNESS] - row[KM.SHAPE_MASS] * wt2)
        rim += shape * c[name].values
    return out, rim


def test_the_load_is_the_contact_force_at_the_rim_point_rolling_and_sliding():
    """The paper's disk on a slippery table (Coulomb, mu = 0.005: it rolls 0.13 s, then its friction
    demand passes mu and it slides), the exact moment law: the coordinates are the contact force's load
    at P in every contact state, against the numpy formula on the Result's force (evaluated by other
    routines: the rolling kernel's outputs and the sliding kernel's), to 1e-12 of the largest."""
    cfg = load_preset("pseudosteady").replace({"model.basis": "free-plate", "solver.method": "quasistatic",
                                               "contact.model": "coulomb", "contact.mu": 0.005,
                                               "run.t_end": 0.4, "run.output_dt": 1e-3})
    r = _run(cfg)
    state = r.columns["contact_state"].values
    assert np.any(state == 1) and np.any(state == 0), "the case must slide and roll"
    expected, rim = _numpy_load(r, cfg)
    scale = max(np.max(np.abs(v)) for v in expected.values())
    for name, values in expected.items():
        np.testing.assert_allclose(r.columns[name].values, values, rtol=0, atol=1e-12 * scale, err_msg=name)
    W = r.columns["rim_deflection"].values
    np.testing.assert_allclose(W, rim, rtol=0, atol=1e-12 * np.max(np.abs(rim)))
    assert np.max(np.abs(W)) > 0


def test_the_rates_are_the_time_derivatives_of_the_coordinates():
    """A smooth moment law (sgn_width = 1 rad/s: no steep switch of the moment) and fine samples
    (1e-4 s): the rates against numpy.gradient of the coordinates, whose own error is ~(omega dt)^2 / 6
    ~ 1e-6 of the rate at the travelling load's 27 rad/s. Measured: 3.1e-6; tolerance 1e-5."""
    cfg = load_preset("pseudosteady").replace({"model.basis": "free-plate", "solver.method": "quasistatic",
                                               "dissipation.sgn": "tanh", "dissipation.sgn_width": 1.0,
                                               "run.t_end": 0.3, "run.output_dt": 1e-4})
    r = _run(cfg)
    t = r.columns["t"].values
    inner = slice(2, -2)
    for name in _coords(r):
        q = r.columns[name].values
        rate = r.columns[name + "_dot"].values
        grad = np.gradient(q, t)
        scale = np.max(np.abs(rate))
        assert np.max(np.abs(rate[inner] - grad[inner])) < 1e-5 * scale, name


def test_a_reduced_result_is_a_free_plate_result_and_says_where_the_reduction_is_strained(tmp_path):
    """The paper's (soft) disk reduced: eps = 0.018 > 0.01, so the summary and its model warnings say
    the reduction left its range; the Result has the free-plate variables (no w1) and writes."""
    cfg = load_preset("pseudosteady").replace({"model.basis": "free-plate", "solver.method": "quasistatic",
                                               "run.t_end": 0.5})
    r = _run(cfg)
    s = r.summary
    assert s["method"] == "quasistatic" and s["basis"] == "free-plate"
    assert s["quasistatic_eps_max"] > 0.01
    assert any("quasi-static reduction of the plate's modes out of its range" in w for w in s["model_warnings"])
    assert not any("bending mode out of its range" in w for w in s["model_warnings"])  # the paraboloid's line
    cols = r.columns
    assert "w1" not in cols and "q_2_0_cos" in cols and "strain_energy_q_2_0_cos" in cols
    assert "rim_deflection" in cols and cols["rim_deflection"].attrs["units"] == "m"
    elastic = sum(cols["strain_energy_" + n].values for n in _coords(r))
    np.testing.assert_allclose(cols["elastic_energy"].values, elastic, rtol=1e-14, atol=0)
    # the rigid motion balances its energy (1e-9); the modes' strain and kinetic energy, which the
    # reduction adds without their work, move the total by at most the strain energy's range and the
    # modes' kinetic energy (~eps of the strain energy): measured 3.9e-5 of E0, the range 4.8e-5
    e0 = abs(cols["energy"].values[0])
    bound = (np.ptp(elastic) + s["quasistatic_eps_max"] * np.max(elastic)) / e0 + 1e-9
    assert s["energy_balance_error_rel"] < bound
    r.to_netcdf(tmp_path / "result.nc")
    from eulerdisk.result import Result

    back = Result.from_netcdf(tmp_path / "result.nc")
    assert back.dataset.attrs["basis"] == "free-plate" and back.dataset.attrs["method"] == "quasistatic"
    stiff = _run(_toy(**{"solver.method": "quasistatic"}))
    assert stiff.summary["quasistatic_eps_max"] < 1e-5
    assert not any("plate's modes out of its range" in w for w in stiff.summary["model_warnings"])


def test_the_integrated_modes_still_refuse_what_they_do_not_build():
    """Radau integrates the modes on the rolling contact only; the unilateral contact with the modes
    integrated is DOP853's (eulerdisk.modal_contact), and the error points to the reduction."""
    cfg = load_preset("pseudosteady").replace({"model.basis": "free-plate", "dissipation.sgn": "tanh",
                                               "contact.model": "coulomb", "contact.mu": 0.5})
    with pytest.raises(ConfigError) as err:
        simulate(cfg.replace({"solver.method": "radau"}))
    assert err.value.field == "solver.method" and "quasistatic" in str(err.value)
    with pytest.raises(ConfigError) as err:
        simulate(cfg.replace({"contact.friction": "tanh"}))
    assert err.value.field == "contact.friction" and "quasistatic" in str(err.value)
