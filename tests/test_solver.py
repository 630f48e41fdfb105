"""Solver: events end runs and are recorded precisely; the stiff method agrees with the
explicit one; the automatic choice."""

import math

import numpy as np
import pytest

import eulerdisk
from eulerdisk.simulation import choose_method

COIN = {"disk.radius": 0.01213, "disk.thickness": 0.0012, "disk.density": 7000.0, "disk.youngs_modulus": 115e9,
        "initial.contact_x": 0.0, "initial.contact_y": 0.0, "dissipation.d1": 1e-4, "dissipation.d2": 1e-5,
        "dissipation.beta": 1e-3}


def test_t_end_reached(pseudosteady):
    r = eulerdisk.simulate(pseudosteady.replace({"run.t_end": 1.2345}))
    assert r.status == "completed"
    assert r.dataset["t"].values[-1] == 1.2345
    assert r.summary["t_final_s"] == 1.2345


def test_theta_min_event(pseudosteady):
    r = eulerdisk.simulate(pseudosteady.replace({"run.theta_min_deg": 5.0}))
    assert r.status == "theta_min"
    assert math.degrees(r.dataset["theta"].values[-1]) == pytest.approx(5.0, abs=1e-9)
    assert r.summary["theta_final_deg"] == pytest.approx(5.0, abs=1e-9)
    assert np.all(np.degrees(r.dataset["theta"].values[:-1]) > 5.0)


def test_slip_event(pseudosteady):
    r = eulerdisk.simulate(pseudosteady.replace({"run.mu_max": 0.3}))
    assert r.status == "slip"
    ratio = r.dataset["friction_ratio"].values
    assert ratio[-1] == pytest.approx(0.3, abs=1e-9)
    assert np.all(ratio[:-1] < 0.3)


def test_contact_lost_event(pseudosteady):
    """The bending mode released 0.48 mm below its quasi-static deflection (-0.12 mm) swings
    the centre of mass up, then down faster than g half a period later: N -> 0."""
    r = eulerdisk.simulate(pseudosteady.replace({"initial.w1": -6e-4, "run.t_end": 0.5}))
    assert r.status == "contact_lost"
    N = r.dataset["normal_force"].values
    m_g = pseudosteady.mass * 9.81
    assert abs(N[-1]) < 1e-6 * m_g
    assert np.all(N[:-1] > 0)
    assert r.summary["contact_lost_at_s"] == r.dataset["t"].values[-1]
    assert 0 < r.summary["contact_lost_at_s"] < 0.012  # within the first bending period (12 ms)


def test_impossible_initial_contact_is_a_config_error(pseudosteady):
    """Released 0.6 mm above the quasi-static deflection, the disk would need a pulling table."""
    with pytest.raises(eulerdisk.ConfigError, match="normal force at t = 0"):
        eulerdisk.simulate(pseudosteady.replace({"initial.w1": 5e-4}))


def test_falling_flat_runs_to_the_small_angle(pseudosteady):
    r = eulerdisk.simulate(pseudosteady.replace({"run.theta_min_deg": 0.01, "run.t_end": 40.0}))
    assert r.status == "theta_min"
    assert r.summary["theta_final_deg"] == pytest.approx(0.01, abs=1e-9)


def test_radau_agrees_with_dop853_on_a_stiff_disk(pseudosteady):
    """A coin-sized disk: the bending mode (~20 kHz) is ~1000x faster than the rolling."""
    cfg = pseudosteady.replace(COIN).replace({"run.t_end": 0.005, "run.output_dt": 1e-4})
    a = eulerdisk.simulate(cfg.replace({"solver.method": "dop853"}))
    b = eulerdisk.simulate(cfg.replace({"solver.method": "radau"}))
    assert b.summary["method"] == "radau"
    for v in ("theta", "psi_dot", "x1"):
        assert np.allclose(a.dataset[v].values, b.dataset[v].values, rtol=1e-8, atol=1e-10), v
    wa, wb = a.dataset["w1"].values, b.dataset["w1"].values
    assert np.max(np.abs(wa - wb)) < 1e-6 * np.max(np.abs(wa))
    assert b.summary["energy_balance_error_rel"] < 1e-9


def test_auto_method(pseudosteady):
    assert choose_method(pseudosteady) == "dop853"
    coin = pseudosteady.replace(COIN)
    assert choose_method(coin.replace({"run.t_end": 100.0})) == "quasistatic"
    # a short run is cheaper explicitly even when stiff
    assert choose_method(coin.replace({"run.t_end": 0.005})) == "dop853"
    assert choose_method(coin.replace({"run.t_end": 100.0, "model.rigid": True})) == "dop853"


def test_the_dop853_tables_are_scipys_bit_for_bit():
    """The coefficient tables the core keeps as numbers (so that the run path need not import
    ``scipy.integrate``) are scipy's, every entry exactly; a table typed wrong in one digit
    fails here."""
    from scipy.integrate._ivp import dop853_coefficients as ref

    from eulerdisk.core import _dop853_tables as own
    from eulerdisk.core import integrate as I

    n = ref.N_STAGES
    assert own.N_STAGES == n
    pairs = [(I.DOP_A, ref.A[:n, :n]), (I.DOP_A_EXTRA, ref.A[n + 1:]), (I.DOP_B, ref.B), (I.DOP_E3, ref.E3),
             (I.DOP_E5, ref.E5), (I.DOP_D, ref.D)]
    for mine, theirs in pairs:
        assert mine.shape == np.shape(theirs)
        assert np.array_equal(mine, theirs)
