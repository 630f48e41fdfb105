"""Compile the numba kernels once, before the tests: ``make test``'s first step.

numba compiles a kernel the first time it is called and caches it (``cache=True``) in the
checkout (``src/eulerdisk/core/__pycache__``, or ``$NUMBA_CACHE_DIR``).  Without this step every
pytest-xdist worker (and every CLI subprocess a test starts) would meet a cold cache and compile
the same kernels again, each on its own core.  Here each code path of the core (the symbolic
route's rolling, sliding and flying states with both moment laws and each dissipation model, DOP853,
Radau and the quasi-static reduction; the free plate's modes on both contacts and with each
integrator) runs once for a few steps, split over two processes so that both cores compile;
afterwards the workers only load.

First the stale kernels are dropped (``tools/kernel_cache.py``: numba does not see a change in a
file a kernel calls into).  A path that fails here is reported and left to the tests, which say
what is wrong; the step itself never fails the build.

    python tools/warm_kernels.py            # both groups, in parallel
    python tools/warm_kernels.py --group 1  # one group, in this process
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kernel_cache  # noqa: E402

SHORT = {"run.t_end": 4e-3, "run.output_dt": 1e-3}
#: the symbolic route (paraboloid and rigid disk) and the sweep of the moment laws / models on it
SYMBOLIC = [
    {"dissipation.sgn": "tanh"},
    {"dissipation.sgn": "exact"},
    {"dissipation.sgn": "algebraic"},
    {"model.rigid": True},
    {"model.rotary_inertia": True},
    {"dissipation.model": "air"},
    {"dissipation.model": "rolling_resistance", "dissipation.sgn": "exact"},
    {"dissipation.model": "rolling_resistance", "dissipation.sgn": "tanh"},
    {"solver.method": "radau"},
    {"solver.method": "radau", "dissipation.sgn": "exact"},
    {"solver.method": "quasistatic"},
    {"solver.method": "quasistatic", "dissipation.sgn": "exact"},
    # contact.mu = 0.05 holds the pseudosteady disk rolling on the Coulomb table; 0.001 makes it slide
    {"contact.model": "coulomb", "contact.mu": 0.05, "dissipation.sgn": "tanh"},
    {"contact.model": "coulomb", "contact.mu": 0.001, "dissipation.sgn": "tanh"},
    {"contact.model": "coulomb", "contact.mu": 0.001, "dissipation.sgn": "exact"},
    {"contact.model": "coulomb", "contact.mu": 0.001, "dissipation.sgn": "tanh", "model.rigid": True},
    {"contact.model": "coulomb", "contact.mu": 0.001, "dissipation.model": "air"},
    {"contact.model": "coulomb", "contact.mu": 0.001, "solver.method": "radau", "dissipation.sgn": "tanh"},
    {"contact.model": "coulomb", "contact.mu": 0.001, "solver.method": "quasistatic", "dissipation.sgn": "tanh"},
    {"contact.model": "coulomb", "contact.mu": 0.001, "solver.method": "quasistatic", "dissipation.sgn": "exact"},
]
#: the free plate's modes (floating frame)
FREE_PLATE = {"model.basis": "free-plate", "dissipation.sgn": "tanh"}
MODAL = [
    {},
    {"solver.method": "radau"},
    {"solver.method": "quasistatic"},
    {"dissipation.model": "air"},
    {"dissipation.model": "rolling_resistance"},
    {"initial.modal_start": "steady"},
    {"contact.model": "coulomb", "contact.mu": 0.05},
    {"contact.model": "coulomb", "contact.mu": 0.001},
]
GROUPS = (SYMBOLIC, MODAL)


def run_group(index: int) -> None:
    """Run the cases of one group; a case that cannot run is reported on stderr (the tests say why)."""
    from eulerdisk import load_preset, simulate

    base = load_preset("pseudosteady")
    for changes in GROUPS[index]:
        full = {**SHORT, **(FREE_PLATE if index == 1 else {}), **changes}
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                simulate(base.replace(full))
        except Exception as e:  # noqa: BLE001 - the tests will say what is wrong
            print(f"warm_kernels: {full}: {type(e).__name__}: {e}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--group", type=int, choices=range(len(GROUPS)), help="run one group in this process")
    a = ap.parse_args(argv)
    if a.group is not None:
        run_group(a.group)
        return 0
    cache = kernel_cache.cache_dir(kernel_cache.CORE)
    dropped = kernel_cache.refresh()
    before = {p.name for p in cache.glob("*.nbi")}
    t0 = time.perf_counter()
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    procs = [subprocess.Popen([sys.executable, __file__, "--group", str(i)], env=env) for i in range(len(GROUPS))]
    for p in procs:
        p.wait()
    after = {p.name for p in cache.glob("*.nbi")}
    print(f"warm_kernels: {len(after)} kernels cached in {cache} ({len(after - before)} new, "
          f"{time.perf_counter() - t0:.0f} s" + (f"; dropped the stale ones of {sorted(dropped)}" if dropped else "")
          + ")", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
