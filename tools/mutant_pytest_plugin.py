"""pytest plugin for ``tools/mutants.py``: a wall-clock limit per test, and stopping at the first
failed assertion.  Loaded with ``-p mutant_pytest_plugin``; configured by environment variables:

``MUTANT_TEST_TIMEOUT`` (s, default 60)
    A mutant can turn a run that ends (a spin that dies out) into one that never does; such a test
    fails with :class:`MutantTestTimeout` instead of hanging the whole mutant.  The exception
    derives from ``BaseException`` so that no ``except Exception`` in the package swallows it; the
    alarm fires when control returns to Python (the compiled integrator returns between chunks).
``MUTANT_FIRST_TEST_TIMEOUT`` (s, default 180)
    The limit of the session's first test, which compiles the kernels the copy could not take from
    the checkout (a ``core/free.py`` mutant's recorded killer, run first, compiled six modules' kernels
    for ~70 s inside its 60 s limit, timed out, and the mutant was killed by a later test instead).
``MUTANT_TIMEOUTS_BEFORE_SHORT`` (default 2), ``MUTANT_SHORT_TIMEOUT`` (s, default 30)
    After that many timeouts in one session every later test gets the short limit: a mutant whose
    spin never ends makes each run-to-the-end test hang, and it is already known to be broken.
``MUTANT_STOP_AT_FIRST_ASSERTION`` (``1`` to enable)
    End the session after the first test whose failure is an ``AssertionError`` or ``pytest.fail``
    (a real check failed), not after a timeout or another exception as ``--maxfail=1`` would.
``MUTANT_FIRST_TESTS`` (a file, one test id per line: ``test_module::test_name[case]``)
    Run these tests first, in the file's order, then the others in their usual order: with the
    previous complete run's killers first, a mutant that is still killed stops at once.  An id that
    matches no collected test is ignored (the others still run).
"""

from __future__ import annotations

import os
import signal

import pytest


class MutantTestTimeout(BaseException):  # noqa: N818 - the name is what the report shows
    """A test ran longer than its limit."""


_state = {"timeouts": 0, "started": 0}


def _short_id(nodeid: str) -> str:
    """``tests/test_x.py::test_y[a]`` -> ``test_x::test_y[a]``, the form the mutation tool records."""
    path, _, rest = nodeid.partition("::")
    return f"{path.rsplit('/', 1)[-1].removesuffix('.py')}::{rest}"


def pytest_collection_modifyitems(session, config, items):
    """With ``MUTANT_FIRST_TESTS``, move the listed tests to the front (a stable reordering)."""
    path = os.environ.get("MUTANT_FIRST_TESTS")
    if not path:
        return
    with open(path) as fh:
        rank = {line.strip(): i for i, line in enumerate(fh) if line.strip()}
    first = sorted((it for it in items if _short_id(it.nodeid) in rank), key=lambda it: rank[_short_id(it.nodeid)])
    chosen = {id(it) for it in first}
    items[:] = first + [it for it in items if id(it) not in chosen]


def _limit() -> float:
    if _state["started"] == 1:
        return float(os.environ.get("MUTANT_FIRST_TEST_TIMEOUT", "180"))
    if _state["timeouts"] >= int(os.environ.get("MUTANT_TIMEOUTS_BEFORE_SHORT", "2")):
        return float(os.environ.get("MUTANT_SHORT_TIMEOUT", "30"))
    return float(os.environ.get("MUTANT_TEST_TIMEOUT", "60"))


def _alarm(signum, frame):
    _state["timeouts"] += 1
    raise MutantTestTimeout("test ran longer than its limit (tools/mutants.py)")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """Arm the alarm around setup, call and teardown of each test."""
    previous = signal.signal(signal.SIGALRM, _alarm)
    _state["started"] += 1
    signal.setitimer(signal.ITIMER_REAL, _limit())
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """With ``MUTANT_STOP_AT_FIRST_ASSERTION=1``, stop the session at the first failed assertion.

    A timeout's report is made here when pytest cannot make it: the alarm can interrupt a frame
    whose line number is unknown (inside a compiled kernel's call), and formatting that traceback
    raises, which pytest turns into an INTERNALERROR that ends the whole session (a clean clone's
    CI lost a mutant's verdict to it)."""
    outcome = yield
    if (outcome.exception is not None and call.excinfo is not None
            and call.excinfo.errisinstance(MutantTestTimeout)):
        outcome.force_result(pytest.TestReport(
            item.nodeid, item.location, {k: 1 for k in item.keywords}, "failed",
            f"MutantTestTimeout: {call.excinfo.value} (its traceback could not be formatted: "
            f"{type(outcome.exception).__name__})", call.when,
            duration=call.duration, start=call.start, stop=call.stop))
    if (os.environ.get("MUTANT_STOP_AT_FIRST_ASSERTION") == "1" and call.excinfo is not None
            and call.excinfo.errisinstance((AssertionError, pytest.fail.Exception))):
        item.session.shouldstop = "first failed assertion (tools/mutants.py --first-killer)"
