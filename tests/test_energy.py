"""Energy balance (docs/model.md sec. 6): conserved without dissipation; with it, the work of the
dissipative moment and damping accounts for the loss.

Tolerance 1e-9 (relative to H(0)): the issue's requirement.  With rtol = 1e-10 the
integrator's global error in H is observed at 1e-13..1e-11, so 1e-9 is met with a margin of
two orders while still failing for any wrong term in the equations (a wrong coefficient
gives O(1e-3) or worse in 16 s).
"""

import numpy as np
import pytest
from conftest import NO_DISSIPATION

import eulerdisk


@pytest.mark.parametrize("preset", ["pseudosteady", "nonsteady"])
@pytest.mark.parametrize("variant", ["deformable", "rigid", "rotary_inertia"])
def test_energy_conserved_without_dissipation(preset, variant):
    cfg = eulerdisk.load_preset(preset).replace(NO_DISSIPATION)
    if variant == "rigid":
        cfg = cfg.replace({"model.rigid": True})
    if variant == "rotary_inertia":
        cfg = cfg.replace({"model.rotary_inertia": True})
    r = eulerdisk.simulate(cfg)
    assert r.status == "completed"
    H = r.dataset["energy"].values
    assert np.max(np.abs(H - H[0])) / H[0] <= 1e-9
    assert np.all(r.dataset["dissipated"].values == 0.0)
    # the motion is not trivial: energy moves between its parts
    if variant != "rigid" and preset == "pseudosteady":
        assert np.ptp(r.dataset["elastic_energy"].values) > 1e-6 * H[0]


@pytest.mark.parametrize("preset", ["pseudosteady", "nonsteady", "pseudosteady-soft"])
def test_energy_plus_dissipated_is_constant(preset):
    r = eulerdisk.simulate(eulerdisk.load_preset(preset))
    ds = r.dataset
    H = ds["energy"].values
    D = ds["dissipated"].values
    assert np.max(np.abs(H + D - H[0])) / H[0] <= 1e-9
    assert r.summary["energy_balance_error_rel"] <= 1e-9
    # dissipation really happened and the dissipated work never decreases
    assert D[-1] > 0.1 * H[0]
    assert np.all(np.diff(D) >= -1e-12 * H[0])


def test_damping_only_dissipates_the_bending_mode(pseudosteady):
    """With beta only, the loss equals the integral of beta w1'^2 (an independent quadrature)."""
    cfg = pseudosteady.replace(NO_DISSIPATION).replace({"dissipation.beta": 100.0, "run.t_end": 2.0,
                                                         "run.output_dt": 1e-4})
    ds = eulerdisk.simulate(cfg).dataset
    t = ds["t"].values
    p = 100.0 * ds["w1_dot"].values ** 2
    from scipy.integrate import simpson

    loss = simpson(p, x=t)
    assert ds["dissipated"].values[-1] == pytest.approx(loss, rel=1e-6)
