"""The mutation tool's pytest plugin (``tools/mutant_pytest_plugin.py``): a test that runs past its
limit is reported as a timeout and the session goes on, even when pytest cannot format the
interrupted traceback (a clean clone's CI lost a mutant's verdict to that INTERNALERROR)."""

from __future__ import annotations

import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_CONFTEST = '''
import _pytest.python

_original = _pytest.python.Function.repr_failure


def _repr_failure(self, excinfo, *args, **kwargs):
    # what Python 3.11 did with the alarm's traceback inside a compiled call (tb_lineno None)
    if excinfo.typename == "MutantTestTimeout":
        raise TypeError("unsupported operand type(s) for -: 'NoneType' and 'int'")
    return _original(self, excinfo, *args, **kwargs)


_pytest.python.Function.repr_failure = _repr_failure
'''

_TESTS = '''
import time


def test_runs_too_long():
    time.sleep(30)


def test_after_it():
    assert 1 + 1 == 2
'''


def _run(tmp_path: Path) -> tuple[int, str, ET.Element]:
    (tmp_path / "conftest.py").write_text(_CONFTEST)
    (tmp_path / "test_sample.py").write_text(_TESTS)
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"), MUTANT_TEST_TIMEOUT="1", MUTANT_FIRST_TEST_TIMEOUT="1")
    env.pop("PYTEST_ADDOPTS", None)
    junit = tmp_path / "junit.xml"
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-p", "mutant_pytest_plugin", "-o", "addopts=",
         f"--junitxml={junit}", "test_sample.py"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    return proc.returncode, proc.stdout + proc.stderr, ET.parse(junit).getroot()


def test_a_timeout_whose_traceback_cannot_be_formatted_is_reported_and_the_session_goes_on(tmp_path):
    """Exit 1 (tests failed), not 3 (INTERNALERROR); the slow test's failure names the timeout
    (which ``tools/mutants.py`` counts as no verdict), and the next test ran and passed.  Without
    the plugin's own report the same session ends in an INTERNALERROR (exit 3) at the first test."""
    rc, log, root = _run(tmp_path)
    assert rc == 1, log
    assert "INTERNALERROR" not in log
    cases = {c.get("name"): c for c in root.iter("testcase")}
    assert set(cases) == {"test_runs_too_long", "test_after_it"}
    bad = cases["test_runs_too_long"].find("failure")
    assert bad is not None and "MutantTestTimeout" in (bad.get("message") or "") + (bad.text or "")
    assert cases["test_after_it"].find("failure") is None and cases["test_after_it"].find("error") is None


def test_the_first_test_has_the_longer_limit_for_the_compilation_and_the_others_do_not(tmp_path):
    """The session's first test may run past the per-test limit (up to MUTANT_FIRST_TEST_TIMEOUT: it
    pays the compilation); the same sleep in the second test is a timeout."""
    (tmp_path / "test_two.py").write_text("import time\n\n\ndef test_first():\n    time.sleep(2)\n\n\n"
                                          "def test_second():\n    time.sleep(2)\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"), MUTANT_TEST_TIMEOUT="1", MUTANT_FIRST_TEST_TIMEOUT="10")
    env.pop("PYTEST_ADDOPTS", None)
    junit = tmp_path / "junit.xml"
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-p", "mutant_pytest_plugin", "-o", "addopts=",
         f"--junitxml={junit}", "test_two.py"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    cases = {c.get("name"): c for c in ET.parse(junit).getroot().iter("testcase")}
    assert cases["test_first"].find("failure") is None
    bad = cases["test_second"].find("failure")
    assert bad is not None and "MutantTestTimeout" in (bad.get("message") or "") + (bad.text or "")
