"""The presets' whole runs, made once per test process and shared by the tests that read them."""

from __future__ import annotations

import functools
import warnings

import eulerdisk


@functools.cache
def preset_run(name: str) -> eulerdisk.Result:
    """A preset's run as ``eulerdisk.simulate(eulerdisk.load_preset(name))`` makes it, once per test
    process: the tests that check different things of the same whole spin (the toy's is ~20 s) share
    it instead of integrating it again (``SAME_WORKER`` in tests/conftest.py sends them to one
    pytest-xdist worker).  Read it, never change it."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return eulerdisk.simulate(eulerdisk.load_preset(name))
