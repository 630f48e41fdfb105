"""A fresh process: what it imports, and what it says while numba compiles.

No wall-clock assertions (machines differ 2-3x): the tests check what is imported, which is what
a fresh process pays for (benchmarks/bench_outputs.py measures the seconds)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest


def _modules_after(code: str, env: dict | None = None) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys\nprint(' '.join(sorted(sys.modules)))"],
                         capture_output=True, text=True, timeout=600, check=True, env=env)
    return set(out.stdout.strip().splitlines()[-1].split())


HEAVY = ("numba", "xarray", "matplotlib", "scipy", "netCDF4", "dask", "sympy", "tqdm")


@pytest.mark.parametrize("argv", [["--version"], ["presets"]])
def test_version_and_presets_import_nothing_heavy(argv):
    """``eulerdisk --version`` and ``eulerdisk presets`` answer without numba, xarray, matplotlib,
    scipy, netCDF4, dask, sympy or tqdm: what makes them answer in well under a second."""
    code = ("import contextlib, io\nfrom eulerdisk.cli import main\n"
            f"with contextlib.redirect_stdout(io.StringIO()):\n"
            f"    try:\n        main({argv!r})\n    except SystemExit:\n        pass\n")
    mods = _modules_after(code)
    bad = sorted(m for m in mods if m.split(".")[0] in HEAVY)
    assert bad == []


def test_the_run_path_imports_neither_scipy_integrate_nor_matplotlib(tmp_path):
    """``eulerdisk run --no-figures``: the integrator's coefficient tables are the core's own
    numbers (scipy.integrate is 0.3 s of a fresh process), and nothing draws."""
    code = ("from eulerdisk.cli import main\n"
            f"assert main(['run', 'pseudosteady', '--set', 'run.t_end=0.02', '--out', {str(tmp_path / 'o')!r}, "
            "'--quiet', '--no-figures']) == 0\n")
    mods = _modules_after(code)
    assert "scipy.integrate" not in mods
    assert not any(m.split(".")[0] == "matplotlib" for m in mods)
    assert (tmp_path / "o" / "result.nc").exists()


@pytest.mark.slow
def test_the_first_run_says_it_compiles_and_the_second_is_silent(tmp_path):
    """With an empty numba cache (NUMBA_CACHE_DIR) the run says on stderr that it compiles, shows
    a bar of the kernels and how many it compiled in how long; the next run loads them from the
    cache and says nothing of it. Only numba's real compilations count (its compile event)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    argv = [sys.executable, "-m", "eulerdisk", "run", "pseudosteady", "--set", "run.t_end=0.01", "--no-figures",
            "--force"]
    first = subprocess.run([*argv, "--out", str(tmp_path / "a")], capture_output=True, text=True, timeout=900,
                           env=env)
    assert first.returncode == 0, first.stderr
    assert "eulerdisk: compiling the numerical kernels with numba, once" in first.stderr
    assert str(tmp_path / "cache") in first.stderr  # where they are cached
    assert "kernels [" in first.stderr  # the bar
    done = [ln for ln in first.stderr.splitlines() if ln.startswith("eulerdisk: compiled ")]
    assert len(done) == 1, first.stderr
    n = int(done[0].split()[2])
    assert 20 <= n <= 120, done  # the run's kernels, not numba's own overloads
    second = subprocess.run([*argv, "--out", str(tmp_path / "b")], capture_output=True, text=True, timeout=900,
                            env=env)
    assert second.returncode == 0, second.stderr
    assert "compil" not in second.stderr, second.stderr


def test_the_notice_speaks_only_when_numba_compiles_and_only_when_enabled():
    """compile_notice on a kernel compiled for the first time (in this process): the line before
    and the line after; on the same call again (compiled already): nothing; disabled: nothing."""
    import io

    import numba

    from eulerdisk.simulation import compile_notice

    @numba.njit
    def twice(x):
        return 2 * x

    quiet = io.StringIO()
    with compile_notice(enabled=False, stream=quiet):
        assert twice(1.5) == 3.0  # compiles, silently
    assert quiet.getvalue() == ""

    @numba.njit
    def thrice(x):
        return 3 * x

    loud = io.StringIO()
    with compile_notice(stream=loud):
        assert thrice(1.5) == 4.5
    text = loud.getvalue()
    assert "eulerdisk: compiling the numerical kernels with numba" in text
    assert "eulerdisk: compiled 0 kernels" in text  # a test's function, not one of the package's kernels
    again = io.StringIO()
    with compile_notice(stream=again):
        assert thrice(2.0) == 6.0
    assert again.getvalue() == ""


def test_the_notice_counts_the_compilations_own_time_not_the_work_between_them():
    """A run compiles some kernels only when it first calls them, after an integration (the modes'
    contact outputs after a minute of DOP853): the time reported is the compilations' own, the outermost
    ones summed (they nest), not the span from the first to the last. Here two compilations with 0.5 s
    of other work between them: the reported time leaves the 0.5 s out."""
    import io
    import time

    import numba

    from eulerdisk.simulation import compile_notice

    @numba.njit
    def inner(x):
        return x + 1.0

    @numba.njit
    def outer(x):
        return inner(x) * 2.0

    @numba.njit
    def later(x):
        return x - 1.0

    stream = io.StringIO()
    t0 = time.perf_counter()
    with compile_notice(stream=stream) as notice:
        assert outer(1.0) == 4.0  # compiles outer, and inner inside it
        time.sleep(0.5)
        assert later(1.0) == 0.0
    span = time.perf_counter() - t0
    assert notice._depth == 0
    assert 0.0 < notice.compile_s <= span - 0.5
    assert f"in {notice.compile_s:.1f} s" in stream.getvalue()
