"""Shared helpers for the physics tests."""

from __future__ import annotations

import math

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
