"""The sgn of the dissipative moment (docs/model.md sec. 5): results converge as the
regularisation width eps -> 0, and both treatments converge to the same motion.

Measured on the 16 s pseudosteady case (theta(16 s), rad):
tanh eps = 1e-3, 1e-4, 1e-5, 1e-6, 1e-7 -> successive differences 3.3e-5, 4.3e-6, 6.6e-7,
1.1e-7: about a factor 6-8 per decade (order ~0.8 in eps).  The default 1e-5 rad/s is
therefore within ~8e-7 rad of the eps -> 0 limit.
"""

import numpy as np
import pytest

import eulerdisk


@pytest.fixture(scope="module")
def theta_end(pseudosteady):
    cache = {}

    def run(mode, eps):
        if (mode, eps) not in cache:
            cfg = pseudosteady.replace({"dissipation.sgn": mode, "dissipation.sgn_width": eps})
            ds = eulerdisk.simulate(cfg).dataset
            cache[mode, eps] = (float(ds["theta"].values[-1]), float(ds["w1"].values[-1]),
                                float(ds["psi_dot"].values[-1]))
        return cache[mode, eps]

    return run


def test_tanh_converges_as_width_shrinks(theta_end):
    eps = [1e-3, 1e-4, 1e-5, 1e-6]
    th = np.array([theta_end("tanh", e)[0] for e in eps])
    diffs = np.abs(np.diff(th))
    # each decade reduces the change by at least a factor 4 (observed 6-8)
    assert np.all(diffs[1:] < diffs[:-1] / 4), diffs
    # the default width is converged to 1e-6 rad in theta(16 s)
    assert diffs[-1] < 1e-6
    # and the motion is the same in the other outputs
    w = np.array([theta_end("tanh", e)[1] for e in eps])
    assert abs(w[-1] - w[-2]) < 1e-3 * abs(w[-1])


def test_both_treatments_reach_the_same_limit(theta_end):
    t_tanh = theta_end("tanh", 1e-6)[0]
    t_alg = theta_end("algebraic", 1e-6)[0]
    t_alg_coarse = theta_end("algebraic", 1e-5)[0]
    assert abs(t_tanh - t_alg) < 1e-6
    # the algebraic form converges too, towards the tanh value
    assert abs(t_alg - t_tanh) < abs(t_alg_coarse - t_tanh)
