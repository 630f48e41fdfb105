"""``eulerdisk run`` draws its figures in a forked process while it writes result.nc: the same
figures as drawn in the process itself, no process left behind, and a child that dies is
replaced by the parent."""

from __future__ import annotations

import multiprocessing
import os
import sys

import pytest

from eulerdisk.cli import _figure_process, main

ARGS = ["run", "pseudosteady", "--set", "run.t_end=0.3", "--quiet"]


def _pngs(folder):
    return {p.name: p.read_bytes() for p in sorted((folder / "figures").glob("*.png"))}


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the figure process forks (Linux)")
def test_the_forked_figures_are_the_in_process_ones_byte_for_byte(tmp_path, monkeypatch):
    """The child draws with the parent's code and the parent's result: every PNG is the one the
    parent draws itself (EULERDISK_FIGURES_IN_PROCESS), byte for byte; the child is gone after."""
    started = []
    real_start = _figure_process.start

    def spy():
        fp = real_start()
        started.append(fp)
        return fp

    monkeypatch.setattr(_figure_process, "start", spy)
    assert main([*ARGS, "--out", str(tmp_path / "forked")]) == 0
    assert started and started[0] is not None  # a child drew them
    assert not started[0].proc.is_alive() and started[0].proc.exitcode == 0
    assert multiprocessing.active_children() == []
    monkeypatch.setenv("EULERDISK_FIGURES_IN_PROCESS", "1")
    started.clear()
    assert main([*ARGS, "--out", str(tmp_path / "here")]) == 0
    assert started == [None]
    forked, here = _pngs(tmp_path / "forked"), _pngs(tmp_path / "here")
    assert len(forked) == 8 and forked.keys() == here.keys()
    assert all(forked[k] == here[k] for k in forked)
    assert not [p for p in (tmp_path / "forked").rglob(".*")]  # no temporaries


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the figure process forks (Linux)")
def test_a_child_that_dies_is_replaced_by_the_parent(tmp_path, monkeypatch, capsys):
    """The child exits without drawing: the parent says so in one warning and draws the
    figures itself; the run succeeds."""

    def die(conn):
        os._exit(3)

    monkeypatch.setattr(_figure_process, "_child", die)
    assert main([*ARGS, "--out", str(tmp_path / "o")]) == 0
    err = capsys.readouterr().err
    assert "eulerdisk: warning: the figure process ended without drawing" in err
    assert "in this process" in err and len(err.strip().splitlines()) == 1
    assert len(_pngs(tmp_path / "o")) == 8
    assert multiprocessing.active_children() == []
