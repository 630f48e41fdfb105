"""Shared helpers for the physics tests."""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

import numpy as np
import pytest

import eulerdisk

NO_DISSIPATION = {"dissipation.d1": 0.0, "dissipation.d2": 0.0, "dissipation.d3": 0.0, "dissipation.beta": 0.0}


@pytest.fixture(scope="session")
def pseudosteady():
    return eulerdisk.load_preset("pseudosteady")


@pytest.fixture(scope="session")
def nonsteady():
    return eulerdisk.load_preset("nonsteady")


def rotation_matrix(phi: float, theta: float, psi: float) -> np.ndarray:
    """A = Rz(phi) Rx(theta) Rz(psi), written out again for the tests (docs/model.md sec. 1)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp_ = math.cos(psi), math.sin(psi)
    rz1 = np.array([[cf, -sf, 0], [sf, cf, 0], [0, 0, 1.0]])
    rx = np.array([[1.0, 0, 0], [0, ct, -st], [0, st, ct]])
    rz2 = np.array([[cp, -sp_, 0], [sp_, cp, 0], [0, 0, 1.0]])
    return rz1 @ rx @ rz2


def pytest_configure(config):
    """Before any test (and before pytest-xdist starts its workers): drop the compiled kernels that
    are older than the sources they call into (tools/kernel_cache.py; numba alone does not see
    them), for the ``eulerdisk`` being tested (the checkout's, or a mutant's copy)."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        return
    tools = Path(__file__).resolve().parents[1] / "tools"
    if tools.is_dir() and str(tools) not in sys.path:
        sys.path.insert(0, str(tools))
    try:
        import kernel_cache
    except ImportError:  # tests run without the checkout's tools (an installed package): numba's own cache
        return
    kernel_cache.refresh(Path(eulerdisk.__file__).parent / "core")  # the path numba hashes, unresolved


#: tests that read the same whole run (tests/preset_runs.py, one per process) go to one pytest-xdist
#: worker, so that the run is made once: group -> node-id prefixes. pytest-xdist's own ``xdist_group``
#: mark cannot do it under pytest 9.2 (pytest-xdist issue #1386: the group suffix it writes into the
#: node id no longer reaches the scheduler, and the tests are spread as if unmarked)
SAME_WORKER = {
    "preset_runs": ("tests/test_faults.py::test_the_size_estimate_matches_the_written_file[",
                    "tests/test_end_of_spin.py::test_real_disks_run_to_the_end["),
}


def same_worker_group(nodeid: str) -> str:
    """The scheduling unit of a test: its group in ``SAME_WORKER``, else the test itself."""
    for group, prefixes in SAME_WORKER.items():
        if nodeid.startswith(prefixes):
            return group
    return nodeid


def pytest_xdist_make_scheduler(config, log):
    """``--dist loadgroup`` (``make test``): pytest-xdist's group scheduler, grouped by ``SAME_WORKER``."""
    if config.getvalue("dist") != "loadgroup":
        return None
    from xdist.scheduler import LoadGroupScheduling

    class SameWorkerScheduling(LoadGroupScheduling):
        def _split_scope(self, nodeid: str) -> str:
            return same_worker_group(nodeid)

    return SameWorkerScheduling(config, log)
