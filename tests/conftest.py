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
