"""Parameter sweeps, from a laptop to a Dask cluster.

::

    import eulerdisk
    ds = eulerdisk.sweep("pseudosteady", {"disk.youngs_modulus": [96.5e9, 193e9],
                                          "initial.theta0_deg": {"linspace": [10, 30, 3]}},
                         overrides={"run.t_end": 2.0}, dt=0.01)
    ds["theta"]                    # dims case x t, the common time grid
    ds["status"], ds["t_final_s"]  # one value per case: every summary field
    ds.set_index(case=["disk.youngs_modulus", "initial.theta0_deg"]).unstack("case")  # a grid

The same sweep from a file: ``eulerdisk sweep SWEEP.toml``. Cases run on local worker
processes (all cores by default), in this process (``workers=0``) or on an existing
dask.distributed cluster (``scheduler="tcp://host:port"``). With ``out=DIR`` every finished
case is written to ``DIR`` as soon as it finishes and ``resume=True`` runs only the missing
ones. dask is imported only for ``scheduler=``.

The rooms of this package:

- ``spec``: the sweep file format, validation, the cases (grid, explicit, Latin hypercube);
- ``store``: the output folder (manifest, one file per case, journal, summary.csv/.parquet, sweep.nc);
- ``worker``: one case in a worker process (simulate, resample to the common grid);
- ``backends``: where cases run (this process, a local process pool, dask.distributed);
- ``driver``: :func:`run_sweep` and :func:`sweep`, which tie the others together;
- ``plot``: ``eulerdisk sweep-plot``, a summary metric mapped over two swept fields.

``eulerdisk.sweep`` is :func:`sweep` (this package is ``eulerdisk.sweeps``, so that the two
names never collide).
"""

from __future__ import annotations

from eulerdisk.sweeps.backends import SweepError, default_workers
from eulerdisk.sweeps.driver import SweepOutcome, open_sweep, run_sweep, sweep
from eulerdisk.sweeps.spec import SweepSpec, build_spec, load_sweep, spec_from_dict

__all__ = ["sweep", "run_sweep", "load_sweep", "build_spec", "spec_from_dict", "open_sweep", "SweepSpec",
           "SweepOutcome", "SweepError", "default_workers"]
