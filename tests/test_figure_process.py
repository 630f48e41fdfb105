"""``eulerdisk run`` draws its figures in a forked process while it writes result.nc: the same
figures as drawn in the process itself, no process left behind, and a child that dies is
replaced by the parent.

Each run is a fresh process: the figure process forks only from a lone thread, and the test
session has others (dask's, from the sweep tests)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the figure process forks (Linux)")

RUN = ["run", "pseudosteady", "--set", "run.t_end=0.3", "--quiet"]

SPY = """
import json, multiprocessing, sys
from eulerdisk.cli import _figure_process, main
started = []
real = _figure_process.start
def spy():
    fp = real()
    started.append(fp)
    return fp
_figure_process.start = spy
{patch}
rc = main({argv!r})
fp = started[0] if started else None
print(json.dumps({{"rc": rc, "forked": fp is not None,
                   "exitcode": None if fp is None else fp.proc.exitcode,
                   "alive": multiprocessing.active_children() != []}}))
"""


def _run(argv, patch: str = "", env: dict | None = None):
    code = SPY.format(argv=argv, patch=patch)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600,
                       env=dict(os.environ, **(env or {})))
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1]), p.stderr


def _pngs(folder):
    return {p.name: p.read_bytes() for p in sorted((folder / "figures").glob("*.png"))}


def test_the_forked_figures_are_the_in_process_ones_byte_for_byte(tmp_path):
    """The child draws with the parent's code and the parent's result: every PNG is the one the
    parent draws itself (EULERDISK_FIGURES_IN_PROCESS), byte for byte; the child is gone after."""
    forked, _ = _run([*RUN, "--out", str(tmp_path / "forked")])
    assert forked == {"rc": 0, "forked": True, "exitcode": 0, "alive": False}
    here, _ = _run([*RUN, "--out", str(tmp_path / "here")], env={"EULERDISK_FIGURES_IN_PROCESS": "1"})
    assert here["rc"] == 0 and not here["forked"]
    a, b = _pngs(tmp_path / "forked"), _pngs(tmp_path / "here")
    assert len(a) == 8 and a.keys() == b.keys()
    assert all(a[k] == b[k] for k in a)
    assert not [p for p in (tmp_path / "forked").rglob(".*")]  # no temporaries


def test_a_child_that_dies_is_replaced_by_the_parent(tmp_path):
    """The child exits without drawing: the parent says so in one warning and draws the
    figures itself; the run succeeds and no process is left."""
    patch = "import os\n_figure_process._child = lambda conn: os._exit(3)\n"
    out, err = _run([*RUN, "--out", str(tmp_path / "o")], patch=patch)
    assert out["rc"] == 0 and out["forked"] and out["exitcode"] == 3 and not out["alive"]
    lines = [ln for ln in err.splitlines() if "figure process" in ln]
    assert len(lines) == 1 and lines[0].startswith("eulerdisk: warning: the figure process ended without drawing")
    assert "in this process" in lines[0]
    assert len(_pngs(tmp_path / "o")) == 8


def test_no_fork_beside_another_thread():
    """A fork copies the locks other threads hold, not the threads: with another thread running
    (this test session's), the figures are drawn in the process itself."""
    import threading

    from eulerdisk.cli import _figure_process

    stop = threading.Event()
    th = threading.Thread(target=stop.wait)
    th.start()
    try:
        assert _figure_process.start() is None
    finally:
        stop.set()
        th.join()
